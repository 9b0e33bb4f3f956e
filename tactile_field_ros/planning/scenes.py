# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Small analytic tactile fields for planning benches, tests and the cost-aware experiment.

They mimic the paper's three kinds in the normalized frame [-1, 1]^3 without the synthetic world's
renderer: a plant (rigid pot, stiff stem, compliant foliage whose pressure rises towards the core), a
light object (a box that slides away: low, uniform pressure) and a heavy object (a rigid mug). A
"prediction" is the ground truth blurred and perturbed; a geometry-only baseline is binary occupancy.
These are planning fixtures with known structure, not a stand-in for the learned model.
"""

from __future__ import annotations

import numpy as np
from scipy import ndimage

from tactile_field_ros.kinds import KINDS
from tactile_field_ros.types import VoxelGrid
from tactile_field_ros.validation import ValidationError

__all__ = ["KINDS", "ball_obstacle", "blurred_prediction", "occupancy_baseline", "synthetic_field"]


def _centres(n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    c = -1.0 + (np.arange(n) + 0.5) * 2.0 / n
    return np.meshgrid(c, c, c, indexing="ij")


def ball_obstacle(
    n: int, centre: tuple[float, float, float], radius: float, lo: float = 0.0, hi: float = 1.0, value: float = 1.0
) -> VoxelGrid:
    """A ball voxelized *conservatively* (a voxel is set when its cube meets the ball) on [lo, hi]^3.

    Conservative voxelization contains the true ball, so no collision-free path on this grid can be
    shorter than the analytic optimum around the ball: a shorter one means the collision check leaks.
    """
    h = (hi - lo) / n
    c = lo + (np.arange(n) + 0.5) * h
    axes = np.meshgrid(c, c, c, indexing="ij")
    # Distance from the centre to the nearest point of each voxel cube.
    d2 = sum(np.maximum(np.abs(ax - ce) - 0.5 * h, 0.0) ** 2 for ax, ce in zip(axes, centre))
    values = np.where(d2 < radius**2, value, 0.0).astype(np.float32)
    return VoxelGrid(values, np.full(3, lo, dtype=np.float64), np.full(3, hi, dtype=np.float64))


def synthetic_field(kind: str, n: int = 64, seed: int = 0) -> VoxelGrid:
    """Ground-truth-like field of one kind over [-1, 1]^3 (values in [0, 1])."""
    if kind not in KINDS:
        raise ValidationError(f"kind: expected one of {KINDS}, got {kind!r}")
    if n < 8:
        raise ValidationError(f"n: grid must have at least 8 voxels per axis, got {n}")
    rng = np.random.default_rng(seed)
    x, y, z = _centres(n)
    rho = np.hypot(x, y)
    s = np.zeros((n, n, n), dtype=np.float64)
    if kind == "plant":
        r2 = (x / 0.8) ** 2 + (y / 0.8) ** 2 + ((z + 0.35) / 0.6) ** 2
        lumps = ndimage.gaussian_filter(rng.standard_normal((n, n, n)), sigma=n / 24)
        lumps /= max(np.abs(lumps).max(), 1e-9)
        foliage = (r2 < 1.0) & (z > -0.9)
        s[foliage] = np.clip(0.05 + 0.2 * (1.0 - r2[foliage]) + 0.03 * lumps[foliage], 0.02, 0.28)
        s[(rho < 0.06) & (z > -0.55) & (z < 0.15)] = 0.5  # stem
        s[(rho < 0.3) & (z < -0.55)] = 0.9  # pot
    elif kind == "light":
        box = (np.abs(x) < 0.5) & (np.abs(y) < 0.35) & (z > -0.6) & (z < 0.2)
        s[box] = 0.18 + 0.02 * rng.standard_normal(int(box.sum()))
        s[box & (z > 0.12)] = 0.35  # a stiffer rim along the top edge
    else:
        mug = (rho < 0.4) & (z > -0.6) & (z < 0.3)
        s[mug] = 0.55
        s[mug & (rho > 0.32)] = 0.75  # rigid wall
    return VoxelGrid.unit_cube(np.clip(s, 0.0, 1.0).astype(np.float32))


def blurred_prediction(gt: VoxelGrid, seed: int = 0, sigma_voxels: float = 1.0, gain_noise: float = 0.1) -> VoxelGrid:
    """An imperfect "prediction": GT blurred by ``sigma_voxels`` with smooth multiplicative noise."""
    rng = np.random.default_rng(seed)
    blurred = ndimage.gaussian_filter(gt.values.astype(np.float64), sigma=sigma_voxels)
    gain = ndimage.gaussian_filter(rng.standard_normal(gt.values.shape), sigma=max(gt.shape) / 16)
    gain /= max(np.abs(gain).max(), 1e-9)
    values = np.clip(blurred * (1.0 + gain_noise * gain), 0.0, 1.0).astype(np.float32)
    return VoxelGrid(values, gt.bounds_min, gt.bounds_max, gt.frame_id, gt.stamp)


def occupancy_baseline(field: VoxelGrid, level: float = 0.02, dilate_voxels: int = 0) -> VoxelGrid:
    """Geometry-only field: 1 where ``field > level`` (optionally dilated, like inflated meshes), else 0."""
    occ = field.values > level
    if dilate_voxels > 0:
        occ = ndimage.binary_dilation(occ, iterations=dilate_voxels)
    return VoxelGrid(occ.astype(np.float32), field.bounds_min, field.bounds_max, field.frame_id, field.stamp)
