# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Per-part levels and their rank correlation (evaluation.part_levels)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tactile_field_ros.evaluation.part_levels import PartLevel, level_rank_correlation, touched_part_levels
from tactile_field_ros.validation import ValidationError


def _three_parts() -> tuple[np.ndarray, np.ndarray]:
    labels = np.full((12, 12, 12), -1, np.int16)
    truth = np.zeros((12, 12, 12), np.float32)
    for part, (lo, level) in enumerate(((0, 0.2), (4, 0.5), (8, 0.9))):
        labels[lo:lo + 4, 2:10, 2:10] = part
        truth[lo:lo + 2, 2:10, 2:10] = level  # half of each part touched
    return truth, labels


def test_levels_are_means_over_the_touched_voxels_of_each_part() -> None:
    truth, labels = _three_parts()
    predicted = truth * 0.5 + 0.1 * (labels >= 0)  # right order, wrong scale, a floor inside
    levels = touched_part_levels(predicted, truth, labels, eps=0.02)
    assert [p.part for p in levels] == [0, 1, 2]
    assert [p.voxels for p in levels] == [128, 128, 128]
    assert [round(p.true_level, 6) for p in levels] == [0.2, 0.5, 0.9]
    assert [round(p.predicted_level, 6) for p in levels] == [0.2, 0.35, 0.55]
    assert level_rank_correlation(levels) == pytest.approx(1.0)


def test_a_reversed_order_correlates_negatively_and_small_parts_are_left_out() -> None:
    truth, labels = _three_parts()
    predicted = np.where(labels >= 0, 1.0 - truth, 0.0)
    assert level_rank_correlation(touched_part_levels(predicted, truth, labels, 0.02)) == pytest.approx(-1.0)
    truth[0, 2, 2] = 0.3
    labels[0, 2, 2] = 7  # a part with one touched voxel
    assert 7 not in {p.part for p in touched_part_levels(predicted, truth, labels, 0.02)}


def test_too_few_parts_or_no_spread_is_nan() -> None:
    two = [PartLevel(0, 0.1, 0.2, 10), PartLevel(1, 0.5, 0.6, 10)]
    assert math.isnan(level_rank_correlation(two))
    flat = [*two, PartLevel(2, 0.9, 0.2, 10)]
    assert not math.isnan(level_rank_correlation(flat))
    assert math.isnan(level_rank_correlation([PartLevel(i, 0.1 * i, 0.3, 10) for i in range(4)]))


def test_mismatched_inputs_are_refused() -> None:
    truth, labels = _three_parts()
    with pytest.raises(ValidationError, match="shapes differ"):
        touched_part_levels(truth[:-1], truth, labels, 0.02)
    with pytest.raises(ValidationError, match="integers"):
        touched_part_levels(truth, truth, labels.astype(np.float32), 0.02)
