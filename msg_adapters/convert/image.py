# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""ImageFrame / PressureMap <-> sensor_msgs/Image.

Why a careful reader: cameras and drivers pad rows (``step`` > width * bytes per pixel) and some
publish big-endian 16/32-bit data. Reading honours both with numpy views (no per-pixel Python);
writing always emits unpadded little-endian rows (``step = width * bpp``, ``is_bigendian = 0``), the
form every ROS tool expects on x86/ARM.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tactile_field_ros.types import IMAGE_ENCODINGS, ImageFrame, PressureMap, ValidationError
from tactile_field_ros_msg_adapters.convert._backend import as_numpy, make
from tactile_field_ros_msg_adapters.convert.stamps import header_msg, read_header

__all__ = ["IMAGE_TYPE", "image_array", "image_from_msg", "image_to_msg", "pressure_from_msg", "pressure_to_msg"]

IMAGE_TYPE = "sensor_msgs/msg/Image"


def _array_to_msg(stamp: int, frame_id: str, encoding: str, data: np.ndarray) -> Any:
    dtype, channels = IMAGE_ENCODINGS[encoding]
    arr = np.ascontiguousarray(data, dtype=dtype.newbyteorder("<"))
    height, width = int(arr.shape[0]), int(arr.shape[1])
    step = width * channels * dtype.itemsize
    return make(
        IMAGE_TYPE,
        header=header_msg(stamp, frame_id),
        height=height,
        width=width,
        encoding=encoding,
        is_bigendian=0,
        step=step,
        data=arr.reshape(-1).view(np.uint8),
    )


def image_to_msg(frame: ImageFrame) -> Any:
    """sensor_msgs/Image of an ImageFrame (unpadded rows, little-endian)."""
    return _array_to_msg(frame.stamp, frame.frame_id, frame.encoding, frame.data)


def image_array(msg: Any) -> np.ndarray:
    """The pixels of a sensor_msgs/Image as a native-endian (H, W) or (H, W, C) array (a copy).

    Accepts the encodings in :data:`IMAGE_ENCODINGS`, any ``step`` >= width * bpp and either
    ``is_bigendian``. The data must hold exactly ``step * height`` bytes.
    """
    encoding = str(msg.encoding)
    if encoding not in IMAGE_ENCODINGS:
        raise ValidationError(f"Image.encoding: unsupported {encoding!r}, expected one of {sorted(IMAGE_ENCODINGS)}")
    dtype, channels = IMAGE_ENCODINGS[encoding]
    height, width, step = int(msg.height), int(msg.width), int(msg.step)
    if height <= 0 or width <= 0:
        raise ValidationError(f"Image.height/width: empty {encoding} image of {height} x {width}")
    row_bytes = width * channels * dtype.itemsize
    if step < row_bytes:
        raise ValidationError(
            f"Image.step: {step} bytes is shorter than a row of {width} {encoding} pixels ({row_bytes} bytes)"
        )
    raw = as_numpy(msg.data, np.uint8)
    if raw.size != step * height:
        raise ValidationError(
            f"Image.data: {raw.size} bytes, expected step * height = {step} * {height} = {step * height}"
        )
    wire = dtype.newbyteorder(">" if int(msg.is_bigendian) else "<")
    rows = raw.reshape(height, step)[:, :row_bytes]
    # One copy: drops row padding, swaps bytes if needed, and detaches from the message buffer.
    pixels = rows.view(wire).astype(dtype, order="C", copy=True)
    shape = (height, width) if channels == 1 else (height, width, channels)
    return pixels.reshape(shape)


def image_from_msg(msg: Any) -> ImageFrame:
    """ImageFrame of a sensor_msgs/Image (see :func:`image_array` for what is accepted)."""
    stamp, frame_id = read_header(msg.header, "Image.header")
    return ImageFrame(stamp, frame_id, str(msg.encoding), image_array(msg))


def pressure_to_msg(pressure: PressureMap) -> Any:
    """sensor_msgs/Image 32FC1 of a PressureMap (values in [0, 1])."""
    return _array_to_msg(pressure.stamp, pressure.frame_id, "32FC1", pressure.values)


def pressure_from_msg(msg: Any) -> PressureMap:
    """PressureMap of a 32FC1 sensor_msgs/Image; other encodings are refused by name."""
    if str(msg.encoding) != "32FC1":
        raise ValidationError(f"Image.encoding: a pressure map must be 32FC1, got {str(msg.encoding)!r}")
    stamp, frame_id = read_header(msg.header, "Image.header")
    return PressureMap(stamp, frame_id, image_array(msg))
