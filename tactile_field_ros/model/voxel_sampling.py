# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Grid coordinates and the random voxel subsets the volumetric losses are computed on.

Deviation from the paper, on purpose: the paper sums its volumetric losses over all 100^3 voxels. Evaluating
the decoder at 10^6 points per object per step is the dominant cost on a CPU, so each step draws ``n``
voxels from a mixture: a fraction uniformly over the whole grid, a fraction uniformly over the object
(S > 0) and, optionally, a fraction uniformly over the contact voxels (S > eps, the touched patches: ~1 % of
the object, so with object sampling alone a step sees a few dozen of them and the contact term of the
weighted MSE is estimated from those). Every sample carries the weight 1 / (n * p_i) (p_i its probability),
so weighted sums are unbiased estimates of the full-grid sums and the losses keep the paper's meaning while
contact and object voxels, rare in the grid, are seen often.
"""

from __future__ import annotations

import numpy as np


def grid_points(shape: tuple[int, int, int]) -> np.ndarray:
    """Voxel centres (D*H*W, 3) in C order: field[i, j, k] at x_i = -1 + (i + 0.5) * 2 / D (y: H, z: W)."""
    axes = [-1.0 + (np.arange(n) + 0.5) * 2.0 / n for n in shape]
    x, y, z = np.meshgrid(*axes, indexing="ij")
    return np.stack([x.ravel(), y.ravel(), z.ravel()], axis=-1).astype(np.float32)


def index_to_points(flat_index: np.ndarray, shape: tuple[int, int, int]) -> np.ndarray:
    """Voxel centres (n, 3) of flat C-order indices."""
    i, j, k = np.unravel_index(flat_index, shape)
    ijk = np.stack([i, j, k], axis=-1).astype(np.float64)
    return (-1.0 + (ijk + 0.5) * 2.0 / np.asarray(shape, dtype=np.float64)).astype(np.float32)


def sample_voxels(object_index: np.ndarray, total: int, n: int, rng: np.random.Generator,
                  object_fraction: float = 0.5, contact_index: np.ndarray | None = None,
                  contact_fraction: float = 0.0) -> tuple[np.ndarray, np.ndarray]:
    """Draw ``n`` flat voxel indices and their importance weights (mean weight ~ 1, sums estimate totals / n).

    ``object_index``: flat indices of the voxels with S > 0; ``contact_index``: those with S > eps (a
    subset); ``total``: number of voxels in the grid. An empty stratum gives its share to the uniform one.
    """
    strata = [(np.asarray(object_index), object_fraction), (np.asarray(
        contact_index if contact_index is not None else np.zeros(0, np.int64)), contact_fraction)]
    for _, frac in strata:
        if not 0.0 <= frac <= 1.0:
            raise ValueError(f"sample_voxels: fractions must lie in [0, 1], got {frac}")
    fracs = [frac if len(idx) else 0.0 for idx, frac in strata]
    if sum(fracs) > 1.0:
        raise ValueError(f"sample_voxels: object_fraction + contact_fraction = {sum(fracs)} > 1")
    counts: list[int] = []
    for f in fracs:  # rounding must not overshoot n (two halves of an odd n both round up)
        counts.append(min(int(round(n * f)), n - sum(counts)))
    draws = [rng.integers(0, total, size=n - sum(counts))]
    draws += [idx[rng.integers(0, len(idx), size=k)] for (idx, _), k in zip(strata, counts) if k]
    chosen = np.concatenate(draws)
    # mixture probability of drawing voxel i in one draw
    p = np.full(chosen.shape, (1.0 - sum(fracs)) / total)
    for (idx, _), frac in zip(strata, fracs):
        if frac:
            member = np.zeros(total, dtype=bool)
            member[idx] = True
            p += frac * member[chosen] / len(idx)
    weights = (1.0 / (total * p)).astype(np.float32)
    return chosen.astype(np.int64), weights
