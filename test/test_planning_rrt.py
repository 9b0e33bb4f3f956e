# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""plan_path: the interface other code relies on (inputs, frames, reproducibility, errors)."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.planning import NoPathFoundError, path_to_planned_path, plan_path
from tactile_field_ros.planning.grid_field import GridField
from tactile_field_ros.planning.ompl_setup import PlannerSettings
from tactile_field_ros.planning.rrt_star import plan_path_detailed
from tactile_field_ros.types import PlannedPath, ValidationError, VoxelGrid

N = 24


@pytest.fixture(scope="module")
def soft_ball() -> np.ndarray:
    """A rigid core (0.9) inside a soft shell (0.2), on the normalized grid."""
    c = -1 + (np.arange(N) + 0.5) * 2 / N
    x, y, z = np.meshgrid(c, c, c, indexing="ij")
    r = np.sqrt(x**2 + y**2 + z**2)
    return np.where(r < 0.3, 0.9, np.where(r < 0.6, 0.2, 0.0)).astype(np.float32)


START = np.array([-1.5, 0.0, 0.0])
GOAL = np.array([1.5, 0.0, 0.0])


def test_threshold_decides_what_is_passable(soft_ball):
    low = plan_path(soft_ball, 0.09, START, GOAL, time_limit=0.3)
    high = plan_path(soft_ball, 0.3, START, GOAL, time_limit=0.3)
    gf = GridField(soft_ball)
    assert gf.path_max(low) <= 0.09  # avoids the whole object
    assert 0.09 < gf.path_max(high) <= 0.3  # enters the soft shell, never the rigid core
    def length(p):
        return float(np.linalg.norm(np.diff(p, axis=0), axis=1).sum())
    assert length(high) < length(low)
    assert length(low) > 3.0 and length(high) > 3.0
    for p in (low, high):
        assert p.shape[1] == 3 and p.dtype == np.float64
        assert np.allclose(p[0], START) and np.allclose(p[-1], GOAL)


def test_free_straight_line_is_returned_directly(soft_ball):
    p = plan_path(soft_ball, 0.3, [-1.5, 1.2, 0.0], [1.5, 1.2, 0.0])
    assert p.shape == (2, 3)


def test_voxel_grid_input_plans_in_its_own_frame(soft_ball):
    # The same field over a box in metres, offset and scaled: the path must live in that frame.
    grid = VoxelGrid(soft_ball, np.array([2.0, 0.0, 0.0]), np.array([2.2, 0.2, 0.2]), frame_id="object")
    start, goal = np.array([1.9, 0.1, 0.1]), np.array([2.3, 0.1, 0.1])
    p = plan_path(grid, 0.09, start, goal, time_limit=0.3)
    assert GridField(grid).path_max(p) <= 0.09
    assert np.allclose(p[0], start) and np.allclose(p[-1], goal)
    assert np.all(p >= np.array([1.9, 0.0, 0.0]) - 1e-9) and np.all(p <= np.array([2.3, 0.2, 0.2]) + 1e-9)


def test_same_seed_same_path_and_other_seed_differs(soft_ball):
    kw = dict(time_limit=5.0, max_iterations=300)
    a = plan_path(soft_ball, 0.09, START, GOAL, seed=7, **kw)
    b = plan_path(soft_ball, 0.09, START, GOAL, seed=7, **kw)
    c = plan_path(soft_ball, 0.09, START, GOAL, seed=8, **kw)
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)


def test_bad_inputs_are_refused_with_clear_errors(soft_ball):
    bad = soft_ball.copy()
    bad[0, 0, 0] = np.nan
    with pytest.raises(ValidationError, match="non-finite"):
        plan_path(bad, 0.3, START, GOAL)
    with pytest.raises(ValidationError, match="D, H, W"):
        plan_path(soft_ball[0], 0.3, START, GOAL)
    with pytest.raises(ValidationError, match="start.*inside the collision space"):
        plan_path(soft_ball, 0.3, [0.0, 0.0, 0.0], GOAL)
    with pytest.raises(ValidationError, match="goal.*inside the collision space"):
        plan_path(soft_ball, 0.09, START, [0.5, 0.0, 0.0])
    with pytest.raises(ValidationError, match="goal"):
        plan_path(soft_ball, 0.3, START, [1.0, np.inf, 0.0])
    with pytest.raises(ValidationError, match="start"):
        plan_path(soft_ball, 0.3, [1.0, 2.0], GOAL)
    with pytest.raises(ValidationError, match="tau"):
        plan_path(soft_ball, float("nan"), START, GOAL)
    with pytest.raises(ValidationError, match="time_limit"):
        plan_path(soft_ball, 0.3, START, GOAL, time_limit=0.0)


def test_no_path_in_budget_raises():
    values = np.zeros((16, 16, 16), dtype=np.float32)
    values[4:12, 4:12, 4:12] = 1.0
    values[6:10, 6:10, 6:10] = 0.0  # the goal sits in a sealed cavity
    with pytest.raises(NoPathFoundError, match="no collision-free path"):
        plan_path(values, 0.5, [-1.4, 0.0, 0.0], [0.0, 0.0, 0.0], time_limit=0.2)


def test_bench_counters_are_filled(soft_ball):
    res = plan_path_detailed(soft_ball, 0.09, START, GOAL, PlannerSettings(time_limit=0.3))
    assert res.iterations > 0 and res.motions_checked > 0 and res.states_checked >= res.motions_checked
    assert 0.0 < res.check_seconds < res.planning_time


def test_path_to_planned_path_keeps_points_and_frame(soft_ball):
    pts = plan_path(soft_ball, 0.3, START, GOAL, time_limit=0.2)
    msg = path_to_planned_path(pts, frame_id="object", stamp=123)
    assert isinstance(msg, PlannedPath)
    assert np.array_equal(msg.points, pts) and msg.frame_id == "object"
    assert msg.stamps.dtype == np.int64 and set(msg.stamps.tolist()) == {123}
