# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Converting large messages with the backend in use: to_msg and serialise, against a plain copy.

Run it with a sourced ROS 2 (rclpy classes, rclpy's C serialiser as well as the typestore's) and
without (rosbags dataclasses); each run names its backend. Figures are the best of ``--repeat`` runs
(the machine is shared), ratios are against a plain copy of the same serialized bytes in the same run.

    .venv/bin/python bench/convert_backends.py [--repeat 7]
"""

from __future__ import annotations

import argparse
import time
from collections.abc import Callable

import numpy as np

from tactile_field_ros.types import ImageFrame, VoxelGrid
from tactile_field_ros_msg_adapters import registry, typestore


def best_ms(fn: Callable[[], object], repeat: int) -> float:
    """The fastest of ``repeat`` calls, in milliseconds."""
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return 1e3 * min(times)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--repeat", type=int, default=7)
    args = ap.parse_args()
    rng = np.random.default_rng(0)
    cases = {
        "field 100^3 (PointCloud2)": VoxelGrid.unit_cube(rng.random((100, 100, 100), dtype=np.float32), stamp=1),
        "image 640x480 rgb8": ImageFrame(1, "camera_color_optical_frame", "rgb8",
                                         rng.integers(0, 255, (480, 640, 3), dtype=np.uint8)),
    }
    backend = "rclpy" if typestore.rclpy_available() else "rosbags"
    print(f"backend: {backend} message classes")
    for label, obj in cases.items():
        typename = registry.typename_of(obj)
        msg = registry.to_msg(obj)
        data = typestore.serialize(msg, typename)
        copy_ms = best_ms(lambda d=data: bytearray(d), args.repeat)
        rows = {"to_msg": best_ms(lambda o=obj: registry.to_msg(o), args.repeat),
                "typestore.serialize": best_ms(lambda m=msg, t=typename: typestore.serialize(m, t), args.repeat)}
        if backend == "rclpy":
            from rclpy.serialization import serialize_message

            assert serialize_message(msg) == data, "rclpy's CDR differs from the typestore's"
            rows["rclpy serialize_message"] = best_ms(lambda m=msg: serialize_message(m), args.repeat)
        print(f"{label}: {len(data) / 1e6:.1f} MB; plain copy {copy_ms:.1f} ms")
        for name, ms in rows.items():
            print(f"  {name:24s} {ms:7.1f} ms  ({ms / copy_ms:5.1f}x the copy)")


if __name__ == "__main__":
    main()
