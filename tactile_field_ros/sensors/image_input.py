# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Checks and conversions for tactile images entering a pressure estimator.

Both estimators take the Mini's cropped-and-resized 320x240 colour stream. A wrong size or
encoding is a configuration mistake (wrong driver crop, a mono camera) that would otherwise give
silently wrong pressures, so it is refused with a message naming the field and what was expected.
"""

from __future__ import annotations

import cv2
import numpy as np

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.types import ImageFrame, ValidationError

#: Encodings a tactile image may arrive in (converted to RGB order internally).
COLOUR_ENCODINGS = ("rgb8", "bgr8")


def tactile_rgb(image: ImageFrame, width: int = mini.IMAGE_WIDTH, height: int = mini.IMAGE_HEIGHT) -> np.ndarray:
    """The (height, width, 3) uint8 RGB array of ``image``, or a ValidationError saying what is wrong."""
    if not isinstance(image, ImageFrame):
        raise TypeError(f"tactile image: expected an ImageFrame, got {type(image).__name__}")
    if image.encoding not in COLOUR_ENCODINGS:
        raise ValidationError(
            f"ImageFrame.encoding: a GelSight pressure estimator needs one of {COLOUR_ENCODINGS}, "
            f"got {image.encoding!r}")
    if image.width != width or image.height != height:
        raise ValidationError(
            f"ImageFrame.data: a GelSight Mini tactile image must be {width}x{height} (W x H, after the driver's "
            f"crop and resize), got {image.width}x{image.height}")
    data = image.data
    return data[:, :, ::-1] if image.encoding == "bgr8" else data


def check_rgb_array(data: np.ndarray, width: int, height: int, field: str) -> np.ndarray:
    """Validate a raw (height, width, 3) uint8 frame array (for reference and calibration frames)."""
    arr = np.asarray(data)
    if arr.dtype != np.uint8 or arr.shape != (height, width, 3):
        raise ValidationError(f"{field}: expected a ({height}, {width}, 3) uint8 RGB frame, got {arr.dtype} "
                              f"{arr.shape}")
    return arr


def shrink(rgb: np.ndarray, factor: int) -> np.ndarray:
    """Float32 image averaged over ``factor`` x ``factor`` blocks (area resampling; 1 = just convert)."""
    img = np.asarray(rgb, dtype=np.float32)
    if factor == 1:
        return img
    h, w = img.shape[:2]
    return cv2.resize(img, (w // factor, h // factor), interpolation=cv2.INTER_AREA)
