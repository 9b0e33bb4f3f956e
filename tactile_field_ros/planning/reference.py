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
    """Shortest start→goal path avoiding {field > tau}: Dijkstra on the grid, then any-angle shortening.

    Two searches pick candidate homotopy classes: 26-connected on the field's own voxels, and
    98-connected (moves up to 2 cells per axis) on voxels pooled 2x2x2, whose metric is ~3x closer to
    Euclidean, so a class that only *looks* shorter on the 26-grid is less often chosen. Both are pulled
    taut on the full-resolution grid and the shorter one is kept (every candidate is a valid path).
    """
    gf = field if isinstance(field, GridField) else GridField(field)
    s, g = check_query(gf, tau, start, goal)
    if gf.segment_max(s, g) <= tau:
        pts = np.stack([s, g])
        d = path_length(pts)
        return ReferencePath(pts, d, d, d)
    best: ReferencePath | None = None
    for coarsen, reach in ((1, 1), (2, 2)):
        try:
            grid_pts = _dijkstra_path(gf, tau, s, g, margin, coarsen, reach)
        except NoPathFoundError:
            if coarsen == 1:
                raise
            continue  # pooling closed a narrow passage; the fine search stands
        pts = np.vstack([s, grid_pts, g])
        pulled = _string_pull(gf, tau, pts)
        final = shorten_path(gf, tau, pulled, sweeps=sweeps)
        cand = ReferencePath(final, path_length(final), path_length(pts), path_length(pulled))
        if best is None or cand.length < best.length:
            best = cand
    assert best is not None
    return best


def _dijkstra_path(
    gf: GridField, tau: float, s: np.ndarray, g: np.ndarray, margin: float, coarsen: int = 1, reach: int = 1
) -> np.ndarray:
    """Cell-centre waypoints of the shortest grid path between the cells of s and g.

    Cells are ``coarsen``^3 voxel blocks (blocked if any voxel is); moves go up to ``reach`` cells per
    axis and are allowed only when every cell of the box they span is free, so each move is a valid
    straight motion on the voxel grid.
    """
    v = gf.voxel * coarsen
    box_lo = np.minimum.reduce([gf.lo, s, g]) - margin
    box_hi = np.maximum.reduce([gf.hi, s, g]) + margin
    pad_lo = np.ceil((gf.lo - box_lo) / v - 1e-9).astype(int)
    n_cells = np.ceil(gf.shape / coarsen).astype(int)
    pad_hi = np.ceil((box_hi - (gf.lo + n_cells * v)) / v - 1e-9).astype(int).clip(min=0)
    shape = tuple(int(x) for x in n_cells + pad_lo + pad_hi)
    origin = gf.lo - pad_lo * v
    blocked_fine = np.zeros(tuple(int(x) for x in n_cells * coarsen), dtype=bool)
    blocked_fine[: gf.shape[0], : gf.shape[1], : gf.shape[2]] = gf.values > tau
    pooled = blocked_fine.reshape(n_cells[0], coarsen, n_cells[1], coarsen, n_cells[2], coarsen).any(axis=(1, 3, 5))
    free = np.ones(shape, dtype=bool)
    free[tuple(slice(int(pad_lo[d]), int(pad_lo[d] + n_cells[d])) for d in range(3))] = ~pooled
    n = int(np.prod(shape))
    flat = np.arange(n).reshape(shape)
    strides = np.array([shape[1] * shape[2], shape[2], 1])
    rows, cols, weights = [], [], []
    steps = range(-reach, reach + 1)
    offsets = [o for o in itertools.product(steps, repeat=3) if o > (0, 0, 0) and np.gcd.reduce(np.abs(o)) == 1]
    for o in offsets:
        # Source cells p for which p + o stays inside the grid.
        src = tuple(slice(max(0, -o[d]), shape[d] - max(0, o[d])) for d in range(3))
        ok = np.ones(free[src].shape, dtype=bool)
        # Every cell of the box spanned by the move must be free (no corner cutting).
        for sub in itertools.product(*[range(min(0, o[d]), max(0, o[d]) + 1) for d in range(3)]):
            ok &= free[tuple(_shift(src[d], sub[d]) for d in range(3))]
        a = flat[src][ok]
        rows.append(a)
        cols.append(a + int(np.dot(o, strides)))
        weights.append(np.full(a.shape[0], float(np.linalg.norm(np.asarray(o) * v))))
    graph = sparse.csr_matrix(
        (np.concatenate(weights), (np.concatenate(rows), np.concatenate(cols))), shape=(n, n)
    )

    def cell(p: np.ndarray) -> int:
        idx = np.clip(np.floor((p - origin) / v).astype(int), 0, np.asarray(shape) - 1)
        if not free[tuple(idx)]:
            raise NoPathFoundError(f"reference: the cell of {p.tolist()} is blocked at coarsening {coarsen}")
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
