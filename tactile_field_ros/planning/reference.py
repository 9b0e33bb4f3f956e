# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A near-optimal reference path on the same grid, to measure how good RRT*'s paths are.

1. 26-connected Dijkstra over free voxels (scipy's csgraph) on a grid padded to cover start and goal
   (outside the field the world is free). A diagonal move is allowed only when every voxel of the
   2x2(x2) block it cuts through is free, so each graph edge is a valid straight motion.
2. Any-angle shortening: greedy string pulling (keep the farthest visible vertex, as Theta* does),
   then repeated subdivide-and-relax sweeps that slide each vertex towards its neighbours' chord as far
   as the exact segment check allows, and a final string pull. This converges to the taut path in the
   homotopy class Dijkstra chose, i.e. the shortest path up to the grid's own discretization.

It is slow-ish (seconds on a 100^3 grid) and meant for benches and tests, not for online planning.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse import csgraph

from tactile_field_ros.planning.grid_field import GridField, path_length
from tactile_field_ros.planning.ompl_setup import NoPathFoundError
from tactile_field_ros.planning.rrt_star import check_query
from tactile_field_ros.types import VoxelGrid

__all__ = ["ReferencePath", "reference_shortest_path", "shorten_path"]


@dataclass(frozen=True)
class ReferencePath:
    """The reference path and the lengths of its stages (grid path, string-pulled, relaxed)."""

    points: np.ndarray
    length: float
    grid_length: float
    pulled_length: float


def reference_shortest_path(
    field: VoxelGrid | np.ndarray | GridField,
    tau: float,
    start: object,
    goal: object,
    margin: float = 0.0,
    sweeps: int = 60,
) -> ReferencePath:
    """Shortest start→goal path avoiding {field > tau}: Dijkstra on the grid, then any-angle shortening."""
    gf = field if isinstance(field, GridField) else GridField(field)
    s, g = check_query(gf, tau, start, goal)
    if gf.segment_max(s, g) <= tau:
        pts = np.stack([s, g])
        d = path_length(pts)
        return ReferencePath(pts, d, d, d)
    grid_pts = _dijkstra_path(gf, tau, s, g, margin)
    pts = np.vstack([s, grid_pts, g])
    grid_len = path_length(pts)
    pulled = _string_pull(gf, tau, pts)
    pulled_len = path_length(pulled)
    final = shorten_path(gf, tau, pulled, sweeps=sweeps)
    return ReferencePath(final, path_length(final), grid_len, pulled_len)


def _dijkstra_path(gf: GridField, tau: float, s: np.ndarray, g: np.ndarray, margin: float) -> np.ndarray:
    """Voxel-centre waypoints of the 26-connected shortest path between the voxels of s and g."""
    v = gf.voxel
    box_lo = np.minimum.reduce([gf.lo, s, g]) - margin
    box_hi = np.maximum.reduce([gf.hi, s, g]) + margin
    pad_lo = np.ceil((gf.lo - box_lo) / v - 1e-9).astype(int)
    pad_hi = np.ceil((box_hi - gf.hi) / v - 1e-9).astype(int)
    shape = tuple(int(x) for x in gf.shape + pad_lo + pad_hi)
    origin = gf.lo - pad_lo * v
    free = np.ones(shape, dtype=bool)
    sl = tuple(slice(int(pad_lo[d]), int(pad_lo[d] + gf.shape[d])) for d in range(3))
    free[sl] = gf.values <= tau
    n = int(np.prod(shape))
    flat = np.arange(n).reshape(shape)
    rows, cols, weights = [], [], []
    offsets = [o for o in itertools.product((-1, 0, 1), repeat=3) if o > (0, 0, 0)]  # 13 forward moves
    for o in offsets:
        src = tuple(slice(0, shape[d] - 1) if o[d] == 1 else (slice(1, shape[d]) if o[d] == -1 else slice(None))
                    for d in range(3))
        ok = np.ones(free[src].shape, dtype=bool)
        # Every voxel of the block spanned by the move must be free (no corner cutting).
        for sub in itertools.product(*[(0, o[d]) if o[d] else (0,) for d in range(3)]):
            part = tuple(_shift(src[d], sub[d]) for d in range(3))
            ok &= free[part]
        a = flat[src][ok]
        rows.append(a)
        cols.append(a + int(np.dot(o, [shape[1] * shape[2], shape[2], 1])))
        weights.append(np.full(a.shape[0], float(np.linalg.norm(np.asarray(o) * v))))
    graph = sparse.csr_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    )

    def cell(p: np.ndarray) -> int:
        idx = np.clip(np.floor((p - origin) / v).astype(int), 0, np.asarray(shape) - 1)
        return int(np.ravel_multi_index(tuple(idx), shape))

    a, b = cell(s), cell(g)
    dist, pred = csgraph.dijkstra(graph, directed=False, indices=a, return_predecessors=True)
    if not np.isfinite(dist[b]):
        raise NoPathFoundError(f"reference: goal {g.tolist()} is not reachable from {s.tolist()} under tau={tau}")
    chain = [b]
    while chain[-1] != a:
        chain.append(int(pred[chain[-1]]))
    idx = np.array(np.unravel_index(np.array(chain[::-1]), shape)).T
    return origin + (idx + 0.5) * v


