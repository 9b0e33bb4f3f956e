# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Cost-aware planning: length + λ ∫ Ŝ ds with hard collision above tau_max."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.planning import interaction_cost, plan_path, plan_path_cost_aware
from tactile_field_ros.planning.experiments import cost_aware_experiment, format_cost_aware_report
from tactile_field_ros.planning.grid_field import GridField, path_length
from tactile_field_ros.types import ValidationError

N = 24


@pytest.fixture(scope="module")
def soft_slab() -> np.ndarray:
    """A soft wall (0.2) across the straight line, with a rigid core (0.9) in its middle."""
    c = -1 + (np.arange(N) + 0.5) * 2 / N
    x, y, z = np.meshgrid(c, c, c, indexing="ij")
    v = np.where((np.abs(x) < 0.3) & (np.abs(y) < 0.5) & (np.abs(z) < 0.5), 0.2, 0.0)
    v[(np.abs(x) < 0.3) & (np.abs(y) < 0.15) & (np.abs(z) < 0.15)] = 0.9
    return v.astype(np.float32)


START, GOAL = [-1.5, 0.1, 0.3], [1.5, 0.1, 0.3]


def test_cost_aware_trades_length_for_less_interaction(soft_slab):
    gf = GridField(soft_slab)
    thr = plan_path(soft_slab, 0.3, START, GOAL, time_limit=0.3)
    ca = plan_path_cost_aware(soft_slab, 5.0, 0.3, START, GOAL, time_limit=1.5)
    assert gf.path_max(ca) <= 0.3 and gf.path_max(thr) <= 0.3  # same hard limit
    assert gf.path_integral(thr) > 0.1  # the threshold planner pushes through the soft wall
    assert gf.path_integral(ca) < 0.5 * gf.path_integral(thr)
    assert path_length(ca) >= path_length(thr) - 1e-9
    assert interaction_cost(gf, ca, 5.0) < interaction_cost(gf, thr, 5.0)


def test_cost_aware_is_seeded_and_validated(soft_slab):
    kw = dict(time_limit=5.0, max_iterations=150)
    a = plan_path_cost_aware(soft_slab, 1.0, 0.3, START, GOAL, seed=3, **kw)
    b = plan_path_cost_aware(soft_slab, 1.0, 0.3, START, GOAL, seed=3, **kw)
    assert np.array_equal(a, b)
    with pytest.raises(ValidationError, match="lam"):
        plan_path_cost_aware(soft_slab, -1.0, 0.3, START, GOAL)
    with pytest.raises(ValidationError, match="start.*inside"):
        plan_path_cost_aware(soft_slab, 1.0, 0.3, [0.0, 0.0, 0.0], GOAL)


def test_interaction_cost_of_a_straight_line(soft_slab):
    pts = np.array([[-1.5, 0.3, 0.3], [1.5, 0.3, 0.3]])
    # Voxel centres with |x| < 0.3 are the 8 voxels of 1/12 m spanning x in [-1/3, 1/3].
    assert interaction_cost(soft_slab, pts, 2.0) == pytest.approx(3.0 + 2.0 * 0.2 * 8 / 12, rel=1e-5)


def test_experiment_rows_report_equal_success_and_lower_pressure():
    rows = cost_aware_experiment(kinds=("light",), lams=(5.0,), n_trials=2, grid=32, progress=False)
    thr, ca = rows
    assert thr["planner"] == "threshold" and ca["success"] >= thr["success"]
    assert ca["gt_integral"] < thr["gt_integral"] and ca["length_growth"] >= 0.0
    assert "cost_aware(lam=5)" in format_cost_aware_report(rows)
