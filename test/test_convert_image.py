# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Image / PressureMap conversions: CDR round trips, padded and big-endian rows, clear errors."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tactile_field_ros.types import IMAGE_ENCODINGS, ImageFrame, PressureMap, ValidationError
from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.convert._backend import make
from tactile_field_ros_msg_adapters.convert.image import (
    IMAGE_TYPE,
    image_from_msg,
    image_to_msg,
    pressure_from_msg,
    pressure_to_msg,
)
from tactile_field_ros_msg_adapters.convert.stamps import header_msg


def _random_pixels(encoding: str, h: int, w: int, seed: int) -> np.ndarray:
    rng = np.random.default_rng(seed)
    dtype, channels = IMAGE_ENCODINGS[encoding]
    shape = (h, w) if channels == 1 else (h, w, channels)
    if dtype.kind == "f":
        return (rng.standard_normal(shape) * 100).astype(dtype)
    return rng.integers(0, np.iinfo(dtype).max, size=shape, endpoint=True).astype(dtype)


def _foreign_image(encoding: str, pixels: np.ndarray, pad: int, big: bool, stamp: int = 5) -> object:
    """An Image as another driver might publish it: padded rows, chosen byte order (built row by row)."""
    wire = pixels.dtype.newbyteorder(">" if big else "<")
    rows = [row.astype(wire).tobytes() + bytes(range(pad)) for row in pixels]
    row_bytes = len(rows[0]) - pad
    return make(
        IMAGE_TYPE, header=header_msg(stamp, "cam"), height=pixels.shape[0], width=pixels.shape[1],
        encoding=encoding, is_bigendian=int(big), step=row_bytes + pad, data=np.frombuffer(b"".join(rows), np.uint8),
    )


def _cdr(msg: object) -> object:
    return ts.deserialize(ts.serialize(msg, IMAGE_TYPE), IMAGE_TYPE)


@pytest.mark.parametrize("encoding", sorted(IMAGE_ENCODINGS))
def test_round_trip_through_cdr_every_encoding(encoding):
    frame = ImageFrame(1_700_000_000_123_456_789, "camera_color_optical_frame", encoding,
                       _random_pixels(encoding, 7, 9, 3))
    msg = image_to_msg(frame)
    bpp = IMAGE_ENCODINGS[encoding][0].itemsize * IMAGE_ENCODINGS[encoding][1]
    assert (msg.step, msg.is_bigendian, msg.height, msg.width) == (9 * bpp, 0, 7, 9)
    back = image_from_msg(_cdr(msg))
    assert (back.stamp, back.frame_id, back.encoding) == (frame.stamp, frame.frame_id, encoding)
    assert back.data.dtype == frame.data.dtype
    np.testing.assert_array_equal(back.data, frame.data)


def test_written_bytes_are_row_major_little_endian():
    data = np.array([[1, 258], [515, 772]], dtype=np.uint16)
    msg = image_to_msg(ImageFrame(0, "f", "16UC1", data))
    assert bytes(msg.data) == bytes([1, 0, 2, 1, 3, 2, 4, 3])


@settings(max_examples=60, deadline=None)
@given(
    encoding=st.sampled_from(sorted(IMAGE_ENCODINGS)),
    h=st.integers(1, 11), w=st.integers(1, 11), pad=st.integers(0, 9), big=st.booleans(), seed=st.integers(0, 2**16),
)
def test_reader_honours_step_padding_and_endianness(encoding, h, w, pad, big, seed):
    pixels = _random_pixels(encoding, h, w, seed)
    back = image_from_msg(_cdr(_foreign_image(encoding, pixels, pad, big)))
    assert back.data.dtype == pixels.dtype and back.data.dtype.isnative
    np.testing.assert_array_equal(back.data, pixels)


def test_nan_and_inf_depth_values_survive():
    depth = np.array([[np.nan, 1.5], [np.inf, -np.inf]], dtype=np.float32)
    back = image_from_msg(_cdr(_foreign_image("32FC1", depth, 4, True)))
    np.testing.assert_array_equal(back.data, depth)


def test_pressure_map_round_trip_and_encoding_check():
    values = np.random.default_rng(1).random((6, 8), dtype=np.float32)
    pm = PressureMap(42, "gelsight_skin", values)
    msg = pressure_to_msg(pm)
    assert msg.encoding == "32FC1"
    back = pressure_from_msg(_cdr(msg))
    np.testing.assert_array_equal(back.values, values)
    assert (back.stamp, back.frame_id) == (42, "gelsight_skin")
    mono = image_to_msg(ImageFrame(0, "f", "mono8", np.zeros((2, 2), np.uint8)))
    with pytest.raises(ValidationError, match="mono8"):
        pressure_from_msg(mono)


def test_bad_images_are_refused_by_field():
    good = image_to_msg(ImageFrame(0, "f", "rgb8", np.zeros((2, 3, 3), np.uint8)))
    raw = np.asarray(good.data)

    def variant(**kw):
        fields = dict(header=good.header, height=2, width=3, encoding="rgb8", is_bigendian=0, step=9, data=raw)
        fields.update(kw)
        return make(IMAGE_TYPE, **fields)

    with pytest.raises(ValidationError, match="'yuv422'"):
        image_from_msg(variant(encoding="yuv422"))
    with pytest.raises(ValidationError, match="Image.step"):
        image_from_msg(variant(step=8))
    with pytest.raises(ValidationError, match="Image.data: 18 bytes, expected .* 20"):
        image_from_msg(variant(step=10))
    with pytest.raises(ValidationError, match="Image.data: 17 bytes"):
        image_from_msg(variant(data=raw[:-1]))
    with pytest.raises(ValidationError, match="empty"):
        image_from_msg(variant(height=0, data=raw[:0]))
