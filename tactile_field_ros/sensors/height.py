# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Gel indentation from one tactile image: colour difference -> gradients -> Poisson height.

The steps follow the classical GelSight pipeline (gsrobotics, gs_sdk): subtract the no-contact
reference, smooth the difference (camera noise would otherwise be integrated into drift), look up
per-pixel gradients, integrate them with the DCT Poisson solver, and set the free constant so that
the untouched gel sits at zero. Everything runs at a reduced resolution (``shrink``, 2 by default:
160x120 for the Mini's 320x240 stream): the pressure grid is 24x32 anyway, averaging 2x2 pixels
halves the noise, and it keeps a frame well inside the 10 ms budget.

Poisson integration spreads a little height past the rim of a contact (the smoothed gradients
do not stop sharply), so the indentation is kept only inside the filled outline of the pixels
whose colour changed, or where it is clearly deep (``keep_depth_m``: the interior of a flat
contact that crosses the pad's edge is not enclosed by any outline but is deep).

The gel can only be pushed in, so the rest level is the low end of the height distribution over
the pixels whose colour did not change; a low percentile rather than the minimum keeps one noisy
pixel from setting it. A contact that covers the whole pad with no edge in view shows no gradient
and cannot be measured this way (nor on a real GelSight without texture).
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.sensors.gradient_lut import GradientLUT
from tactile_field_ros.sensors.image_input import shrink
from tactile_field_ros.sensors.poisson import PoissonSolver

#: Percentile of the quiet pixels' heights taken as the untouched gel level.
REST_PERCENTILE = 5.0


@dataclass(frozen=True)
class HeightResult:
    """Indentation (m, >= 0, into the gel) and colour-change magnitude on the reduced grid."""

    depth_m: np.ndarray
    colour_change: np.ndarray


class HeightReconstructor:
    """Turns full-resolution RGB tactile frames into indentation maps (one instance per calibration)."""

    def __init__(self, reference: np.ndarray, lut: GradientLUT, shrink_factor: int, blur_px: float,
                 contact_threshold: float, height_floor_m: float, keep_depth_m: float = 4e-5,
                 sensing_size_m: tuple[float, float] = (mini.SENSING_WIDTH_M, mini.SENSING_HEIGHT_M)) -> None:
        ref = np.asarray(reference, dtype=np.float32)
        if ref.ndim != 3 or ref.shape[2] != 3:
            raise ValueError(f"HeightReconstructor.reference: expected (H, W, 3), got {ref.shape}")
        h, w = ref.shape[:2]
        if shrink_factor < 1 or h % shrink_factor or w % shrink_factor:
            raise ValueError(f"HeightReconstructor.shrink_factor: {shrink_factor} must divide the image size {w}x{h}")
        self.lut = lut
        self.shrink_factor = int(shrink_factor)
        self.blur_px = float(blur_px)
        self.contact_threshold = float(contact_threshold)
        self.height_floor_m = float(height_floor_m)
        self.keep_depth_m = float(keep_depth_m)
        self.ref_small = shrink(ref, self.shrink_factor)
        self.shape = self.ref_small.shape[:2]
        # metres per reduced pixel along x (columns) and y (rows); the Mini's pixels are not square
        self.pixel_m = (sensing_size_m[0] / self.shape[1], sensing_size_m[1] / self.shape[0])
        self.solver = PoissonSolver(self.shape)

    def colour_difference(self, rgb: np.ndarray) -> np.ndarray:
        """Smoothed (h, w, 3) float32 difference of a full-resolution frame from the reference."""
        diff = shrink(rgb, self.shrink_factor) - self.ref_small
        if self.blur_px > 0:
            diff = cv2.GaussianBlur(diff, (0, 0), self.blur_px)
        return diff

    def gradients(self, diff: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Indentation slopes (d depth / dx, d depth / dy), dimensionless, from colour differences."""
        return self.lut.lookup(diff)

    def depth_from_gradients(self, gx: np.ndarray, gy: np.ndarray, colour_change: np.ndarray) -> np.ndarray:
        """Integrate slopes to an indentation map zeroed at the untouched gel and floored at the noise level."""
        height = self.solver.integrate(gx * np.float32(self.pixel_m[0]), gy * np.float32(self.pixel_m[1]))
        quiet = height[colour_change < self.contact_threshold]
        pool = quiet if quiet.size >= 0.05 * height.size else height.ravel()
        k = max(int(pool.size * REST_PERCENTILE / 100.0), 0)
        rest = np.partition(pool, k)[k]
        depth = height - rest
        depth[depth < self.height_floor_m] = 0.0
        return depth

    def reconstruct(self, rgb: np.ndarray) -> HeightResult:
        """Indentation map of one full-resolution (H, W, 3) RGB frame."""
        diff = self.colour_difference(rgb)
        change = np.sqrt(np.einsum("ijk,ijk->ij", diff, diff))
        gx, gy = self.gradients(diff)
        depth = self.depth_from_gradients(gx, gy, change)
        return HeightResult(depth * self.contact_mask(change, depth), change)

    def contact_mask(self, colour_change: np.ndarray, depth: np.ndarray) -> np.ndarray:
        """Filled outlines of the changed pixels, plus every pixel deeper than ``keep_depth_m``."""
        changed = (colour_change > self.contact_threshold).astype(np.uint8)
        contours, _ = cv2.findContours(changed, cv2.RETR_EXTERNAL, cv2.CHAIN_APPROX_SIMPLE)
        filled = np.zeros_like(changed)
        cv2.drawContours(filled, contours, -1, 1, thickness=-1)
        return (filled > 0) | (depth > self.keep_depth_m)
