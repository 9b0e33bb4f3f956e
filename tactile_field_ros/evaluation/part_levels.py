# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Does the prediction read each part's stiffness? Mean levels per touched part, and their rank correlation.

IoU, Chamfer and F1 score where a field is above a threshold; they say little about whether a network
tells a stiff pot from soft leaves. Here every part the ground truth touched (voxels with S > ``eps``)
gives one pair: the true mean level over its touched voxels and the predicted mean over the same
voxels. Across parts and objects, Spearman's rank correlation of the pairs says whether the prediction
orders parts by stiffness as the world does (1: same order; 0: no relation), whatever its scale.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.stats import spearmanr

from tactile_field_ros.validation import ValidationError

#: Fewer touched voxels than this make a part's mean a few samples' noise; such parts are left out.
MIN_PART_VOXELS = 8


@dataclass(frozen=True)
class PartLevel:
    """One touched part of one object: its true and predicted mean level over its touched voxels."""

    part: int
    true_level: float
    predicted_level: float
    voxels: int


def touched_part_levels(predicted: np.ndarray, truth: np.ndarray, part_labels: np.ndarray, eps: float,
                        min_voxels: int = MIN_PART_VOXELS) -> list[PartLevel]:
    """The :class:`PartLevel` of every part with at least ``min_voxels`` voxels where ``truth > eps``."""
    predicted, truth, labels = np.asarray(predicted), np.asarray(truth), np.asarray(part_labels)
    if not predicted.shape == truth.shape == labels.shape:
        raise ValidationError(f"touched_part_levels: shapes differ: predicted {predicted.shape}, truth {truth.shape}, "
                              f"part_labels {labels.shape}")
    if not np.issubdtype(labels.dtype, np.integer):
        raise ValidationError(f"touched_part_levels: part_labels must be integers, got {labels.dtype}")
    touched = (truth > eps) & (labels >= 0)
    out = []
    for part in np.unique(labels[touched]):
        mask = touched & (labels == part)
        n = int(mask.sum())
        if n >= min_voxels:
            out.append(PartLevel(int(part), float(truth[mask].mean()), float(predicted[mask].mean()), n))
    return out


def level_rank_correlation(levels: Sequence[PartLevel]) -> float:
    """Spearman's rho between true and predicted part levels; NaN with fewer than 3 parts or no spread."""
    if len(levels) < 3:
        return float("nan")
    true = np.array([p.true_level for p in levels])
    pred = np.array([p.predicted_level for p in levels])
    if np.ptp(true) == 0 or np.ptp(pred) == 0:
        return float("nan")
    return float(spearmanr(true, pred).statistic)


__all__ = ["MIN_PART_VOXELS", "PartLevel", "level_rank_correlation", "touched_part_levels"]
