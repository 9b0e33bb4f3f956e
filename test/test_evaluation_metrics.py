# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Superlevel sets, their surfaces and eqs. 10-15 on grids, every empty-set case included."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.evaluation import (
    boundary_voxels,
    mean_over_taus,
    metrics_over_taus,
    superlevel_metrics,
    superlevel_set,
    superlevel_surface,
)
from tactile_field_ros.fusion import voxel_centres
from tactile_field_ros.types import ValidationError


def ball_field(shape, centre, radius, value=1.0):
    c = voxel_centres(shape)
    inside = np.linalg.norm(c - np.asarray(centre), axis=1) <= radius
    return np.where(inside, value, 0.0).astype(np.float32).reshape(shape)


def test_superlevel_set_is_strict():
    f = np.array([0.1, 0.5, 0.9], np.float32).reshape(3, 1, 1)
    assert superlevel_set(f, 0.5).ravel().tolist() == [False, False, True]


def test_surface_is_boundary_voxel_centres():
    mask = np.zeros((5, 5, 5), bool)
    mask[1:4, 1:4, 1:4] = True
    surf = boundary_voxels(mask)
    assert surf.sum() == 26 and not surf[2, 2, 2]
    pts = superlevel_surface(mask)
    assert pts.shape == (26, 3)
    np.testing.assert_allclose(pts.min(axis=0), -1 + 1.5 * 0.4)  # centre of voxel 1 on a 5-voxel axis
    full = np.ones((3, 3, 3), bool)  # the grid's own faces bound a full grid
    assert boundary_voxels(full).sum() == 26


def test_identical_fields_are_perfect():
    f = ball_field((20, 20, 20), (0.1, 0.0, -0.1), 0.5, 0.7)
    m = superlevel_metrics(f, f, 0.3)
    assert m["iou"] == 1.0 and m["chamfer"] == 0.0 and m["f1"] == 1.0


def test_shifted_ball_by_hand():
    shape = (10, 10, 10)  # voxel 0.2
    gt = np.zeros(shape, np.float32)
    pred = np.zeros(shape, np.float32)
    gt[2:5, 2:5, 2:5] = 1.0
    pred[3:6, 2:5, 2:5] = 1.0  # one voxel (0.2) along x
    m = superlevel_metrics(pred, gt, 0.5, distance_threshold=0.05)
    assert m["iou"] == pytest.approx(18 / 36)
    # Surfaces: 26 boundary voxels each (all but the cube's centre). 16 coincide; of the other 10, the
    # 9 on the far face and the voxel that is the other cube's centre lie 0.2 from the other surface.
    assert m["chamfer"] == pytest.approx(2 * (10 * 0.2 / 26))
    assert m["precision"] == pytest.approx(16 / 26) and m["recall"] == pytest.approx(16 / 26)
    assert m["f1"] == pytest.approx(16 / 26)
    assert superlevel_metrics(pred, gt, 0.5, distance_threshold=0.21)["f1"] == 1.0


@pytest.mark.parametrize(
    ("pred_on", "gt_on", "expected"),
    [
        (False, False, {"iou": 1.0, "chamfer": 0.0, "f1": 1.0}),  # both empty: IoU 0/0 taken as 1
        (True, False, {"iou": 0.0, "chamfer": 1.0, "f1": 0.0}),
        (False, True, {"iou": 0.0, "chamfer": 1.0, "f1": 0.0}),
    ],
)
def test_empty_set_cases(pred_on, gt_on, expected):
    shape = (8, 8, 8)
    ball = ball_field(shape, (0, 0, 0), 0.5)
    pred = ball if pred_on else np.zeros(shape, np.float32)
    gt = ball if gt_on else np.zeros(shape, np.float32)
    m = superlevel_metrics(pred, gt, 0.5)
    assert {k: m[k] for k in expected} == expected


def test_far_apart_sets_have_zero_f1_not_nan():
    shape = (20, 20, 20)
    pred = ball_field(shape, (-0.6, 0, 0), 0.2)
    gt = ball_field(shape, (0.6, 0, 0), 0.2)
    m = superlevel_metrics(pred, gt, 0.5)
    assert m["f1"] == 0.0 and m["iou"] == 0.0 and m["chamfer"] > 1.0


def test_metrics_over_taus_and_mean():
    shape = (16, 16, 16)
    gt = ball_field(shape, (0, 0, 0), 0.6, 0.8)
    pred = ball_field(shape, (0.1, 0, 0), 0.6, 0.5)
    per = metrics_over_taus(pred, gt, [0.0, 0.6, 0.9])
    assert list(per) == [0.0, 0.6, 0.9]
    assert per[0.9]["iou"] == 1.0 and per[0.9]["f1"] == 1.0  # both empty above every value
    assert per[0.6]["iou"] == 0.0 and per[0.6]["chamfer"] == 1.0  # prediction never reaches 0.6
    mean = mean_over_taus(per)
    assert mean["iou"] == pytest.approx(np.mean([per[t]["iou"] for t in per]))


def test_bad_inputs_are_refused():
    with pytest.raises(ValidationError, match="gt"):
        superlevel_metrics(np.zeros((2, 2, 2)), np.zeros((3, 2, 2)), 0.5)
    with pytest.raises(ValidationError, match="tau"):
        superlevel_set(np.zeros((2, 2, 2)), float("nan"))
    with pytest.raises(ValidationError, match="taus"):
        metrics_over_taus(np.zeros((2, 2, 2)), np.zeros((2, 2, 2)), [])
