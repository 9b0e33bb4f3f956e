# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The tactile field S(x) of paper eq. 5, at arbitrary points and (fast) on the normalized voxel grid.

S(x) = mean of the (at most) K largest pressures s_i among samples with ||p_i - x|| <= r, where the
density sigma(x) > 0 and at least one sample is that close; epsilon where sigma(x) > 0 and none is;
0 where sigma(x) = 0 ("occupied" below is the boolean sigma(x) > 0).

Defaults (in the normalized [-1, 1]^3 units the grid lives in):

* ``DEFAULT_RADIUS = 0.03``: 1.5 voxel edges at 100^3. It must exceed a voxel's half-diagonal
  (0.0173) so that every sample lying inside a voxel counts for that voxel's centre, and a little more
  bridges the millimetre-level misalignment between mocap-tracked touches and the NeRF surface
  (0.03 is ~3 mm on a 20 cm object) without smearing a touch over more than ~1.5 voxels.
* ``DEFAULT_K = 8``: averaging the 8 largest values ignores a single spurious hot pixel but stays a
  max-like statistic, so many light brushes near a firm press do not dilute the press (a plain mean
  would).
* ``DEFAULT_EPS = 0.01``: about the smallest pressure a GelSight Mini separates from noise (1% of
  P_max). Superlevel sets with tau >= eps then hold only touched regions, while tau < eps selects the
  whole sigma > 0 volume, as the paper's evaluation expects of low tau.

Ties: the result depends only on the multiset of the K largest values, never on which of several
equal values was picked, so ties need no index rule. Both implementations below reduce those K values
in one canonical order (descending, float64 accumulation, one shared routine), so they agree bit for
bit given the same inclusion test ``(dx*dx + dy*dy) + dz*dz <= r*r`` in float64 (the grid path is
compiled by numba without fast-math, so that order holds and no FMA is formed).
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy.spatial import cKDTree

from tactile_field_ros.fusion.grid import axis_centres
from tactile_field_ros.validation import ValidationError, as_array, as_finite_array

DEFAULT_RADIUS = 0.03
DEFAULT_K = 8
DEFAULT_EPS = 0.01

#: Cells and samples are indexed with int32 in the grid path (half the memory traffic of int64).
_INDEX_LIMIT = 2**31 - 1

def check_field_parameters(radius: float, k: int, eps: float) -> tuple[float, int, float]:
    """Validate r > 0, integer K >= 1 and eps > 0 (eq. 5 needs all three), returning them typed."""
    if not (isinstance(radius, int | float | np.floating) and math.isfinite(radius) and radius > 0):
        raise ValidationError(f"radius: must be a finite number > 0, got {radius!r}")
    if isinstance(k, bool) or not isinstance(k, int | np.integer) or k < 1:
        raise ValidationError(f"k: must be an integer >= 1, got {k!r}")
    if not (isinstance(eps, int | float | np.floating) and math.isfinite(eps) and eps > 0):
        raise ValidationError(f"eps: must be a finite number > 0, got {eps!r}")
    return float(radius), int(k), float(eps)


def _check_samples(points: object, pressures: object) -> tuple[np.ndarray, np.ndarray]:
    pts = as_finite_array(points, "points", shape=(None, 3), dtype=np.float64)
    s = as_finite_array(pressures, "pressures", ndim=1, dtype=np.float32)
    if s.shape[0] != pts.shape[0]:
        raise ValidationError(f"pressures: {s.shape[0]} values for {pts.shape[0]} points")
    return pts, s + np.float32(0.0)  # +0 turns -0.0 into 0.0 so sort keys of equal values agree


