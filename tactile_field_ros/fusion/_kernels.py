# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Compiled (numba) loops behind :func:`tactile_field_ros.fusion.field.tactile_field_on_grid`.

Everything works on a *padded* voxel lattice (see ``field._PaddedLattice``): flat cell index
``c = i * strides[0] + j * strides[1] + k`` with padded indices, so that a sample's cell plus any
stencil offset, and a voxel's index minus any stencil offset, stay in range without bounds checks.
Cells and voxels share the lattice: cell c holds the samples whose coordinates fall in voxel c.

Exactness rules kept by every kernel:

* A sample counts for a voxel centre iff ``(dx*dx + dy*dy) + dz*dz <= r2`` in float64 with
  ``d = p - centre`` and the centre taken from the same ``axis_centres`` arrays the reference uses.
  numba compiles without fast-math, so no FMA contraction or reassociation changes that test.
* Per-voxel results are the K largest float32 values, descending, as float64; the mean is taken
  afterwards by the one numpy routine shared with the reference.

All kernels are ``nogil`` so that Python threads can run them on disjoint ranges in parallel, and
``cache=True`` so the JIT cost (a few seconds) is paid once per installation, not per process.
"""

from __future__ import annotations

import numpy as np
from numba import njit


@njit(cache=True, nogil=True)
def _insert_desc(vals, idx, row, count, k, value, index):  # pragma: no cover - compiled
    """Insert (value, index) into the descending top-k row ``row`` holding ``count`` entries."""
    pos = count if count < k else k - 1
    while pos > 0 and vals[row, pos - 1] < value:
        if pos < k:
            vals[row, pos] = vals[row, pos - 1]
            idx[row, pos] = idx[row, pos - 1]
        pos -= 1
    vals[row, pos] = value
    idx[row, pos] = index
    return count + 1 if count < k else k


@njit(cache=True, nogil=True)
def bin_samples(pts, s, lo, hi, inv_h, pad, cell_min, cell_max, strides, n_sub,
                cell_of, sub_of, top_val, top_idx, top_cnt, start, stop):  # pragma: no cover - compiled
    """Cell (-1: out of every voxel's reach) and sub-cell of each sample in [start, stop), per-cell top-k.

    Each cell splits into ``n_sub``^3 sub-cells (index ``(a * n_sub + b) * n_sub + c``).
    ``top_val[c]`` / ``top_idx[c]`` hold the (at most k) largest pressures of cell c and their sample
    indices, descending; ``top_cnt[c]`` how many. Samples are read row-wise from the (N, 3) array.
    """
    k = top_val.shape[1]
    for p in range(start, stop):
        c = 0
        sub = 0
        for a in range(3):
            v = pts[p, a]
            if not (v >= lo[a] and v < hi[a]):
                c = -1
                break
            f = (v + 1.0) * inv_h[a] + pad[a]  # >= 0 here, so truncation is floor
            i = np.int64(f)
            b = min(max(np.int64((f - i) * n_sub), 0), n_sub - 1)
            # Rounding at the outer edge may land one cell out; the stencils' margin covers the shift.
            if i > cell_max[a]:
                i, b = cell_max[a], n_sub - 1
            elif i < cell_min[a]:
                i, b = cell_min[a], 0
            c += i * strides[a]
            sub = sub * n_sub + b
        cell_of[p] = c
        if c < 0:
            continue
        sub_of[p] = sub
        n = top_cnt[c]
        if n < k or s[p] > top_val[c, k - 1]:
            top_cnt[c] = _insert_desc(top_val, top_idx, c, n, k, s[p], p)


@njit(cache=True, nogil=True)
def merge_tops(val_a, idx_a, cnt_a, val_b, idx_b, cnt_b):  # pragma: no cover - compiled
    """Merge per-cell top-k lists b into a (both descending); a is updated in place."""
    for c in range(cnt_b.shape[0]):
        for t in range(cnt_b[c]):
            n = cnt_a[c]
            if n < val_a.shape[1] or val_b[c, t] > val_a[c, n - 1]:
                cnt_a[c] = _insert_desc(val_a, idx_a, c, n, val_a.shape[1], val_b[c, t], idx_b[c, t])
            else:
                break


@njit(cache=True, nogil=True)
def _accept(buf, n, k, value):  # pragma: no cover - compiled
    """Insert value into the descending running top-k ``buf`` of n entries; returns the new n."""
    pos = n if n < k else k - 1
    while pos > 0 and buf[pos - 1] < value:
        if pos < k:
            buf[pos] = buf[pos - 1]
        pos -= 1
    buf[pos] = value
    return n + 1 if n < k else k


@njit(cache=True, nogil=True)
def voxel_lower_bounds(vox, pad, strides, offset_lin, xs, ys, zs, pts, s, top_val, top_idx, top_cnt,
                       r2, bound, start, stop):  # pragma: no cover - compiled
    """Per voxel, the K-th largest pressure among the per-cell top-k samples within r (or -inf).

    Those samples are a subset of the voxel's neighbourhood, so their K-th largest value can only be
    below or equal to the neighbourhood's: a valid lower bound T_v on what the top-K needs.
    """
    k = top_val.shape[1]
    buf = np.empty(k, dtype=np.float32)
    for v in range(start, stop):
        i, j, w = vox[v, 0], vox[v, 1], vox[v, 2]
        cx, cy, cz = xs[i], ys[j], zs[w]
        base = (i + pad[0]) * strides[0] + (j + pad[1]) * strides[1] + (w + pad[2])
        n = 0
        for o in offset_lin:
            c = base - o
            for t in range(top_cnt[c]):
                value = top_val[c, t]
                if n == k and value <= buf[k - 1]:
                    break  # the list is descending: nothing further in this cell can enter
                p = top_idx[c, t]
                dx = pts[p, 0] - cx
                dy = pts[p, 1] - cy
                dz = pts[p, 2] - cz
                if (dx * dx + dy * dy) + dz * dz <= r2:
                    n = _accept(buf, n, k, value)
        bound[v] = buf[k - 1] if n == k else -np.inf


@njit(cache=True, nogil=True)
def cell_bounds(cells, sub_lin, sub_start, thr, out):  # pragma: no cover - compiled
    """out[q, u] = min of thr over the voxels that sub-cell u of cell ``cells[q]`` can reach.

    A sample there below that minimum is below the bound of every voxel it could count for.
    """
    for q in range(cells.shape[0]):
        c = cells[q]
        for u in range(sub_start.shape[0] - 1):
            m = np.inf
            for t in range(sub_start[u], sub_start[u + 1]):
                b = thr[c + sub_lin[t]]
                if b < m:
                    m = b
            out[q, u] = m


@njit(cache=True, nogil=True)
def mark_survivors(pts, cell_of, sub_of, s, row_of, cbound, thr, sub_off, sub_start, strides, xp, yp, zp, r2,
                   keep, start, stop):  # pragma: no cover - compiled
    """keep[p] = some voxel within r of sample p has a lower bound T_v <= s[p].

    Every other sample is below the K-th largest value of every voxel it counts for, so it cannot be
    in any top-K. Equality is kept: a sample equal to T_v may be one of those defining it. The cheap
    per-sub-cell bound settles most samples before the per-voxel test. ``xp``/``yp``/``zp`` are the
    voxel-centre coordinates on the padded lattice, ``sub_off`` the 3-D sub-cell stencil offsets.
    """
    s0, s1 = strides[0], strides[1]
    for p in range(start, stop):
        c = cell_of[p]
        ok = False
        if c >= 0:
            u = sub_of[p]
            value = s[p]
            if value >= cbound[row_of[c], u]:
                i = c // s0
                j = (c - i * s0) // s1
                w = c - i * s0 - j * s1
                for t in range(sub_start[u], sub_start[u + 1]):
                    ox, oy, oz = sub_off[t, 0], sub_off[t, 1], sub_off[t, 2]
                    if value >= thr[c + ox * s0 + oy * s1 + oz]:
                        dx = pts[p, 0] - xp[i + ox]
                        dy = pts[p, 1] - yp[j + oy]
                        dz = pts[p, 2] - zp[w + oz]
                        if (dx * dx + dy * dy) + dz * dz <= r2:
                            ok = True
                            break
        keep[p] = ok


@njit(cache=True, nogil=True)
def sort_by_cell(order, cell_of, n_cells, pts, s):  # pragma: no cover - compiled
    """Counting sort of the samples ``order`` by cell: (cell start offsets (n_cells + 1,), xyz, s)."""
    start = np.zeros(n_cells + 1, dtype=np.int64)
    for q in range(order.shape[0]):
        start[cell_of[order[q]] + 1] += 1
    for c in range(n_cells):
        start[c + 1] += start[c]
    fill = start[:-1].copy()
    xyz = np.empty((order.shape[0], 3), dtype=np.float64)
    sv = np.empty(order.shape[0], dtype=np.float32)
    for q in range(order.shape[0]):
        p = order[q]
        c = cell_of[p]
        d = fill[c]
        fill[c] = d + 1
        xyz[d, 0] = pts[p, 0]
        xyz[d, 1] = pts[p, 1]
        xyz[d, 2] = pts[p, 2]
        sv[d] = s[p]
    return start, xyz, sv


@njit(cache=True, nogil=True)
def voxel_top_k(vox, pad, strides, offset_lin, xs, ys, zs, cell_start, xyz, sv, cell_max, bound,
                r2, rows, counts, start, stop):  # pragma: no cover - compiled
    """Exact top-K (descending, as float64 rows) of every voxel in [start, stop) over the survivors.

    Skips, without changing the result: samples below the voxel's lower bound, samples not above
    the running K-th value once K are held (an equal value leaves the multiset unchanged), and whole
    cells whose maximum pressure is not above it.
    """
    k = rows.shape[1]
    buf = np.empty(k, dtype=np.float32)
    for v in range(start, stop):
        i, j, w = vox[v, 0], vox[v, 1], vox[v, 2]
        cx, cy, cz = xs[i], ys[j], zs[w]
        base = (i + pad[0]) * strides[0] + (j + pad[1]) * strides[1] + (w + pad[2])
        lower = bound[v]
        n = 0
        for o in offset_lin:
            c = base - o
            if n == k and cell_max[c] <= buf[k - 1]:
                continue
            for q in range(cell_start[c], cell_start[c + 1]):
                value = sv[q]
                if value < lower or (n == k and value <= buf[k - 1]):
                    continue
                dx = xyz[q, 0] - cx
                dy = xyz[q, 1] - cy
                dz = xyz[q, 2] - cz
                if (dx * dx + dy * dy) + dz * dz <= r2:
                    n = _accept(buf, n, k, value)
        for t in range(n):
            rows[v, t] = buf[t]
        counts[v] = n