def _shift(sl: slice, k: int) -> slice:
    start = (sl.start or 0) + k
    stop = None if sl.stop is None else sl.stop + k
    return slice(start, stop)


def _free(gf: GridField, tau: float, a: np.ndarray, b: np.ndarray) -> bool:
    return gf.segment_max(a, b) <= tau


def _string_pull(gf: GridField, tau: float, pts: np.ndarray) -> np.ndarray:
    """Greedy any-angle shortcut: from each kept vertex jump to the farthest still-visible one."""
    out = [pts[0]]
    i = 0
    n = pts.shape[0]
    while i < n - 1:
        j = i + 1
        while j + 1 < n and _free(gf, tau, pts[i], pts[j + 1]):
            j += 1
        out.append(pts[j])
        i = j
    return np.array(out)


def shorten_path(gf: GridField, tau: float, pts: np.ndarray, sweeps: int = 60, tol: float = 1e-7) -> np.ndarray:
    """Pull a valid polyline taut: subdivide, slide vertices towards their neighbours' chord, re-pull.

    Each move keeps both adjacent segments free (exact check), so validity is preserved throughout.
    Stops when a sweep shortens the path by less than ``tol`` (relative).
    """
    pts = np.asarray(pts, dtype=np.float64)
    step = 2.0 * gf.min_voxel
    best = path_length(pts)
    for _ in range(sweeps):
        pts = _subdivide(pts, step)
        for k in range(1, pts.shape[0] - 1):
            prev, cur, nxt = pts[k - 1], pts[k], pts[k + 1]
            target = _closest_on_segment(cur, prev, nxt)
            lo, hi = 0.0, 1.0
            if _free(gf, tau, prev, target) and _free(gf, tau, target, nxt):
                pts[k] = target
                continue
            for _ in range(8):
                mid = 0.5 * (lo + hi)
                q = cur + mid * (target - cur)
                if _free(gf, tau, prev, q) and _free(gf, tau, q, nxt):
                    lo = mid
                else:
                    hi = mid
            pts[k] = cur + lo * (target - cur)
        pts = _string_pull(gf, tau, pts)
        length = path_length(pts)
        if best - length < tol * best:
            best = min(best, length)
            break
        best = length
    return pts


def _subdivide(pts: np.ndarray, step: float) -> np.ndarray:
    out = [pts[0]]
    for a, b in zip(pts[:-1], pts[1:]):
        k = max(1, int(np.ceil(np.linalg.norm(b - a) / step)))
        t = np.arange(1, k + 1)[:, None] / k
        out.extend(a + t * (b - a))
    return np.array(out)


def _closest_on_segment(p: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    d = b - a
    dd = float(np.dot(d, d))
    if dd == 0.0:
        return a.copy()
    t = min(max(float(np.dot(p - a, d)) / dd, 0.0), 1.0)
    return a + t * d
