# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Recording throughput: 640x480 rgb8 images (a 30 Hz camera stream) written and read as MCAP.

Prints MB/s for write and read per chunk compression, next to a plain ``file.write`` of the
same CDR bytes measured in the same run (the reference). Goal: write >= 200 MB/s and
>= 0.5x the plain write, with the chunk and data-section CRCs on (the default). Each
compression is also written without CRCs in the same run, so the CRC cost is printed as
a ratio. Frames are a smooth synthetic scene plus sensor noise, so compression ratios are
closer to a camera's than constant or random bytes would be.
"""

from __future__ import annotations

import argparse
import os
import tempfile
import time
from pathlib import Path

import numpy as np

from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.recording import COMPRESSIONS, McapRecorder, open_recording


def frames(n: int, seed: int = 0) -> list[bytes]:
    """CDR-serialised sensor_msgs/Image frames, 640x480 rgb8."""
    rng = np.random.default_rng(seed)
    y, x = np.mgrid[0:480, 0:640]
    Image, Header, Time = (ts.msg_class(t) for t in (
        "sensor_msgs/msg/Image", "std_msgs/msg/Header", "builtin_interfaces/msg/Time"))
    out = []
    for i in range(n):
        base = np.stack([(x + 3 * i) % 256, (y + 2 * i) % 256, ((x + y) // 2 + i) % 256], -1)
        img = np.clip(base + rng.normal(0, 6, base.shape), 0, 255).astype(np.uint8)
        msg = Image(header=Header(stamp=Time(sec=i // 30, nanosec=(i % 30) * 33_333_333),
                                  frame_id="camera_color_optical_frame"),
                    height=480, width=640, encoding="rgb8", is_bigendian=0, step=1920, data=img.reshape(-1))
        out.append(ts.serialize(msg, "sensor_msgs/msg/Image"))
    return out


def plain_write(path: Path, data: list[bytes]) -> float:
    t0 = time.perf_counter()
    with path.open("wb") as f:
        for d in data:
            f.write(d)
    return time.perf_counter() - t0


def mcap_write(path: Path, data: list[bytes], compression: str, crc: bool = True) -> float:
    t0 = time.perf_counter()
    with McapRecorder(path, compression=compression, overwrite=True, crc=crc) as rec:
        rec.add_topic("/camera/color/image_raw", "sensor_msgs/msg/Image", "sensor")
        for i, d in enumerate(data):
            rec.write("/camera/color/image_raw", 1_000_000_000 + i * 33_333_333, d)
    return time.perf_counter() - t0


def mcap_read(path: Path) -> tuple[float, int]:
    t0 = time.perf_counter()
    rec = open_recording(path)
    n = sum(len(m.data) for m in rec.messages())
    return time.perf_counter() - t0, n


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--frames", type=int, default=300, help="frames per run (300 = 10 s at 30 Hz)")
    parser.add_argument("--repeat", type=int, default=3, help="rounds; each figure is the best of its rounds")
    parser.add_argument("--dir", default=None, help="where to write (default: a temp dir)")
    args = parser.parse_args()

    unique = frames(30)
    data = [unique[i % len(unique)] for i in range(args.frames)]
    total = sum(len(d) for d in data)
    mb = total / 1e6
    cases = [(comp, crc) for comp in COMPRESSIONS for crc in (False, True)]
    with tempfile.TemporaryDirectory(dir=args.dir) as tmp:
        tmpdir = Path(tmp)
        # Rounds interleave every case with the reference, so a change in machine load hits all alike;
        # each figure is the best of its rounds.
        plain, write, read = float("inf"), dict.fromkeys(cases, float("inf")), dict.fromkeys(cases, float("inf"))
        for _ in range(args.repeat):
            plain = min(plain, plain_write(tmpdir / "plain.bin", data))
            for comp, crc in cases:
                path = tmpdir / f"bench_{comp}_{crc}.mcap"
                write[comp, crc] = min(write[comp, crc], mcap_write(path, data, comp, crc))
                seconds, got = mcap_read(path)
                assert got == total, "read back a different number of bytes"
                read[comp, crc] = min(read[comp, crc], seconds)
        print(f"{args.frames} frames of 640x480 rgb8 ({len(data[0])} B CDR each), {mb:.1f} MB per run, "
              f"best of {args.repeat} interleaved rounds")
        print(f"plain file write (reference): {mb / plain:8.1f} MB/s")
        cols = ("compression", "CRCs", "write MB/s", "x plain", "x no-CRC", "read MB/s", "size ratio")
        print(f"{cols[0]:>11} | {cols[1]:>4} | {cols[2]:>10} | {cols[3]:>7} | {cols[4]:>8} | {cols[5]:>9} | "
              f"{cols[6]:>10} | goal")
        for comp, crc in cases:
            w, r = write[comp, crc], read[comp, crc]
            ratio = os.path.getsize(tmpdir / f"bench_{comp}_{crc}.mcap") / total
            goal = ("met" if mb / w >= 200 and plain / w >= 0.5 else "NOT met") if crc else "(no CRCs)"
            print(f"{comp:>11} | {'on' if crc else 'off':>4} | {mb / w:10.1f} | {plain / w:7.2f} | "
                  f"{write[comp, False] / w:8.2f} | {mb / r:9.1f} | {ratio:10.3f} | {goal}")

if __name__ == "__main__":
    main()
