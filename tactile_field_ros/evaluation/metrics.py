# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Superlevel sets and the paper's reconstruction metrics (eqs. 8-15), empty sets included.

Conventions (paper §IV-A):

* Fields are (D, H, W) arrays over [-1, 1]^3; ``field[i, j, k]`` is the value at the voxel centre
  (x_i, y_j, z_k), x_i = -1 + (i + 0.5) * 2 / D (likewise y, z). All distances are Euclidean in
  these normalized cube units (so the F1 threshold 0.05 is 2.5 voxels at 100^3).
* M_tau = {x : S(x) > tau} (strictly greater, eqs. 8-9).
* The surface of M_tau is the set of centres of its boundary voxels: voxels of M_tau with at least
  one of their 6 face neighbours outside M_tau or outside the grid. A non-empty set therefore always
  has a non-empty surface, and "surface empty" means "set empty".
* Chamfer distance (eqs. 11-13) is the *sum* of the two directed means of *unsquared* nearest-neighbour
  distances: kaolin's ``chamfer_distance(..., squared=False)`` with w1 = w2 = 1, not Occupancy
  Networks' 0.5 * (...) and not the squared default of kaolin / pytorch3d. 1.0 when exactly one
  surface is empty, 0 when both are.
* F1 (eqs. 14-15) counts nearest distances <= threshold; 0 when exactly one surface is empty, 1 when
  both are, and 0 when both precision and recall are 0 (2PR / (P + R) is then 0 / 0).
* IoU (eq. 10) with both sets empty is 0 / 0 in the paper; it is taken as 1 here, consistent with
  F1's and Chamfer's "both empty is a perfect answer" cases (a correctly predicted empty set at a
  high tau is rewarded, not punished).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping

import numpy as np
from scipy.spatial import cKDTree

from tactile_field_ros.validation import ValidationError, as_array, as_finite_array

DEFAULT_DISTANCE_THRESHOLD = 0.05
#: Chamfer distance when exactly one of the two surfaces is empty (eq. 13).
CHAMFER_ONE_EMPTY = 1.0


def _check_field(field: object, name: str) -> np.ndarray:
    arr = as_finite_array(field, name, ndim=3, dtype=np.float32)
    if min(arr.shape) == 0:
        raise ValidationError(f"{name}: empty grid of shape {arr.shape}")
    return arr


def _check_mask(mask: object, name: str) -> np.ndarray:
    arr = as_array(mask, name, ndim=3)
    if arr.dtype != np.bool_:
        raise ValidationError(f"{name}: expected a bool (D, H, W) mask, got dtype {arr.dtype}")
    return arr


def superlevel_set(field: np.ndarray, tau: float) -> np.ndarray:
    """M_tau = {x : S(x) > tau} as a bool (D, H, W) mask (eqs. 8-9)."""
    if not np.isfinite(tau):
        raise ValidationError(f"tau: must be finite, got {tau!r}")
    return _check_field(field, "field") > np.float32(tau)


def boundary_voxels(mask: np.ndarray) -> np.ndarray:
    """Voxels of ``mask`` with a face neighbour outside it or outside the grid (bool (D, H, W))."""
    mask = _check_mask(mask, "mask")
    p = np.pad(mask, 1, constant_values=False)
    interior = (p[:-2, 1:-1, 1:-1] & p[2:, 1:-1, 1:-1] & p[1:-1, :-2, 1:-1] & p[1:-1, 2:, 1:-1]
                & p[1:-1, 1:-1, :-2] & p[1:-1, 1:-1, 2:])
    return mask & ~interior


def superlevel_surface(mask: np.ndarray) -> np.ndarray:
    """The surface S_tau of a superlevel set: (P, 3) boundary-voxel centres in cube units."""
    mask = _check_mask(mask, "mask")
    idx = np.argwhere(boundary_voxels(mask))
    return -1.0 + (idx + 0.5) * (2.0 / np.asarray(mask.shape, dtype=np.float64))


def iou(pred_mask: np.ndarray, gt_mask: np.ndarray) -> float:
    """|M̂ ∩ M| / |M̂ ∪ M| (eq. 10); 1.0 when both sets are empty (see module docstring)."""
    pred_mask, gt_mask = _check_mask(pred_mask, "pred_mask"), _check_mask(gt_mask, "gt_mask")
    if pred_mask.shape != gt_mask.shape:
        raise ValidationError(f"gt_mask: shape {gt_mask.shape} differs from pred_mask's {pred_mask.shape}")
    union = int(np.count_nonzero(pred_mask | gt_mask))
    if union == 0:
        return 1.0
    return int(np.count_nonzero(pred_mask & gt_mask)) / union


