# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Nearest distances, Chamfer, F-score and IoU against kaolin's published test values.

The paper's Chamfer (eqs. 11-13) is the sum of the two directed means of unsquared distances, which is
kaolin's ``squared=False`` variant; kaolin's default (squared) and sided distances check the
nearest-neighbour core itself.
"""

from __future__ import annotations

import json

import numpy as np
import pytest

from tactile_field_ros.evaluation import chamfer_distance, f1_score, iou, nearest_neighbour_distances
from tactile_field_ros.evaluation.metrics import f1_from_distances


@pytest.fixture(scope="module")
def known(external_dir):
    return json.loads((external_dir / "metrics" / "known_answers.json").read_text())


def test_nearest_neighbour_core_matches_kaolin_sided_distance(known):
    c = known["chamfer"]
    for b in range(2):
        dist, idx = nearest_neighbour_distances(c["p1"][b], c["p2"][b])
        np.testing.assert_allclose(dist**2, c["upstream_expected"]["sided_distance_p1_to_p2_squared"][b],
                                   rtol=1e-4, atol=1e-4)
        assert idx.tolist() == c["upstream_expected"]["sided_distance_p1_to_p2_index"][b]


def test_chamfer_is_kaolins_unsquared_variant(known):
    c = known["chamfer"]
    ours = [chamfer_distance(c["p1"][b], c["p2"][b]) for b in range(2)]
    np.testing.assert_allclose(ours, c["upstream_expected"]["chamfer_distance_not_squared"], rtol=1e-4, atol=1e-4)
    # Occupancy Networks' L1 convention is half of it
    onet_l1 = c["derived_other_conventions"]["occupancy_networks_chamfer_L1 = 0.5*(mean d + mean d)"]
    np.testing.assert_allclose(np.asarray(ours) * 0.5, onet_l1, rtol=1e-4)


def test_squared_sum_from_the_core_matches_kaolin_default(known):
    c = known["chamfer"]
    for b in range(2):
        d12, _ = nearest_neighbour_distances(c["p1"][b], c["p2"][b])
        d21, _ = nearest_neighbour_distances(c["p2"][b], c["p1"][b])
        default = np.mean(d12**2) + np.mean(d21**2)
        weighted = 1.3 * np.mean(d12**2) + 0.8 * np.mean(d21**2)
        np.testing.assert_allclose(default, c["upstream_expected"]["chamfer_distance_default_squared"][b], rtol=1e-4)
        np.testing.assert_allclose(weighted, c["upstream_expected"]["chamfer_distance_w1_1p3_w2_0p8"][b], rtol=1e-4)


@pytest.mark.parametrize(
    ("pred_key", "radius", "expected_key"),
    [
        ("pred_points_2", 0.2, "test_FScore radius=0.2"),
        ("pred_points_2", 0.12, "test_FScore radius=0.12"),
        ("pred_points_3", 0.2, "test_FScore_heterogeneous radius=0.2"),
        ("pred_points_3", 0.12, "test_FScore_heterogeneous radius=0.12"),
    ],
)
def test_f_score_matches_kaolin(known, pred_key, radius, expected_key):
    f = known["fscore"]
    ours = [f1_score(f[pred_key][b], f["gt_points"][b], threshold=radius) for b in range(2)]
    np.testing.assert_allclose(ours, f["upstream_expected"][expected_key], atol=1e-6)


def test_f_score_precision_and_recall_sides(known):
    f = known["fscore"]
    recomputed = f["numpy_recomputed"]["3pt radius=0.2 (F,P,R)"]
    for b in range(2):
        pred, gt = np.asarray(f["pred_points_3"][b]), np.asarray(f["gt_points"][b])
        d_pg, _ = nearest_neighbour_distances(pred, gt)
        d_gp, _ = nearest_neighbour_distances(gt, pred)
        np.testing.assert_allclose(f1_from_distances(d_pg, d_gp, 0.2), recomputed[b], atol=1e-6)


def test_voxel_iou_matches_kaolin(known):
    v = known["voxel_iou"]
    pred, gt = np.asarray(v["pred"]) > 0, np.asarray(v["gt"]) > 0
    ours = [iou(pred[b], gt[b]) for b in range(2)]
    assert ours == [9 / 20, 5 / 22]
    np.testing.assert_allclose(ours, v["upstream_expected"], atol=1e-4)
