# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Pressure-map scores against hand-computed answers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tactile_field_ros.sensors.metrics import pearson, pressure_scores


def test_known_answers():
    truth = np.zeros((2, 4, 4))
    truth[0, :2, :2] = 0.5  # 4 contact cells
    pred = np.zeros((2, 4, 4))
    pred[0, :2, :3] = 0.25  # 6 contact cells, 4 shared
    s = pressure_scores(pred, truth)
    assert s.frames == 2
    assert s.mae == pytest.approx((4 * 0.25 + 2 * 0.25) / 32)
    assert s.contact_mae == pytest.approx(0.25)
    assert s.contact_iou == pytest.approx(4 / 6)  # frame 1 has no contact anywhere: not averaged
    assert s.contact_area_rel_error == pytest.approx(0.5)
    assert s.pearson_r == pytest.approx(pearson(pred, truth))


def test_perfect_and_degenerate():
    truth = np.random.default_rng(0).uniform(0, 1, (3, 24, 32))
    s = pressure_scores(truth, truth)
    assert s.mae == 0.0 and s.pearson_r == pytest.approx(1.0) and s.contact_iou == 1.0
    empty = pressure_scores(np.zeros((1, 24, 32)), np.zeros((1, 24, 32)))
    assert math.isnan(empty.pearson_r) and math.isnan(empty.contact_iou) and math.isnan(empty.contact_mae)
    assert pearson([1, 2, 3], [2, 4, 6.5]) == pytest.approx(np.corrcoef([1, 2, 3], [2, 4, 6.5])[0, 1])


def test_shape_mismatch_is_refused():
    with pytest.raises(ValueError, match="differs from truth shape"):
        pressure_scores(np.zeros((2, 24, 32)), np.zeros((2, 24, 31)))
