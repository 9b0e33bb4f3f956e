# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Beyond the paper: planning that trades path length against interaction, J = L + λ ∫ Ŝ ds.

The paper only thresholds the field, so a path at tau = 0.3 pushes through a plant's foliage as
readily as through empty air. Here OMPL combines two objectives (a MultiOptimizationObjective of the
built-in path length and a field-integral objective weighted by λ), with hard collision above
``tau_max`` (rigid parts such as pots stay impassable). The integral is exact for the nearest-voxel
field (the segment is cut at voxel planes; see :mod:`grid_field`).

RRT* here uses the r-disc neighbourhood instead of k-nearest: with a Python objective, k-nearest made
~300 motion-cost calls per iteration against ~15 for r-disc (measured), which starved the search.
"""

from __future__ import annotations

import math
import time

import numpy as np
import ompl.base as ob

from tactile_field_ros.planning.grid_field import GridField, path_length
from tactile_field_ros.planning.ompl_setup import OmplProblem, PlannerSettings
from tactile_field_ros.planning.rrt_star import PlanResult, check_query, solve_rrt_star
from tactile_field_ros.types import VoxelGrid
from tactile_field_ros.validation import ValidationError

__all__ = ["FieldIntegralObjective", "interaction_cost", "plan_path_cost_aware", "plan_path_cost_aware_detailed"]


class FieldIntegralObjective(ob.OptimizationObjective):
    """OMPL objective ∫ Ŝ ds along motions (state cost 0): the interaction a path accumulates."""

    def __init__(self, si: ob.SpaceInformation, field: GridField) -> None:
        super().__init__(si)
        self.field = field
        self.calls = 0

    def stateCost(self, s: ob.State) -> ob.Cost:  # noqa: N802 (OMPL's name)
        """Interaction is accrued along motions only."""
        return ob.Cost(0.0)

    def motionCost(self, s1: ob.State, s2: ob.State) -> ob.Cost:  # noqa: N802 (OMPL's name)
        """Exact line integral of the nearest-voxel field from s1 to s2."""
        self.calls += 1
        return ob.Cost(self.field.segment_integral((s1[0], s1[1], s1[2]), (s2[0], s2[1], s2[2])))


def interaction_cost(field: VoxelGrid | np.ndarray | GridField, points: np.ndarray, lam: float) -> float:
    """J = length + λ ∫ field ds of a polyline: the cost-aware planner's objective, evaluated exactly."""
    gf = field if isinstance(field, GridField) else GridField(field)
    return path_length(points) + lam * gf.path_integral(points)


def plan_path_cost_aware_detailed(
    field: VoxelGrid | np.ndarray | GridField,
    lam: float,
    tau_max: float,
    start: object,
    goal: object,
    settings: PlannerSettings | None = None,
) -> PlanResult:
    """Minimize length + λ ∫ Ŝ ds with RRT*, never entering {Ŝ > tau_max}; NoPathFoundError on failure."""
    if not (isinstance(lam, int | float | np.floating) and math.isfinite(lam) and lam >= 0):
        raise ValidationError(f"lam: expected a finite number >= 0, got {lam!r}")
    settings = settings or PlannerSettings()
    gf = field if isinstance(field, GridField) else GridField(field)
    s, g = check_query(gf, tau_max, start, goal)
    t0 = time.perf_counter()
    vals, _ = gf.segment_pieces(s, g)
    if vals.max(initial=0.0) <= 0.0:
        # A straight segment through zero field is optimal for any λ (J >= length >= |g - s|).
        pts = np.stack([s, g])
        d = path_length(pts)
        return PlanResult(pts, d, d, time.perf_counter() - t0, 0, int(vals.shape[0]), 1, 0.0, True)

    def objective(problem: OmplProblem) -> ob.OptimizationObjective:
        length_obj = ob.PathLengthOptimizationObjective(problem.si)
        field_obj = FieldIntegralObjective(problem.si, gf)
        multi = ob.MultiOptimizationObjective(problem.si)
        multi.addObjective(length_obj, 1.0)
        multi.addObjective(field_obj, float(lam))
        # Keep the Python-side objectives alive as long as OMPL holds them.
        problem.objectives = (length_obj, field_obj, multi)  # type: ignore[attr-defined]
        return multi

    return solve_rrt_star(gf, tau_max, s, g, settings, t0, objective, k_nearest=False,
                          simplify_with_objective=True, what=f"path avoiding field > {tau_max}")


def plan_path_cost_aware(
    field: VoxelGrid | np.ndarray,
    lam: float,
    tau_max: float,
    start: object,
    goal: object,
    time_limit: float = 2.0,
    seed: int = 0,
    **options: object,
) -> np.ndarray:
    """Cost-aware path (N, 3): minimizes length + λ ∫ Ŝ ds, hard collision above ``tau_max``."""
    settings = PlannerSettings(time_limit=time_limit, seed=seed, **options)  # type: ignore[arg-type]
    return plan_path_cost_aware_detailed(field, lam, tau_max, start, goal, settings).points
