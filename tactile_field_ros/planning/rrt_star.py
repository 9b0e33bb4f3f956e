# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Threshold planning (paper §IV-B): shortest path avoiding the superlevel set M̂_tau = {Ŝ > tau}.

A state is valid when the nearest voxel's value is <= tau (the nearest-voxel reading is the one the
superlevel-set metrics use, so planner and evaluation agree on what "inside M_tau" means; trilinear
interpolation would blur thin rigid parts below tau). Motions are checked exactly voxel by voxel,
which is finer than the required half-voxel resolution. RRT* (OMPL, path-length objective) searches,
then OMPL's PathSimplifier pulls the path taut within the same time budget.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
import ompl.base as ob
import ompl.geometric as og

from tactile_field_ros.planning.grid_field import GridField, as_point, path_length
from tactile_field_ros.planning.ompl_setup import NoPathFoundError, OmplProblem, PlannerSettings, path_points, seed_ompl
from tactile_field_ros.types import VoxelGrid
from tactile_field_ros.validation import ValidationError

__all__ = ["NoPathFoundError", "PlanResult", "check_query", "plan_path", "plan_path_detailed"]


@dataclass(frozen=True)
class PlanResult:
    """A planned path and what it cost to find it (for benches and reports)."""

    points: np.ndarray
    length: float
    raw_length: float
    planning_time: float
    iterations: int
    states_checked: int
    motions_checked: int
    check_seconds: float
    straight_line: bool


def check_query(field: GridField, tau: float, start: object, goal: object) -> tuple[np.ndarray, np.ndarray]:
    """Validate tau, start and goal; refuse endpoints that lie inside the collision space."""
    if isinstance(tau, bool) or not isinstance(tau, int | float | np.floating | np.integer) or not math.isfinite(tau):
        raise ValidationError(f"tau: expected a finite number, got {tau!r}")
    s = as_point(start, "start")
    g = as_point(goal, "goal")
    for name, p in (("start", s), ("goal", g)):
        v = field.value_at(*p)
        if v > tau:
            raise ValidationError(f"{name}: {p.tolist()} lies inside the collision space (field {v:.4g} > tau {tau})")
    return s, g


def plan_path_detailed(
    field: VoxelGrid | np.ndarray | GridField,
    tau: float,
    start: object,
    goal: object,
    settings: PlannerSettings | None = None,
) -> PlanResult:
    """RRT* + simplification on the complement of {field > tau}; raises NoPathFoundError on failure."""
    settings = settings or PlannerSettings()
    gf = field if isinstance(field, GridField) else GridField(field)
    s, g = check_query(gf, tau, start, goal)
    t0 = time.perf_counter()
    vals, _ = gf.segment_pieces(s, g)
    if vals.max(initial=0.0) <= tau:
        # The straight segment is free, hence optimal: no sampling needed.
        pts = np.stack([s, g])
        length = path_length(pts)
        return PlanResult(pts, length, length, time.perf_counter() - t0, 0, int(vals.shape[0]), 1, 0.0, True)
    return solve_rrt_star(gf, tau, s, g, settings, t0, lambda problem: ob.PathLengthOptimizationObjective(problem.si),
                          what=f"collision-free path under tau={tau}")


def solve_rrt_star(
    gf: GridField,
    tau: float,
    s: np.ndarray,
    g: np.ndarray,
    settings: PlannerSettings,
    t0: float,
    make_objective: Callable[[OmplProblem], ob.OptimizationObjective],
    *,
    k_nearest: bool = True,
    simplify_with_objective: bool = False,
    what: str = "path",
) -> PlanResult:
    """RRT* under ``make_objective``, then simplification: the core both planners share.

    States with field > ``tau`` are in collision; RRT* gets the budget less the simplifier's share.
    """
    deadline = t0 + settings.time_limit
    rrt_deadline = t0 + settings.time_limit * (1.0 - (settings.simplify_fraction if settings.simplify else 0.0))
    seed_ompl(settings.seed)
    problem = OmplProblem(gf, tau, s, g, settings)
    objective = make_objective(problem)
    if not problem.solve_rrt_star(objective, rrt_deadline, k_nearest=k_nearest):
        raise NoPathFoundError(
            f"no {what} from {s.tolist()} to {g.tolist()} within {settings.time_limit:.3g} s "
            f"({problem.iterations} RRT* iterations)"
        )
    path = og.PathGeometric(problem.solution())
    raw = float(path.length())
    if settings.simplify:
        path = problem.simplify(path, deadline, objective if simplify_with_objective else None)
    pts = path_points(path)
    mv = problem.motion_validator
    return PlanResult(
        points=pts,
        length=path_length(pts),
        raw_length=raw,
        planning_time=time.perf_counter() - t0,
        iterations=problem.iterations,
        states_checked=mv.states_checked,
        motions_checked=mv.motions_checked,
        check_seconds=mv.seconds,
        straight_line=False,
    )


def plan_path(
    field: VoxelGrid | np.ndarray,
    tau: float,
    start: object,
    goal: object,
    time_limit: float = 1.0,
    seed: int = 0,
    **options: object,
) -> np.ndarray:
    """Shortest path (N, 3) from start to goal that never enters {field > tau}.

    ``field`` is a :class:`VoxelGrid` or a (D, H, W) array over [-1, 1]^3 indexed as in the grid
    convention; outside the grid the field is 0 (free). Extra keyword options are
    :class:`PlannerSettings` fields (range, goal_bias, max_iterations, simplify, margin, ...).
    Raises :class:`NoPathFoundError` when no path is found within ``time_limit`` seconds.
    """
    settings = PlannerSettings(time_limit=time_limit, seed=seed, **options)  # type: ignore[arg-type]
    return plan_path_detailed(field, tau, start, goal, settings).points


