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
bit given the same inclusion test ``dx*dx + dy*dy + dz*dz <= r*r`` in float64.
"""

from __future__ import annotations

import math
from concurrent.futures import ThreadPoolExecutor

import numpy as np
from scipy.ndimage import minimum_filter
from scipy.spatial import cKDTree

from tactile_field_ros.validation import ValidationError, as_array, as_finite_array

DEFAULT_RADIUS = 0.03
DEFAULT_K = 8
DEFAULT_EPS = 0.01

#: Below this many points the grid path computes top-K directly instead of first bounding it on a
#: subsample (see :func:`tactile_field_on_grid`).
_DIRECT_BELOW = 200_000
_SUBSAMPLE_STRIDE = 6
_CHUNK = 1 << 19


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


def _float_sort_key(values: np.ndarray) -> np.ndarray:
    """uint32 keys whose ascending order is the values' descending order (float32 total order)."""
    bits = values.astype(np.float32).view(np.uint32)
    ascending = np.where(bits >> 31 == 1, ~bits, bits | np.uint32(0x80000000))
    return ~ascending


def _key_to_float(keys: np.ndarray) -> np.ndarray:
    ascending = ~keys
    bits = np.where(ascending >> 31 == 1, ascending & np.uint32(0x7FFFFFFF), ~ascending)
    return bits.astype(np.uint32).view(np.float32)


class _PaddedLattice:
    """The voxel grid over [-1, 1]^3 padded so that every reachable neighbour index stays in range.

    A sample in voxel i can reach voxel centres at most ``m = ceil(r/h + 1/2)`` voxels away per axis;
    samples up to m voxels outside the grid are kept, so the padding is 2m. Padding voxels are never
    occupied, which removes all bounds checks from the inner loop.
    """

    def __init__(self, shape: tuple[int, int, int], radius: float) -> None:
        self.shape = np.asarray(shape, dtype=np.int64)
        self.h = 2.0 / self.shape.astype(np.float64)
        self.m = np.ceil(radius / self.h + 0.5).astype(np.int64)
        self.pad = 2 * self.m
        self.pshape = self.shape + 2 * self.pad
        self.strides = np.array([self.pshape[1] * self.pshape[2], self.pshape[2], 1], dtype=np.int64)
        offsets = []
        r2 = radius * radius * (1 + 1e-9)
        for ox in range(-self.m[0], self.m[0] + 1):
            for oy in range(-self.m[1], self.m[1] + 1):
                for oz in range(-self.m[2], self.m[2] + 1):
                    o = np.array([ox, oy, oz])
                    gap = np.maximum(np.abs(o) - 0.5, 0.0) * self.h  # nearest approach of a cell to that centre
                    if float(gap @ gap) <= r2:
                        offsets.append(o)
        self.offsets = np.array(offsets, dtype=np.int64)
        self.offset_lin = self.offsets @ self.strides

    def stencil_min(self, thr: np.ndarray) -> np.ndarray:
        """Per cell, the smallest threshold among the voxels a sample in that cell could reach."""
        footprint = np.zeros(tuple(2 * self.m + 1), dtype=bool)
        footprint[tuple((self.offsets + self.m).T)] = True
        # The stencil is symmetric, so the filter's mirroring convention does not matter.
        return minimum_filter(thr.reshape(tuple(self.pshape)), footprint=footprint, mode="constant",
                              cval=np.inf).ravel()

    def padded_flat(self, grid: np.ndarray, fill: float) -> np.ndarray:
        out = np.full(tuple(self.pshape), fill, dtype=grid.dtype)
        p = self.pad
        out[p[0] : p[0] + self.shape[0], p[1] : p[1] + self.shape[1], p[2] : p[2] + self.shape[2]] = grid
        return out.ravel()

    def unpadded_index(self, lin: np.ndarray) -> np.ndarray:
        """Flat padded indices -> flat indices into the (D, H, W) grid."""
        ijk = np.stack(np.unravel_index(lin, tuple(self.pshape)), axis=1) - self.pad
        return np.ravel_multi_index(tuple(ijk.T), tuple(self.shape))


