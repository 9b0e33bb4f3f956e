# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The no-contact reference frame that every tactile image is compared against.

The gel's appearance at rest (uneven illumination, marker dots, unit-to-unit differences) is far
larger than the shading a press adds, so estimators look at the difference from a reference taken
while nothing touches the sensor (gsrobotics zeroes on its first 50 frames, gs_sdk loads a
background image). A per-pixel median of several frames removes the camera noise and ignores a
frame or two in which something brushed the gel.
"""

from __future__ import annotations

from collections.abc import Iterable

import numpy as np

from tactile_field_ros.types import ValidationError


def reference_from_frames(frames: Iterable[np.ndarray], max_frames: int | None = None) -> np.ndarray:
    """Per-pixel median of (H, W, 3) uint8 no-contact frames as float32 (at most ``max_frames`` used)."""
    stack = []
    for frame in frames:
        arr = np.asarray(frame)
        if arr.ndim != 3 or arr.shape[2] != 3 or arr.dtype != np.uint8:
            raise ValidationError(f"reference frame {len(stack)}: expected (H, W, 3) uint8, "
                                  f"got {arr.dtype} {arr.shape}")
        if stack and arr.shape != stack[0].shape:
            raise ValidationError(f"reference frame {len(stack)}: shape {arr.shape} differs from {stack[0].shape}")
        stack.append(arr)
        if max_frames is not None and len(stack) >= max_frames:
            break
    if not stack:
        raise ValidationError("reference frames: need at least one no-contact frame, got none")
    return np.median(np.stack(stack), axis=0).astype(np.float32)