def mean_of_top_values(rows: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Mean of each row's first ``counts`` entries; rows hold values in descending order, zero-padded.

    The single reduction both implementations share: summing the same float64 matrix along its rows
    gives bit-identical sums, whatever way the values were found.
    """
    return (rows.sum(axis=1) / counts).astype(np.float32)


def tactile_field(
    points: np.ndarray,
    pressures: np.ndarray,
    queries: np.ndarray,
    occupied: np.ndarray,
    radius: float = DEFAULT_RADIUS,
    k: int = DEFAULT_K,
    eps: float = DEFAULT_EPS,
) -> np.ndarray:
    """Eq. 5 at arbitrary query points: (N, 3) samples, (N,) pressures, (M, 3) queries, (M,) occupied.

    Returns (M,) float32. A straightforward per-query cKDTree radius search (also the reference the
    grid path is benchmarked against); for a full voxel grid use :func:`tactile_field_on_grid`.
    Units are whatever the points and queries share.
    """
    radius, k, eps = check_field_parameters(radius, k, eps)
    pts, s = _check_samples(points, pressures)
    q = as_finite_array(queries, "queries", shape=(None, 3), dtype=np.float64)
    occ = as_array(occupied, "occupied", ndim=1)
    if occ.dtype != np.bool_:
        raise ValidationError(f"occupied: expected a bool array (sigma(x) > 0), got dtype {occ.dtype}")
    if occ.shape[0] != q.shape[0]:
        raise ValidationError(f"occupied: {occ.shape[0]} flags for {q.shape[0]} queries")
    out = np.zeros(q.shape[0], dtype=np.float32)
    occ_idx = np.flatnonzero(occ)
    out[occ_idx] = np.float32(eps)
    if pts.shape[0] == 0 or occ_idx.size == 0:
        return out
    tree = cKDTree(pts)
    r2 = radius * radius
    for start in range(0, occ_idx.size, 4096):
        block = occ_idx[start : start + 4096]
        # A hair wider than r, then the exact float64 test shared with the grid path.
        lists = tree.query_ball_point(q[block], radius * (1 + 1e-9) + 1e-12, return_sorted=False)
        rows = np.zeros((block.size, k), dtype=np.float64)
        counts = np.zeros(block.size, dtype=np.int64)
        for row, (qi, idx) in enumerate(zip(block, lists)):
            if not idx:
                continue
            idx = np.asarray(idx, dtype=np.int64)
            d = pts[idx] - q[qi]
            idx = idx[(d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) + d[:, 2] * d[:, 2] <= r2]
            if idx.size == 0:
                continue
            vals = s[idx]
            if vals.size > k:
                vals = np.partition(vals, vals.size - k)[vals.size - k :]
            vals = np.sort(vals)[::-1]
            rows[row, : vals.size] = vals
            counts[row] = vals.size
        hit = counts > 0
        out[block[hit]] = mean_of_top_values(rows[hit], counts[hit])
    return out


class _PaddedLattice:
    """The voxel grid over [-1, 1]^3 padded so that every reachable neighbour index stays in range.

    Samples are binned into cells that coincide with the voxels. A sample in cell i can reach voxel
    centres at most ``m = ceil(r/h + 1/2)`` voxels away per axis; samples up to m voxels outside the
    grid are kept, so the padding is 2m. Padding voxels are never occupied, which removes all bounds
    checks from the compiled loops.
    """

    n_sub = 3

    def __init__(self, shape: tuple[int, int, int], radius: float) -> None:
        self.shape = np.asarray(shape, dtype=np.int64)
        self.h = 2.0 / self.shape.astype(np.float64)
        self.m = np.ceil(radius / self.h + 0.5).astype(np.int64)
        self.pad = 2 * self.m
        self.pshape = self.shape + 2 * self.pad
        self.n_cells = int(np.prod(self.pshape))
        self.strides = np.array([self.pshape[1] * self.pshape[2], self.pshape[2], 1], dtype=np.int64)
        # Offsets o whose cell comes within r of the voxel centre (the 1e-9 margin absorbs rounding
        # in the binning): the stencil is symmetric, so it serves sample -> voxel and voxel -> cell.
        rng = [np.arange(-mm, mm + 1) for mm in self.m]
        o = np.stack(np.meshgrid(*rng, indexing="ij"), axis=-1).reshape(-1, 3)
        gap = np.maximum(np.abs(o) - 0.5, 0.0) * self.h  # nearest approach of cell o to the centre
        near = (gap * gap).sum(axis=1) <= radius * radius * (1 + 1e-9)
        self.offsets = o[near]
        # Nearest cells first: the running top-K fills with large in-range values early.
        self.offsets = self.offsets[np.argsort((self.offsets.astype(np.float64) ** 2 * self.h**2).sum(axis=1),
                                               kind="stable")]
        self.offset_lin = np.ascontiguousarray(self.offsets @ self.strides)
        # The same per sub-cell (cells split n_sub times per axis): the voxels a sample in that part
        # of its cell can reach, a tighter set for pruning. Flat, sub-cell u owns [start[u], start[u+1]).
        parts = []
        for sub in np.ndindex(self.n_sub, self.n_sub, self.n_sub):
            lo = -0.5 + np.asarray(sub) / self.n_sub  # the sub-cell's box, in cell edges from the cell centre
            gap = np.maximum(0.0, np.maximum(lo - self.offsets, self.offsets - (lo + 1.0 / self.n_sub))) * self.h
            parts.append(self.offsets[(gap * gap).sum(axis=1) <= radius * radius * (1 + 1e-9)])
        self.sub_start = np.concatenate([[0], np.cumsum([len(q) for q in parts])]).astype(np.int64)
        self.sub_offsets = np.ascontiguousarray(np.concatenate(parts))
        self.sub_offset_lin = np.ascontiguousarray(self.sub_offsets @ self.strides)

    def padded_flat(self, vox: np.ndarray) -> np.ndarray:
        """(V, 3) unpadded voxel indices -> flat padded lattice indices."""
        return (vox + self.pad) @ self.strides


def _split(n: int, pieces: int) -> list[tuple[int, int]]:
    bounds = np.linspace(0, n, pieces + 1).astype(np.int64)
    return [(int(a), int(b)) for a, b in zip(bounds[:-1], bounds[1:]) if b > a]


def _in_threads(fn, ranges: list[tuple[int, int]], workers: int, *args: object) -> None:
    """Run ``fn(*args, start, stop)`` over the ranges; the kernels release the GIL, so threads run in parallel."""
    if workers > 1 and len(ranges) > 1:
        with ThreadPoolExecutor(max_workers=workers) as pool:
            list(pool.map(lambda r: fn(*args, *r), ranges))
    else:
        for a, b in ranges:
            fn(*args, a, b)


def _top_k_per_voxel(
    pts: np.ndarray, s: np.ndarray, occ: np.ndarray, radius: float, k: int, workers: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(V, 3) occupied voxel indices, their exact top-K rows (V, K) float64 and counts (V,)."""
    from tactile_field_ros.fusion import _kernels as kern  # numba loads only when the grid path runs

    lat = _PaddedLattice(occ.shape, radius)
    if lat.n_cells >= _INDEX_LIMIT or pts.shape[0] >= _INDEX_LIMIT:
        raise ValidationError(f"occupied/points: grid {occ.shape} (padded to {lat.n_cells} cells) or {pts.shape[0]} "
                              f"samples exceed the grid path's int32 indices ({_INDEX_LIMIT})")
    reach = lat.m * lat.h
    n, n_cells, r2 = pts.shape[0], lat.n_cells, radius * radius
    xs, ys, zs = (axis_centres(int(d)) for d in lat.shape)
    geometry = (lat.pad, lat.strides, lat.offset_lin, xs, ys, zs)

    # 1. Bin the samples; per cell keep its k largest pressures (and which samples hold them). Each
    #    thread fills its own lists, merged afterwards.
    cell_of = np.empty(n, dtype=np.int32)
    sub_of = np.empty(n, dtype=np.uint8)
    point_ranges = _split(n, workers)
    binning = (pts, s, -1.0 - reach, 1.0 + reach, 1.0 / lat.h, lat.pad.astype(np.float64), lat.pad - lat.m,
               lat.pad + lat.shape + lat.m - 1, lat.strides, lat.n_sub, cell_of, sub_of)
    tops = [(np.full((n_cells, k), -np.inf, np.float32), np.zeros((n_cells, k), np.int32), np.zeros(n_cells, np.int32))
            for _ in point_ranges]
    _in_threads(lambda i, _: kern.bin_samples(*binning, *tops[i], *point_ranges[i]),
                [(i, i + 1) for i in range(len(point_ranges))], workers)
    top_val, top_idx, top_cnt = tops[0]
    for other in tops[1:]:
        kern.merge_tops(top_val, top_idx, top_cnt, *other)
    tops.clear()

    # 2. A lower bound T_v on each occupied voxel's K-th largest value, from the cells' top lists only.
    vox = np.argwhere(occ).astype(np.int64)
    bound = np.empty(vox.shape[0], dtype=np.float32)
    vox_ranges = _split(vox.shape[0], 8 * workers)
    _in_threads(kern.voxel_lower_bounds, vox_ranges, workers, vox, *geometry, pts, s, top_val, top_idx, top_cnt, r2,
                bound)

    # 3. Drop every sample below the bound of all voxels it can reach (unoccupied voxels: +inf).
    thr = np.full(n_cells, np.inf, dtype=np.float32)
    thr[lat.padded_flat(vox)] = bound
    cells = np.flatnonzero(top_cnt)
    row_of = np.full(n_cells, -1, dtype=np.int32)
    row_of[cells] = np.arange(cells.size)
    cell_bound = np.empty((cells.size, lat.n_sub**3), dtype=np.float32)
    kern.cell_bounds(cells, lat.sub_offset_lin, lat.sub_start, thr, cell_bound)
    keep = np.empty(n, dtype=np.bool_)
    padded_centres = [-1.0 + (np.arange(-pp, d + pp) + 0.5) * (2.0 / d) for d, pp in zip(occ.shape, lat.pad)]
    _in_threads(kern.mark_survivors, point_ranges, workers, pts, cell_of, sub_of, s, row_of, cell_bound, thr,
                lat.sub_offsets, lat.sub_start, lat.strides, *padded_centres, r2, keep)
    cell_start, xyz, sv = kern.sort_by_cell(np.flatnonzero(keep), cell_of, n_cells, pts, s)

    # 4. Exact top-K of every occupied voxel over the survivors.
    cell_max = np.ascontiguousarray(top_val[:, 0])
    rows = np.zeros((vox.shape[0], k), dtype=np.float64)
    counts = np.zeros(vox.shape[0], dtype=np.int64)
    _in_threads(kern.voxel_top_k, vox_ranges, workers, vox, *geometry, cell_start, xyz, sv, cell_max, bound, r2,
                rows, counts)
    return vox, rows, counts


def tactile_field_on_grid(
    points: np.ndarray,
    pressures: np.ndarray,
    occupied: np.ndarray,
    radius: float = DEFAULT_RADIUS,
    k: int = DEFAULT_K,
    eps: float = DEFAULT_EPS,
    *,
    workers: int = 2,
) -> np.ndarray:
    """Eq. 5 at every voxel centre of a (D, H, W) grid over [-1, 1]^3 (the paper's voxelization).

    ``points`` (N, 3) are in normalized cube units (see :func:`~tactile_field_ros.fusion.grid.normalize_to_unit_cube`),
    ``occupied`` is the (D, H, W) bool mask sigma > 0 at the voxel centres. Returns (D, H, W) float32,
    equal bit for bit to :func:`tactile_field` at :func:`~tactile_field_ros.fusion.grid.voxel_centres`.
    ``workers`` threads run the compiled loops (numba, a hard requirement of this function).

    Algorithm (exact, O(N + V * |stencil| * K) time, O(N + cells * K) memory):

    1. Bin the samples into voxel-sized cells; keep each cell's K largest pressures.
    2. For each occupied voxel v, T_v = K-th largest of those per-cell top values that lie within r
       of v's centre. They are a subset of v's neighbourhood, so T_v <= the neighbourhood's K-th value.
    3. A sample below T_v of every voxel it can reach cannot be in any top-K and is dropped (most
       samples are: presses overlap, and only the highest ones matter).
    4. For each occupied voxel, the running top-K over the surviving samples of the cells within
       reach, skipping cells whose maximum does not exceed the running K-th value.

    Only values below a voxel's K-th largest are ever skipped, so the multiset of K largest values
    is exactly the reference's, and both reduce it by :func:`mean_of_top_values`. The inclusion test
    is the reference's float64 ``(dx*dx + dy*dy) + dz*dz <= r*r`` against the same centres.
    """
    radius, k, eps = check_field_parameters(radius, k, eps)
    pts, s = _check_samples(points, pressures)
    occ = as_array(occupied, "occupied", ndim=3)
    if occ.dtype != np.bool_:
        raise ValidationError(f"occupied: expected a bool (D, H, W) array (sigma > 0), got dtype {occ.dtype}")
    if min(occ.shape) == 0:
        raise ValidationError(f"occupied: empty grid of shape {occ.shape}")
    if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
        raise ValidationError(f"workers: must be an integer >= 1, got {workers!r}")
    out = np.where(occ, np.float32(eps), np.float32(0.0)).astype(np.float32)
    if pts.shape[0] == 0 or not occ.any():
        return out
    vox, rows, counts = _top_k_per_voxel(np.ascontiguousarray(pts), np.ascontiguousarray(s), occ, radius, k, workers)
    hit = counts > 0
    if hit.any():
        out[tuple(vox[hit].T)] = mean_of_top_values(rows[hit], counts[hit])
    return out


def warm_up_kernels() -> None:
    """Compile (or load from numba's cache) the loops behind :func:`tactile_field_on_grid` now.

    Why: the first field otherwise pays the JIT (about 10 s on a fresh install, 1.5 s from the cache)
    inside whichever callback computes it; a live node that publishes fields while streaming stalls
    there and loses the frames that arrive meanwhile. A tiny grid takes the same typed path.
    """
    occupied = np.ones((2, 2, 2), bool)
    points = np.array([[0.0, 0.0, 0.0], [0.5, 0.5, 0.5]])
    tactile_field_on_grid(points, np.array([0.5, 1.0]), occupied)  # default workers: the threaded path too