def _pairs_for_chunk(
    cols: np.ndarray, s: np.ndarray, lat: _PaddedLattice, thr: np.ndarray, stencil_min: np.ndarray | None, r2: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(target, value) pairs with value > thr[target] within r, plus targets of value == thr[target].

    ``cols`` is (3, n): one contiguous row of coordinates per axis.
    """
    reach = float(np.min(lat.m * lat.h))
    if cols.size and (float(cols.min()) < -1.0 - reach or float(cols.max()) >= 1.0 + reach):
        keep = np.all((cols >= (-1.0 - lat.m * lat.h)[:, None]) & (cols < (1.0 + lat.m * lat.h)[:, None]), axis=0)
        cols, s = cols[:, keep], s[keep]
    # Padded lattice index per axis (non-negative now, so truncation is floor).
    ia = [((cols[a] + 1.0) * (1.0 / lat.h[a]) + float(lat.pad[a])).astype(np.int64) for a in range(3)]
    base = ia[0] * lat.strides[0] + ia[1] * lat.strides[1] + ia[2]
    if stencil_min is not None:  # drop samples below the bound of every voxel they could reach
        keep = np.flatnonzero(s >= stencil_min[base])
        cols, ia, s, base = [c[keep] for c in cols], [i[keep] for i in ia], s[keep], base[keep]
    # thr[base + lin] read as a shifted view thr[lin - lo:][base + lo]: no per-offset index array.
    lo = int(lat.offset_lin.min())
    base_lo = base + lo
    t = np.empty(s.shape[0], dtype=np.float32)
    ok = np.empty(s.shape[0], dtype=bool)
    tg_out, val_out, tie_out = [], [], []
    for o, lin in zip((lat.offsets - lat.pad + 0.5).tolist(), lat.offset_lin.tolist()):
        np.take(thr[lin - lo :], base_lo, out=t)
        np.greater_equal(s, t, out=ok)  # +inf (unoccupied) never passes; -inf (no bound) always does
        cand = np.flatnonzero(ok)
        if cand.size == 0:
            continue
        # Squared distance to the target centre -1 + (i + 0.5) * h, formed exactly as the reference does
        # (ia + o - pad + 0.5 is the same half-integer i + 0.5, exactly).
        d2 = None
        for a in range(3):
            d = cols[a][cand] - (-1.0 + (ia[a][cand] + o[a]) * lat.h[a])
            d2 = d * d if d2 is None else d2 + d * d
        cand = cand[d2 <= r2]
        sv, tv = s[cand], t[cand]
        above = sv > tv
        tgt = base[cand] + lin
        tg_out.append(tgt[above])
        val_out.append(sv[above])
        tie_out.append(tgt[~above])
    if not tg_out:
        empty = np.zeros(0, dtype=np.int64)
        return empty, np.zeros(0, dtype=np.float32), empty
    return np.concatenate(tg_out), np.concatenate(val_out), np.concatenate(tie_out)


def _top_k_on_lattice(
    cols: np.ndarray, s: np.ndarray, lat: _PaddedLattice, occ_pad: np.ndarray, r2: float, k: int, workers: int
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Exact top-K rows for every reached voxel: (padded flat index (A,), rows (A, K), counts (A,)).

    For many samples, a lower bound T_v on each voxel's K-th largest value comes first from a strided
    subsample (its own exact K-th largest value: a subset of v's samples can only have a smaller one).
    Samples below T_v cannot be among v's K largest and are skipped before any distance is computed;
    samples equal to T_v are only counted, since any of them is as good as another.
    """
    thr = np.where(occ_pad, -np.inf, np.inf).astype(np.float32)
    stencil_min = None
    if s.shape[0] >= _DIRECT_BELOW:
        sub_idx, sub_rows, sub_counts = _top_k_on_lattice(
            np.ascontiguousarray(cols[:, ::_SUBSAMPLE_STRIDE]), s[::_SUBSAMPLE_STRIDE], lat, occ_pad, r2, k, workers
        )
        full = sub_counts == k
        thr[sub_idx[full]] = sub_rows[full, k - 1].astype(np.float32)
        stencil_min = lat.stencil_min(thr)

    starts = range(0, s.shape[0], _CHUNK)
    work = [(cols[:, a : a + _CHUNK], s[a : a + _CHUNK]) for a in starts]
    if workers > 1 and len(work) > 1:
        with ThreadPoolExecutor(max_workers=workers) as pool:  # numpy releases the GIL in these loops
            parts = list(pool.map(lambda w: _pairs_for_chunk(w[0], w[1], lat, thr, stencil_min, r2), work))
    else:
        parts = [_pairs_for_chunk(p, v, lat, thr, stencil_min, r2) for p, v in work]
    if parts:
        tgt = np.concatenate([p[0] for p in parts])
        val = np.concatenate([p[1] for p in parts])
        ties = np.concatenate([p[2] for p in parts])
    else:
        tgt, val, ties = np.zeros(0, np.int64), np.zeros(0, np.float32), np.zeros(0, np.int64)
    del parts

    # Sort pairs by (voxel, descending value) through one int64 key, keep the first K per voxel.
    keys = (tgt << 32) | _float_sort_key(val).astype(np.int64)
    del tgt, val
    keys.sort()
    vox = keys >> 32
    first = np.ones(vox.size, dtype=bool)
    first[1:] = vox[1:] != vox[:-1]
    group_start = np.flatnonzero(first)
    group_id = np.cumsum(first) - 1
    rank = np.arange(vox.size) - group_start[group_id]
    sel = rank < k
    sel_vox, sel_rank = vox[sel], rank[sel]
    sel_val = _key_to_float((keys[sel] & 0xFFFFFFFF).astype(np.uint32))
    del keys, vox, rank, group_id, first

    tie_vox, tie_count = np.unique(ties, return_counts=True)
    active = np.union1d(sel_vox[sel_rank == 0], tie_vox)
    rows = np.zeros((active.size, k), dtype=np.float64)
    counts = np.zeros(active.size, dtype=np.int64)
    row_of = np.searchsorted(active, sel_vox)
    rows[row_of, sel_rank] = sel_val
    np.add.at(counts, row_of, 1)
    if tie_vox.size:
        # Values equal to T_v rank right after the values above it: fill the free slots with T_v.
        trow = np.searchsorted(active, tie_vox)
        fill = np.minimum(k - counts[trow], tie_count)
        rep_row = np.repeat(trow, fill)
        rep_col = np.repeat(counts[trow], fill) + (np.arange(rep_row.size) - np.repeat(np.cumsum(fill) - fill, fill))
        rows[rep_row, rep_col] = np.repeat(thr[tie_vox].astype(np.float64), fill)
        counts[trow] += fill
    return active, rows, counts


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

    Work goes from the samples to the few voxel centres each can reach (a fixed stencil of lattice
    offsets), with a per-voxel lower bound on the K-th largest value that discards most samples before
    any distance is computed; memory stays O(N + voxels).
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
    lat = _PaddedLattice(occ.shape, radius)
    occ_pad = lat.padded_flat(occ, False)
    cols = np.ascontiguousarray(pts.T)  # (3, N): contiguous per-axis rows for the inner loop
    del pts
    active, rows, counts = _top_k_on_lattice(cols, s, lat, occ_pad, radius * radius, k, workers)
    if active.size:
        out.ravel()[lat.unpadded_index(active)] = mean_of_top_values(rows, counts)
    return out
