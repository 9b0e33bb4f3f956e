# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Conversion speed: a 640x480 rgb8 image and a 100^3 field, core <-> message and through CDR.

The reference, measured in the same run, is one numpy copy of the same number of bytes (the least
any converter that hands over its own buffer must do); the ratio says how far above a memcpy we are.
Run: python bench/convert.py
"""

from __future__ import annotations

import timeit

import numpy as np

from tactile_field_ros.types import ImageFrame, VoxelGrid
from tactile_field_ros_msg_adapters import typestore
from tactile_field_ros_msg_adapters.convert.field import FIELD_TYPE, field_from_msg, field_to_msg
from tactile_field_ros_msg_adapters.convert.image import IMAGE_TYPE, image_from_msg, image_to_msg
from tactile_field_ros_msg_adapters.convert.markers import MARKER_ARRAY_TYPE, superlevel_markers


def _ms(fn, number: int) -> float:
    return min(timeit.repeat(fn, number=number, repeat=5)) / number * 1e3


def main() -> None:
    rng = np.random.default_rng(0)
    frame = ImageFrame(1, "camera_color_optical_frame", "rgb8", rng.integers(0, 255, (480, 640, 3), dtype=np.uint8))
    grid = VoxelGrid.unit_cube(rng.random((100, 100, 100), dtype=np.float32), stamp=1)
    img_msg = image_to_msg(frame)
    img_cdr = typestore.serialize(img_msg, IMAGE_TYPE)
    img_back = typestore.deserialize(img_cdr, IMAGE_TYPE)
    fld_msg = field_to_msg(grid)
    fld_cdr = typestore.serialize(fld_msg, FIELD_TYPE)
    fld_back = typestore.deserialize(fld_cdr, FIELD_TYPE)

    img_ref = _ms(lambda: frame.data.copy(), 200)
    fld_ref = _ms(lambda: np.asarray(fld_msg.data).copy(), 20)
    rows = [
        ("image 640x480 rgb8", "to_msg", _ms(lambda: image_to_msg(frame), 200), img_ref),
        ("image 640x480 rgb8", "from_msg", _ms(lambda: image_from_msg(img_back), 200), img_ref),
        ("image 640x480 rgb8", "serialize", _ms(lambda: typestore.serialize(img_msg, IMAGE_TYPE), 50), img_ref),
        ("image 640x480 rgb8", "deserialize", _ms(lambda: typestore.deserialize(img_cdr, IMAGE_TYPE), 50), img_ref),
        ("field 100^3", "to_msg", _ms(lambda: field_to_msg(grid), 10), fld_ref),
        ("field 100^3", "from_msg", _ms(lambda: field_from_msg(fld_back), 10), fld_ref),
        ("field 100^3", "serialize", _ms(lambda: typestore.serialize(fld_msg, FIELD_TYPE), 5), fld_ref),
        ("field 100^3", "deserialize", _ms(lambda: typestore.deserialize(fld_cdr, FIELD_TYPE), 5), fld_ref),
    ]
    print(f"reference: numpy copy of the payload: image {img_ref:.3f} ms ({frame.data.nbytes} B), "
          f"field {fld_ref:.3f} ms ({np.asarray(fld_msg.data).nbytes} B)")
    print(f"{'what':<20} {'step':<12} {'ms':>9} {'x ref':>8}")
    for what, step, ms, ref in rows:
        print(f"{what:<20} {step:<12} {ms:9.3f} {ms / ref:8.1f}")
    n_set = int((grid.values > 0.9).sum())
    mk = _ms(lambda: superlevel_markers(grid, 0.9), 1)
    mk_ser = _ms(lambda: typestore.serialize(superlevel_markers(grid, 0.9), MARKER_ARRAY_TYPE), 1) - mk
    print(f"superlevel markers, {n_set} voxels (10% of 100^3): build {mk:.1f} ms, serialize {mk_ser:.1f} ms")


if __name__ == "__main__":
    main()
