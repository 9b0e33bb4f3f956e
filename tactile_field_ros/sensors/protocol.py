# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What every GelSight pressure estimator offers, so nodes and benches can swap them."""

from __future__ import annotations

from typing import Protocol, runtime_checkable

import numpy as np

from tactile_field_ros.types import ImageFrame, PressureMap


@runtime_checkable
class PressureEstimator(Protocol):
    """Tactile image in, normalised 24x32 pressure map (paper eq. 3) out."""

    def estimate(self, image: ImageFrame) -> PressureMap:
        """The pressure map of one 320x240 rgb8/bgr8 tactile image (same stamp and frame)."""
        ...

    def estimate_array(self, rgb: np.ndarray) -> np.ndarray:
        """The same for a (240, 320, 3) uint8 RGB array: (24, 32) float32 in [0, 1]."""
        ...
