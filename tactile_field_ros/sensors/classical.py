# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Classical GelSight pressure estimator: no learned weights, only a calibration file.

image -> difference from the reference -> gradient table -> Poisson (DCT) height -> contact mask -> Winkler
pressure ``P = k * indentation`` -> mean over each of the 24x32 skin cells -> ``s = P / P_max``
clipped to [0, 1] (paper eq. 3). Each stage is vectorised numpy/OpenCV at 160x120, so one frame takes
a few milliseconds on one core (bench/pressure.py measures it).
"""

from __future__ import annotations

import numpy as np

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.sensors.calibration import GelSightCalibration
from tactile_field_ros.sensors.image_input import tactile_rgb
from tactile_field_ros.sensors.reference import reference_from_frames
from tactile_field_ros.types import ImageFrame, PressureMap, ValidationError


def pool_to_grid(values: np.ndarray, rows: int = mini.GRID_ROWS, cols: int = mini.GRID_COLS) -> np.ndarray:
    """Mean of ``values`` over a rows x cols partition (its size must be a multiple of the grid)."""
    h, w = values.shape
    if h % rows or w % cols:
        raise ValueError(f"pool_to_grid: a {h}x{w} map does not split into {rows}x{cols} equal cells")
    return values.reshape(rows, h // rows, cols, w // cols).mean(axis=(1, 3))


class ClassicalPressureEstimator:
    """Implements ``estimate(image) -> PressureMap`` from a :class:`GelSightCalibration`."""

    def __init__(self, calibration: GelSightCalibration) -> None:
        if not isinstance(calibration, GelSightCalibration):
            raise TypeError(f"ClassicalPressureEstimator: expected a GelSightCalibration, got "
                            f"{type(calibration).__name__}")
        self.calibration = calibration
        self._recon = calibration.reconstructor()

    @classmethod
    def from_file(cls, path: str) -> ClassicalPressureEstimator:
        """Load the calibration at ``path`` (see :meth:`GelSightCalibration.load`)."""
        return cls(GelSightCalibration.load(path))

    def rezero(self, frames: list[np.ndarray]) -> None:
        """Replace the reference with the median of fresh no-contact frames (a real sensor at start-up)."""
        ref = reference_from_frames(frames)
        if ref.shape != self.calibration.reference.shape:
            raise ValidationError(f"rezero: frames are {ref.shape}, the calibration expects "
                                  f"{self.calibration.reference.shape}")
        c = self.calibration
        self.calibration = GelSightCalibration(ref, c.lut, c.shrink_factor, c.blur_px, c.contact_threshold,
                                               c.height_floor_m, c.winkler_modulus_pa_per_m, c.p_max_pa,
                                               c.ball_radius_m, c.keep_depth_m, c.report)
        self._recon = self.calibration.reconstructor()

    def pressure_pa(self, rgb: np.ndarray) -> np.ndarray:
        """Pressure (Pa) on the reduced image grid for a (240, 320, 3) uint8 RGB array."""
        depth = self._recon.reconstruct(rgb).depth_m
        return depth * np.float32(self.calibration.winkler_modulus_pa_per_m)

    def estimate_array(self, rgb: np.ndarray) -> np.ndarray:
        """Normalised 24x32 pressures s in [0, 1] (float32) for an RGB array."""
        grid = pool_to_grid(self.pressure_pa(rgb)) / self.calibration.p_max_pa
        return np.clip(grid, 0.0, 1.0).astype(np.float32)

    def estimate(self, image: ImageFrame) -> PressureMap:
        """The pressure map of one tactile image, with the image's stamp and frame."""
        rgb = tactile_rgb(image)
        return PressureMap(image.stamp, image.frame_id, self.estimate_array(rgb))
