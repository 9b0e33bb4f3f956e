# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A planner's view of a voxel field: nearest-voxel lookups and exact segment traversal.

Planners ask two questions millions of times: "is this point free?" and "does this segment stay free /
how much field does it cross?". Both are answered here on the *piecewise-constant* (nearest-voxel)
reading of the grid, which is the same reading the paper's superlevel sets use (a voxel belongs to
M_tau when its value exceeds tau). Outside the grid the field is 0, i.e. free.

Segments are not sampled at a fixed step: they are cut at every voxel plane they cross, so each piece
lies in exactly one voxel. Checking one point per piece therefore visits every voxel the segment passes
through (an exact "supercover" test, finer than any sampling step, including half a voxel), and the
line integral of the field is exact for the nearest-voxel field.
"""

from __future__ import annotations

import math

import numpy as np
from scipy import ndimage

from tactile_field_ros.types import VoxelGrid
from tactile_field_ros.validation import ValidationError, as_finite_array

__all__ = ["GridField", "as_point", "as_voxel_grid", "path_length"]


def as_voxel_grid(field: VoxelGrid | np.ndarray) -> VoxelGrid:
    """Accept the core grid type or a bare (D, H, W) array over the normalized cube [-1, 1]^3."""
    if isinstance(field, VoxelGrid):
        return field
    if isinstance(field, np.ndarray):
        if field.ndim != 3:
            raise ValidationError(f"field: expected a (D, H, W) array or a VoxelGrid, got shape {field.shape}")
        return VoxelGrid.unit_cube(field)
    raise TypeError(f"field: expected a VoxelGrid or a (D, H, W) numpy array, got {type(field).__name__}")


def as_point(value: object, name: str) -> np.ndarray:
    """A finite (3,) float64 point, refused with a message naming ``name`` otherwise."""
    return as_finite_array(value, name, shape=(3,))


class GridField:
    """Nearest-voxel field lookups over a :class:`VoxelGrid`, vectorized or O(1) per point."""

    def __init__(self, grid: VoxelGrid | np.ndarray) -> None:
        grid = as_voxel_grid(grid)
        self.grid = grid
        self.values = np.ascontiguousarray(grid.values, dtype=np.float32)
        self.shape = np.asarray(self.values.shape, dtype=np.int64)
        self.lo = np.asarray(grid.bounds_min, dtype=np.float64)
        self.hi = np.asarray(grid.bounds_max, dtype=np.float64)
        self.voxel = (self.hi - self.lo) / self.shape
        self._flat = self.values.ravel()
        self._strides = np.array([self.shape[1] * self.shape[2], self.shape[2], 1], dtype=np.int64)
        # Plain-Python copies for the per-state O(1) path (no numpy call overhead per state).
        self._lo_t = tuple(float(v) for v in self.lo)
        self._inv_t = tuple(float(v) for v in 1.0 / self.voxel)
        self._shape_t = tuple(int(v) for v in self.shape)
        self._clearance: dict[float, np.ndarray] = {}

    @property
    def min_voxel(self) -> float:
        """The smallest voxel edge: the unit for motion-checking resolutions."""
        return float(self.voxel.min())

    def values_at(self, points: np.ndarray) -> np.ndarray:
        """Field values at (N, 3) points by nearest voxel, 0 outside the grid."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        return self._values_at_index(np.floor((pts - self.lo) / self.voxel).astype(np.int64))

    def _values_at_index(self, idx: np.ndarray) -> np.ndarray:
        inside = np.all((idx >= 0) & (idx < self.shape), axis=1)
        out = np.zeros(idx.shape[0], dtype=np.float32)
        out[inside] = self._flat[idx[inside] @ self._strides]
        return out

    def value_at(self, x: float, y: float, z: float) -> float:
        """One lookup in plain Python arithmetic: the per-state validity path of the planner."""
        lo, inv, shape = self._lo_t, self._inv_t, self._shape_t
        i = int((x - lo[0]) * inv[0] // 1)
        j = int((y - lo[1]) * inv[1] // 1)
        k = int((z - lo[2]) * inv[2] // 1)
        if 0 <= i < shape[0] and 0 <= j < shape[1] and 0 <= k < shape[2]:
            return float(self.values[i, j, k])
        return 0.0

    def clearance_map(self, tau: float) -> np.ndarray:
        """Per voxel, a lower bound (metres) on the distance from any point of it to {field > tau}.

        From the Euclidean distance transform between voxel centres, minus one voxel diagonal (half for
        the point's offset from its centre, half for the obstacle voxel's extent). It lets a motion
        validator accept a segment a→b in O(1) when clearance(a) + clearance(b) > |b - a|: the two
        balls then cover the segment and contain no obstacle. Cached per tau.
        """
        key = float(tau)
        if key not in self._clearance:
            blocked = self.values > key
            if not blocked.any():
                clr = np.full(self.values.shape, np.inf)
            else:
                dist = ndimage.distance_transform_edt(~blocked, sampling=self.voxel)
                clr = np.maximum(dist - float(np.linalg.norm(self.voxel)), 0.0)
            self._clearance[key] = clr
        return self._clearance[key]

    def clearance_at(self, clearance: np.ndarray, x: float, y: float, z: float) -> float:
        """Look up :meth:`clearance_map` at a point (O(1), plain Python).

        A point outside the grid uses its projection onto the grid box, which is no farther from any
        obstacle (obstacles lie inside the box).
        """
        lo, inv, shape = self._lo_t, self._inv_t, self._shape_t
        i = min(max(int((x - lo[0]) * inv[0] // 1), 0), shape[0] - 1)
        j = min(max(int((y - lo[1]) * inv[1] // 1), 0), shape[1] - 1)
        k = min(max(int((z - lo[2]) * inv[2] // 1), 0), shape[2] - 1)
        return float(clearance[i, j, k])

    def segment_pieces(self, a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Cut segment a→b at every voxel plane it crosses inside the grid.

        Returns the field value in each piece and each piece's length (metres). Pieces outside the grid
        carry 0. Cost is O(number of voxels crossed), all in numpy.
        """
        a = np.asarray(a, dtype=np.float64)
        b = np.asarray(b, dtype=np.float64)
        ua = (a - self.lo) / self.voxel
        du = (b - a) / self.voxel
        cuts = [np.array([0.0, 1.0])]
        for d in range(3):
            if du[d] == 0.0:
                continue
            u0, u1 = ua[d], ua[d] + du[d]
            first = max(int(np.floor(min(u0, u1))) + 1, 0)
            last = min(int(np.ceil(max(u0, u1))) - 1, int(self.shape[d]))
            if last >= first:
                cuts.append((np.arange(first, last + 1, dtype=np.float64) - u0) / du[d])
        # Duplicate cuts (a segment through a voxel edge) only add zero-length pieces whose voxel the
        # segment touches anyway, so a plain sort is enough.
        t = np.sort(np.concatenate(cuts))
        mids = 0.5 * (t[:-1] + t[1:])
        idx = np.floor(ua + mids[:, None] * du).astype(np.int64)
        inside = np.all((idx >= 0) & (idx < self.shape), axis=1)
        vals = np.zeros(idx.shape[0], dtype=np.float32)
        vals[inside] = self._flat[idx[inside] @ self._strides]
        length = math.sqrt(float(np.dot(b - a, b - a)))
        return vals, (t[1:] - t[:-1]) * length

    def segment_max(self, a: np.ndarray, b: np.ndarray) -> float:
        """Largest field value on any voxel the segment a→b passes through (endpoints included)."""
        vals, _ = self.segment_pieces(a, b)
        ends = self.values_at(np.stack([a, b]))
        return float(max(vals.max(initial=0.0), ends.max()))

    def segment_integral(self, a: np.ndarray, b: np.ndarray) -> float:
        """Exact ∫ S ds along a→b for the nearest-voxel field."""
        vals, lens = self.segment_pieces(a, b)
        return float(np.dot(vals.astype(np.float64), lens))

    def path_max(self, points: np.ndarray) -> float:
        """Largest field value met anywhere along a polyline (every crossed voxel is visited)."""
        pts = _as_path(points)
        if pts.shape[0] == 1:
            return float(self.values_at(pts)[0])
        return max(self.segment_max(pts[i], pts[i + 1]) for i in range(pts.shape[0] - 1))

    def path_integral(self, points: np.ndarray) -> float:
        """∫ S ds along a polyline (the interaction a path accumulates)."""
        pts = _as_path(points)
        return float(sum(self.segment_integral(pts[i], pts[i + 1]) for i in range(pts.shape[0] - 1)))

    def path_enters(self, points: np.ndarray, tau: float) -> bool:
        """True when any voxel crossed by the polyline has a value > tau (the path collides with M_tau)."""
        return self.path_max(points) > tau


def _as_path(points: np.ndarray) -> np.ndarray:
    pts = as_finite_array(points, "path points", shape=(None, 3))
    if pts.shape[0] == 0:
        raise ValidationError("path points: a path needs at least one point")
    return pts


def path_length(points: np.ndarray) -> float:
    """Euclidean length of a polyline (N, 3)."""
    pts = _as_path(points)
    return float(np.linalg.norm(np.diff(pts, axis=0), axis=1).sum())
