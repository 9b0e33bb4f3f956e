# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The density sigma(x) of paper eq. 1, from a callable or from a density-grid file.

Accepted density-grid file (``.npz``, read with ``allow_pickle=False``):

* ``density``: (D, H, W) float, sigma >= 0 sampled at cell centres, ``density[i, j, k]`` at
  ``bounds_min + (idx + 0.5) * (bounds_max - bounds_min) / shape`` for idx = (i, j, k) along
  (x, y, z) — the same convention as :class:`~tactile_field_ros.types.VoxelGrid`;
* ``bounds_min``, ``bounds_max``: (3,) metres in the object (NeRF) frame;
* optional ``frame_id``: 0-d string (default ``object``).

nerfstudio has no one-command density export; a grid like this is what one gets by evaluating the
trained field's density (``model.field.density_fn`` / ``get_density``) at the cell centres of a box
and saving the three arrays with ``numpy.savez``. NeRF densities are rarely exactly 0, so the
occupancy test sigma(x) > threshold takes a threshold (0 reproduces the paper's sigma(x) > 0 for
analytic worlds; a small positive value suits NeRF exports).

Between cell centres sigma is trilinearly interpolated; outside the box it is 0.
"""

from __future__ import annotations

import os
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from scipy.ndimage import map_coordinates

from tactile_field_ros.validation import NPZ_READ_ERRORS, ValidationError, as_finite_array, check_frame_id

#: sigma(x): (M, 3) metres -> (M,) densities >= 0.
DensityFn = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class DensityGrid:
    """A sampled density sigma over an axis-aligned box (see the module docstring for the layout)."""

    density: np.ndarray
    bounds_min: np.ndarray
    bounds_max: np.ndarray
    frame_id: str = "object"

    def __post_init__(self) -> None:
        dens = as_finite_array(self.density, "DensityGrid.density", ndim=3, dtype=np.float32)
        if min(dens.shape) < 1:
            raise ValidationError(f"DensityGrid.density: empty grid of shape {dens.shape}")
        if dens.size and float(dens.min()) < 0:
            raise ValidationError(f"DensityGrid.density: sigma must be >= 0, found {float(dens.min()):.6g}")
        lo = as_finite_array(self.bounds_min, "DensityGrid.bounds_min", shape=(3,))
        hi = as_finite_array(self.bounds_max, "DensityGrid.bounds_max", shape=(3,))
        if np.any(hi <= lo):
            raise ValidationError(f"DensityGrid.bounds_max: must exceed bounds_min on every axis, got {lo} .. {hi}")
        object.__setattr__(self, "density", dens)
        object.__setattr__(self, "bounds_min", lo)
        object.__setattr__(self, "bounds_max", hi)
        object.__setattr__(self, "frame_id", check_frame_id(self.frame_id, "DensityGrid.frame_id"))

    def __call__(self, points: np.ndarray) -> np.ndarray:
        """Density sigma at (M, 3) metric points, trilinear between cell centres, 0 outside the box."""
        pts = as_finite_array(points, "points", shape=(None, 3))
        size = (self.bounds_max - self.bounds_min) / np.asarray(self.density.shape)
        coords = ((pts - self.bounds_min) / size - 0.5).T
        inside = np.all((pts >= self.bounds_min) & (pts <= self.bounds_max), axis=1)
        vals = map_coordinates(self.density, coords, order=1, mode="nearest")
        return np.where(inside, np.maximum(vals, 0.0), 0.0).astype(np.float32)

    def occupied_bounds(self, threshold: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
        """Metric bounding box of the cells with sigma > threshold (the object's bounding box)."""
        idx = np.argwhere(self.density > threshold)
        if idx.size == 0:
            raise ValidationError(f"DensityGrid.density: no cell exceeds the occupancy threshold {threshold}")
        size = (self.bounds_max - self.bounds_min) / np.asarray(self.density.shape)
        return self.bounds_min + idx.min(axis=0) * size, self.bounds_min + (idx.max(axis=0) + 1) * size


def save_density_grid(path: str | os.PathLike[str], grid: DensityGrid) -> Path:
    """Write a density grid in the accepted layout."""
    path = Path(path)
    np.savez_compressed(path, density=grid.density, bounds_min=grid.bounds_min, bounds_max=grid.bounds_max,
                        frame_id=np.array(grid.frame_id))
    return path if path.suffix == ".npz" else path.with_name(path.name + ".npz")


def load_density_grid(path: str | os.PathLike[str]) -> DensityGrid:
    """Read a density-grid ``.npz`` (layout in the module docstring), refusing anything else clearly."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"density grid file not found: {path}")
    try:
        with np.load(path, allow_pickle=False) as data:
            missing = {"density", "bounds_min", "bounds_max"} - set(data.files)
            if missing:
                raise ValidationError(f"{path}: not a density grid, missing arrays {sorted(missing)}")
            frame = str(data["frame_id"]) if "frame_id" in data.files else "object"
            return DensityGrid(data["density"], data["bounds_min"], data["bounds_max"], frame)
    except ValidationError:
        raise
    except NPZ_READ_ERRORS as exc:
        raise ValidationError(f"{path}: cannot read as a density grid .npz: {exc}") from exc


def occupancy(sigma: DensityFn, points: np.ndarray, threshold: float = 0.0) -> np.ndarray:
    """The case test of eq. 5: sigma(x) > threshold at (M, 3) metric points, as a bool (M,) array."""
    vals = np.asarray(sigma(np.asarray(points, dtype=np.float64)), dtype=np.float64).reshape(-1)
    if vals.shape[0] != len(points):
        raise ValidationError(f"sigma: returned {vals.shape[0]} densities for {len(points)} points")
    if not np.all(np.isfinite(vals)) or np.any(vals < 0):
        raise ValidationError("sigma: densities must be finite and >= 0")
    return vals > threshold
