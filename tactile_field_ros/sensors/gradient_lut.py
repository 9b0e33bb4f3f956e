# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Lookup table from a pixel's colour change to the gel's surface gradient there.

Three lights of different colours shine on the gel from different sides, so the change of the
(R, G, B) triple from the reference frame encodes the local surface slope (photometric stereo, as
in the original GelSight papers). The table bins the colour difference on a regular 3-D grid and
stores the mean gradient of the calibration pixels that fell into each bin; bins no calibration
pixel reached take the value of the nearest filled bin, so every colour maps to something. A lookup
is one integer index per pixel, which is what makes the classical estimator fast.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage


@dataclass(frozen=True)
class GradientLUT:
    """``table[i, j, k] = (dz/dx, dz/dy)`` for colour differences in bin (i, j, k).

    Bin ``i`` of a channel covers differences ``[lo + i * step, lo + (i + 1) * step)``; values beyond
    the range use the edge bins. ``counts`` is how many calibration pixels filled each bin (0 = filled
    from the nearest neighbour), kept so a calibration can report its coverage.
    """

    table: np.ndarray
    counts: np.ndarray
    lo: float
    step: float

    def __post_init__(self) -> None:
        b = self.table.shape[0]
        if self.table.shape != (b, b, b, 2):
            raise ValueError(f"GradientLUT.table: expected shape (B, B, B, 2), got {self.table.shape}")
        if self.counts.shape != (b, b, b):
            raise ValueError(f"GradientLUT.counts: expected shape ({b}, {b}, {b}), got {self.counts.shape}")
        if not self.step > 0:
            raise ValueError(f"GradientLUT.step: must be positive, got {self.step}")

    @property
    def bins(self) -> int:
        """Bins per colour channel."""
        return int(self.table.shape[0])

    def flat_index(self, diff: np.ndarray) -> np.ndarray:
        """Flat bin index of each colour difference (..., 3) -> (...)."""
        b = self.bins
        q = np.floor((diff - np.float32(self.lo)) * np.float32(1.0 / self.step)).astype(np.int32)
        np.clip(q, 0, b - 1, out=q)
        return (q[..., 0] * b + q[..., 1]) * b + q[..., 2]

    def lookup(self, diff: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Gradients (gx, gy) for colour differences of shape (..., 3)."""
        g = self.table.reshape(-1, 2)[self.flat_index(diff)]
        return g[..., 0], g[..., 1]

    @classmethod
    def fit(cls, diffs: np.ndarray, gx: np.ndarray, gy: np.ndarray, bins: int = 64, lo: float = -128.0,
            step: float = 4.0) -> GradientLUT:
        """Mean gradient per colour bin from calibration samples (N, 3), (N,), (N,)."""
        diffs = np.asarray(diffs, dtype=np.float32).reshape(-1, 3)
        gx = np.asarray(gx, dtype=np.float64).ravel()
        gy = np.asarray(gy, dtype=np.float64).ravel()
        if not diffs.shape[0] == gx.size == gy.size:
            raise ValueError(f"GradientLUT.fit: {diffs.shape[0]} colour samples but {gx.size}/{gy.size} gradients")
        if diffs.shape[0] == 0:
            raise ValueError("GradientLUT.fit: no calibration samples")
        empty = cls(np.zeros((bins, bins, bins, 2), np.float32), np.zeros((bins, bins, bins), np.int64), lo, step)
        idx = empty.flat_index(diffs)
        n = bins**3
        counts = np.bincount(idx, minlength=n)
        sx = np.bincount(idx, weights=gx, minlength=n)
        sy = np.bincount(idx, weights=gy, minlength=n)
        filled = counts > 0
        table = np.zeros((n, 2), np.float64)
        table[filled, 0] = sx[filled] / counts[filled]
        table[filled, 1] = sy[filled] / counts[filled]
        table = table.reshape(bins, bins, bins, 2)
        filled3 = filled.reshape(bins, bins, bins)
        # every empty bin copies its nearest filled bin (Euclidean in colour space)
        _, nearest = ndimage.distance_transform_edt(~filled3, return_indices=True)
        table = table[nearest[0], nearest[1], nearest[2]]
        return cls(table.astype(np.float32), counts.reshape(bins, bins, bins), float(lo), float(step))