def nearest_neighbour_distances(a: np.ndarray, b: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Per point of ``a`` (n, 3): Euclidean distance to its nearest point of ``b`` (m >= 1, 3), and its index."""
    a = as_finite_array(a, "a", shape=(None, 3))
    b = as_finite_array(b, "b", shape=(None, 3))
    if b.shape[0] == 0:
        raise ValidationError("b: nearest neighbours need at least one point to search")
    # Unbalanced build is quicker for the lattice-aligned surfaces; queries use every core.
    dist, idx = cKDTree(b, balanced_tree=False).query(a, k=1, workers=-1)
    return np.asarray(dist, dtype=np.float64), np.asarray(idx, dtype=np.int64)


def _directed(pred_pts: np.ndarray, gt_pts: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    return nearest_neighbour_distances(pred_pts, gt_pts)[0], nearest_neighbour_distances(gt_pts, pred_pts)[0]


def chamfer_from_distances(d_pred_to_gt: np.ndarray, d_gt_to_pred: np.ndarray) -> float:
    """Eq. 13 from the directed nearest distances (either may be empty)."""
    n_pred, n_gt = len(d_pred_to_gt), len(d_gt_to_pred)
    if n_pred and n_gt:
        return float(np.mean(d_pred_to_gt) + np.mean(d_gt_to_pred))
    return CHAMFER_ONE_EMPTY if (n_pred or n_gt) else 0.0


def f1_from_distances(
    d_pred_to_gt: np.ndarray, d_gt_to_pred: np.ndarray, threshold: float = DEFAULT_DISTANCE_THRESHOLD
) -> tuple[float, float, float]:
    """(F1, precision, recall) of eqs. 14-15 from directed nearest distances (either may be empty)."""
    n_pred, n_gt = len(d_pred_to_gt), len(d_gt_to_pred)
    if not (n_pred and n_gt):
        both_empty = not (n_pred or n_gt)
        return (1.0, 1.0, 1.0) if both_empty else (0.0, 0.0, 0.0)
    precision = float(np.count_nonzero(d_pred_to_gt <= threshold)) / n_pred
    recall = float(np.count_nonzero(d_gt_to_pred <= threshold)) / n_gt
    if precision + recall == 0.0:
        return 0.0, precision, recall
    return 2.0 * precision * recall / (precision + recall), precision, recall


def chamfer_distance(pred_pts: np.ndarray, gt_pts: np.ndarray) -> float:
    """Bidirectional Chamfer distance of two point sets (eqs. 11-13), sum of unsquared directed means."""
    pred_pts = as_finite_array(pred_pts, "pred_pts", shape=(None, 3))
    gt_pts = as_finite_array(gt_pts, "gt_pts", shape=(None, 3))
    if len(pred_pts) and len(gt_pts):
        return chamfer_from_distances(*_directed(pred_pts, gt_pts))
    return chamfer_from_distances(np.zeros(len(pred_pts)), np.zeros(len(gt_pts)))


def f1_score(pred_pts: np.ndarray, gt_pts: np.ndarray, threshold: float = DEFAULT_DISTANCE_THRESHOLD) -> float:
    """F1 of two point sets at a distance threshold (eqs. 14-15)."""
    pred_pts = as_finite_array(pred_pts, "pred_pts", shape=(None, 3))
    gt_pts = as_finite_array(gt_pts, "gt_pts", shape=(None, 3))
    if len(pred_pts) and len(gt_pts):
        return f1_from_distances(*_directed(pred_pts, gt_pts), threshold)[0]
    return f1_from_distances(np.zeros(len(pred_pts)), np.zeros(len(gt_pts)), threshold)[0]


def superlevel_metrics(
    pred: np.ndarray, gt: np.ndarray, tau: float, distance_threshold: float = DEFAULT_DISTANCE_THRESHOLD
) -> dict[str, float]:
    """IoU, Chamfer and F1 (plus precision, recall, set sizes) of M̂_tau vs M_tau on one grid."""
    pred, gt = _check_field(pred, "pred"), _check_field(gt, "gt")
    if pred.shape != gt.shape:
        raise ValidationError(f"gt: shape {gt.shape} differs from pred's {pred.shape}")
    if not (np.isfinite(distance_threshold) and distance_threshold >= 0):
        raise ValidationError(f"distance_threshold: must be finite and >= 0, got {distance_threshold!r}")
    m_pred, m_gt = superlevel_set(pred, tau), superlevel_set(gt, tau)
    s_pred, s_gt = superlevel_surface(m_pred), superlevel_surface(m_gt)
    if len(s_pred) and len(s_gt):
        d_pg, d_gp = _directed(s_pred, s_gt)
    else:
        d_pg, d_gp = np.zeros(len(s_pred)), np.zeros(len(s_gt))
    f1, precision, recall = f1_from_distances(d_pg, d_gp, distance_threshold)
    return {
        "iou": iou(m_pred, m_gt),
        "chamfer": chamfer_from_distances(d_pg, d_gp),
        "f1": f1,
        "precision": precision,
        "recall": recall,
        "pred_voxels": float(np.count_nonzero(m_pred)),
        "gt_voxels": float(np.count_nonzero(m_gt)),
    }


def metrics_over_taus(
    pred: np.ndarray, gt: np.ndarray, taus: Iterable[float], distance_threshold: float = DEFAULT_DISTANCE_THRESHOLD
) -> dict[float, dict[str, float]]:
    """:func:`superlevel_metrics` at each tau, keyed by tau (in the given order)."""
    taus = [float(t) for t in taus]
    if not taus:
        raise ValidationError("taus: need at least one threshold")
    return {t: superlevel_metrics(pred, gt, t, distance_threshold) for t in taus}


def mean_over_taus(
    per_tau: Mapping[float, Mapping[str, float]], keys: Iterable[str] = ("iou", "chamfer", "f1")
) -> dict[str, float]:
    """Average of each metric over the tau list (the paper's Table I reports these)."""
    if not per_tau:
        raise ValidationError("per_tau: no results to average")
    return {k: float(np.mean([m[k] for m in per_tau.values()])) for k in keys}
