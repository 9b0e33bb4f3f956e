# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The grid reference planner and RRT* against the analytic optima in external/planning/known_answers.json."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tactile_field_ros.planning.grid_field import GridField, path_length
from tactile_field_ros.planning.ompl_setup import PlannerSettings
from tactile_field_ros.planning.reference import reference_shortest_path
from tactile_field_ros.planning.rrt_star import plan_path_detailed
from tactile_field_ros.planning.scenes import ball_obstacle
from tactile_field_ros.types import VoxelGrid

N = 32


@pytest.fixture(scope="module")
def answers(external_dir):
    return json.loads((external_dir / "planning" / "known_answers.json").read_text())


def _ball_problem(answers):
    ball = answers["sphere_3d_analogue_derived_here"]
    assert ball["obstacle"] == "ball centre (0.5,0.5,0.5) radius 0.25"
    return ball_obstacle(N, (0.5, 0.5, 0.5), 0.25), ball["start"], ball["goal"], ball["analytic_optimum"]


def _disc_problem(answers):
    demo = answers["ompl_optimal_planning_demo"]
    # A one-voxel-thick slab through the ball's equator is the conservatively voxelized disc.
    ball = ball_obstacle(N, (0.5, 0.5, 0.5), 0.25)
    slab = VoxelGrid(ball.values[:, :, N // 2 : N // 2 + 1], np.array([0, 0, -0.5 / N]), np.array([1, 1, 0.5 / N]))
    start = [*demo["start"], 0.0]
    goal = [*demo["goal"], 0.0]
    return slab, start, goal, demo["analytic_optimum_derived_here"]


def _outside_true_ball(points: np.ndarray, centre, radius, step=1e-3) -> bool:
    """Dense check of a polyline against the analytic obstacle (not the voxel grid)."""
    for a, b in zip(points[:-1], points[1:]):
        k = max(2, int(np.ceil(np.linalg.norm(b - a) / step)) + 1)
        p = a + np.linspace(0, 1, k)[:, None] * (b - a)
        if np.any(np.linalg.norm(p - np.asarray(centre), axis=1) < radius):
            return False
    return True


@pytest.mark.parametrize("problem", [_ball_problem, _disc_problem], ids=["ball3d", "disc2d"])
def test_reference_approaches_the_analytic_optimum_from_above(answers, problem):
    field, start, goal, optimum = problem(answers)
    ref = reference_shortest_path(field, 0.5, start, goal)
    voxel = 1.0 / N
    # Conservative voxels contain the true obstacle: nothing valid can beat the optimum ...
    assert ref.length >= optimum - 1e-9
    # ... and the taut path on the grid is within about one voxel of it (the voxelization's own error).
    assert ref.length <= optimum + 1.25 * voxel
    assert ref.length <= ref.pulled_length <= ref.grid_length + 1e-12
    assert GridField(field).path_max(ref.points) <= 0.5
    assert _outside_true_ball(ref.points, (0.5, 0.5, 0.5), 0.25)


@pytest.mark.parametrize("problem", [_ball_problem, _disc_problem], ids=["ball3d", "disc2d"])
def test_rrt_star_paths_are_valid_and_never_shorter_than_the_optimum(answers, problem):
    field, start, goal, optimum = problem(answers)
    ref = reference_shortest_path(field, 0.5, start, goal)
    for seed in range(2):
        res = plan_path_detailed(field, 0.5, start, goal, PlannerSettings(time_limit=0.4, seed=seed))
        assert np.allclose(res.points[0], start) and np.allclose(res.points[-1], goal)
        assert GridField(field).path_max(res.points) <= 0.5
        # The collision-checking sanity check: a valid path below the analytic optimum would be a leak.
        assert _outside_true_ball(res.points, (0.5, 0.5, 0.5), 0.25)
        assert res.length >= optimum - 1e-9
        assert res.length == pytest.approx(path_length(res.points))
        assert res.length <= 1.05 * ref.length
        assert res.length <= res.raw_length + 1e-9  # simplification only shortens


def test_reference_reports_unreachable_goal():
    from tactile_field_ros.planning.ompl_setup import NoPathFoundError

    values = np.zeros((16, 16, 16), dtype=np.float32)
    values[4:12, 4:12, 4:12] = 1.0
    values[6:10, 6:10, 6:10] = 0.0  # a hollow box: its inside is unreachable
    with pytest.raises(NoPathFoundError, match="not reachable"):
        reference_shortest_path(values, 0.5, [-0.9, -0.9, -0.9], [0.0, 0.0, 0.0])
