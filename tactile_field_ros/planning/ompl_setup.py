# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Wiring a voxel field into OMPL 2.x (Python bindings): space, validity, motions, seeding, solving.

Both planners (threshold RRT* and cost-aware RRT*) share this so that they differ only in their
objective. Validity of a state is one O(1) nearest-voxel lookup; a motion is checked by one vectorized
call that visits every voxel the segment crosses (see :mod:`grid_field`), instead of OMPL's default of
one Python callback per interpolated state.

Reproducibility: OMPL seeds every RNG it creates from one global seed generator. Calling
``RNG.setSeed`` right before the sampler, planner and simplifier are built makes their streams a
function of ``seed`` alone (OMPL logs a harmless error about "already started", which is silenced).
A time-limited run still depends on how many iterations fit in the time; pass ``max_iterations`` for
bit-identical repeats.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import numpy as np
import ompl.base as ob
import ompl.geometric as og
import ompl.util as ou

from tactile_field_ros.planning.grid_field import GridField
from tactile_field_ros.validation import ValidationError

# OMPL logs every solve at INFO/DEBUG; over hundreds of trials that drowns real warnings.
ou.setLogLevel(ou.LogLevel.LOG_WARN)

__all__ = [
    "FieldMotionValidator",
    "NoPathFoundError",
    "OmplProblem",
    "PlannerSettings",
    "path_points",
    "seed_ompl",
]


class NoPathFoundError(RuntimeError):
    """The planner found no collision-free path within its budget (the goal may be unreachable)."""


@dataclass(frozen=True)
class PlannerSettings:
    """Knobs shared by the planners; validated so a bad value is refused with its name.

    ``time_limit`` is the whole wall-clock budget (RRT* plus path simplification); ``simplify_fraction``
    of it is reserved for OMPL's PathSimplifier. ``range`` is RRT*'s maximum extension (None: OMPL's
    default, 0.2 x the space's extent). ``margin`` grows the planning box beyond the grid/start/goal.
    """

    time_limit: float = 1.0
    seed: int = 0
    range: float | None = None
    goal_bias: float = 0.05
    max_iterations: int | None = None
    simplify: bool = True
    simplify_fraction: float = 0.2
    margin: float = 0.0

    def __post_init__(self) -> None:
        if not (math.isfinite(self.time_limit) and self.time_limit > 0):
            raise ValidationError(f"time_limit: must be a positive number of seconds, got {self.time_limit}")
        if isinstance(self.seed, bool) or not isinstance(self.seed, int | np.integer) or self.seed < 0:
            raise ValidationError(f"seed: must be a non-negative integer, got {self.seed!r}")
        if self.range is not None and not (math.isfinite(self.range) and self.range > 0):
            raise ValidationError(f"range: must be positive or None, got {self.range}")
        if not 0.0 <= self.goal_bias <= 1.0:
            raise ValidationError(f"goal_bias: must lie in [0, 1], got {self.goal_bias}")
        if self.max_iterations is not None and self.max_iterations < 1:
            raise ValidationError(f"max_iterations: must be >= 1 or None, got {self.max_iterations}")
        if not 0.0 <= self.simplify_fraction < 1.0:
            raise ValidationError(f"simplify_fraction: must lie in [0, 1), got {self.simplify_fraction}")
        if not (math.isfinite(self.margin) and self.margin >= 0):
            raise ValidationError(f"margin: must be >= 0, got {self.margin}")


def seed_ompl(seed: int) -> None:
    """Reset OMPL's global seed generator (0 is not a valid OMPL seed, so ``seed + 1`` is used)."""
    level = ou.getLogLevel()
    ou.setLogLevel(ou.LogLevel.LOG_NONE)
    try:
        ou.RNG.setSeed(int(seed) % 0xFFFFFFFE + 1)
    finally:
        ou.setLogLevel(level)


class FieldMotionValidator(ob.MotionValidator):
    """A motion is valid when no voxel it crosses exceeds ``tau`` (exact traversal, one numpy call)."""

    def __init__(self, si: ob.SpaceInformation, field: GridField, tau: float) -> None:
        super().__init__(si)
        self.field = field
        self.tau = float(tau)
        self.states_checked = 0
        self.motions_checked = 0
        self.seconds = 0.0
        self.fast_accepts = 0
        self._clearance = field.clearance_map(tau)

    def checkMotion(self, s1: ob.State, s2: ob.State) -> bool:  # noqa: N802 (OMPL's name)
        """OMPL's hook: True when the straight motion s1→s2 stays in the free space."""
        t0 = time.perf_counter()
        a = (s1[0], s1[1], s1[2])
        b = (s2[0], s2[1], s2[2])
        f = self.field
        length = math.sqrt((a[0] - b[0]) ** 2 + (a[1] - b[1]) ** 2 + (a[2] - b[2]) ** 2)
        if f.clearance_at(self._clearance, *a) + f.clearance_at(self._clearance, *b) > length:
            self.states_checked += 2
            self.motions_checked += 1
            self.fast_accepts += 1
            self.seconds += time.perf_counter() - t0
            return True
        vals, _ = f.segment_pieces(a, b)
        self.states_checked += int(vals.shape[0])
        self.motions_checked += 1
        ok = bool(vals.max(initial=0.0) <= self.tau) and self.field.value_at(s2[0], s2[1], s2[2]) <= self.tau
        self.seconds += time.perf_counter() - t0
        return ok


class OmplProblem:
    """One start/goal query on a field, set up for RRT* (the objective is supplied by the caller)."""

    def __init__(
        self,
        field: GridField,
        tau: float,
        start: np.ndarray,
        goal: np.ndarray,
        settings: PlannerSettings,
    ) -> None:
        self.field = field
        self.tau = float(tau)
        self.settings = settings
        lo = np.minimum.reduce([field.lo, start, goal]) - settings.margin
        hi = np.maximum.reduce([field.hi, start, goal]) + settings.margin
        self.space = ob.RealVectorStateSpace(3)
        bounds = ob.RealVectorBounds(3)
        for d in range(3):
            bounds.setLow(d, float(lo[d]))
            bounds.setHigh(d, float(hi[d]))
        self.space.setBounds(bounds)
        self.ss = og.SimpleSetup(self.space)
        value_at = field.value_at
        tau_f = self.tau
        self.ss.setStateValidityChecker(lambda s: value_at(s[0], s[1], s[2]) <= tau_f)
        self.si = self.ss.getSpaceInformation()
        # Only used by OMPL's interpolation helpers: our validator is exact, but keep the declared
        # resolution at half a voxel so any default motion check would also meet the requirement.
        extent = float(np.linalg.norm(hi - lo))
        self.si.setStateValidityCheckingResolution(min(0.5 * field.min_voxel / extent, 0.5))
        self.motion_validator = FieldMotionValidator(self.si, field, self.tau)
        self.si.setMotionValidator(self.motion_validator)
        self._start = self._state(start)
        self._goal = self._state(goal)
        self.ss.setStartAndGoalStates(self._start, self._goal)
        self.planner: og.RRTstar | None = None
        self.iterations = 0

    def _state(self, p: np.ndarray) -> ob.State:
        s = self.space.allocState()
        for d in range(3):
            s[d] = float(p[d])
        return s

    def solve_rrt_star(self, objective: ob.OptimizationObjective, deadline: float, k_nearest: bool = True) -> bool:
        """Run RRT* until ``deadline`` (perf_counter) or ``max_iterations``; True on an exact solution."""
        self.ss.setOptimizationObjective(objective)
        planner = og.RRTstar(self.si)
        planner.setKNearest(k_nearest)
        if self.settings.range is not None:
            planner.setRange(self.settings.range)
        planner.setGoalBias(self.settings.goal_bias)
        self.ss.setPlanner(planner)
        self.planner = planner
        max_it = self.settings.max_iterations

        def stop() -> bool:
            if max_it is not None and planner.numIterations() >= max_it:
                return True
            return time.perf_counter() >= deadline

        self.ss.solve(ob.PlannerTerminationCondition(stop))
        self.iterations = int(planner.numIterations())
        return bool(self.ss.haveExactSolutionPath())

    def solution(self) -> og.PathGeometric:
        """The planner's current best path (an OMPL PathGeometric)."""
        return self.ss.getSolutionPath()

    def simplify(
        self, path: og.PathGeometric, deadline: float, objective: ob.OptimizationObjective | None
    ) -> og.PathGeometric:
        """Return ``path`` shortened by OMPL's PathSimplifier, until converged or ``deadline``.

        Rope shortcutting, vertex reduction and partial shortcuts pull the path taut without leaving its
        homotopy class, so this refines what RRT* found rather than searching again. Each step is kept
        only if it lowers the objective (some simplifier steps optimize length, not the given objective).
        """
        ps = og.PathSimplifier(self.si, self.ss.getGoal(), objective) if objective else og.PathSimplifier(self.si)
        steps = (ps.ropeShortcutPath, ps.reduceVertices, ps.partialShortcutPath)
        cost = _path_cost(path, objective)
        for _ in range(50):
            start_cost = cost
            for step in steps:
                if time.perf_counter() >= deadline:
                    return path
                cand = og.PathGeometric(path)
                step(cand)
                new_cost = _path_cost(cand, objective)
                if new_cost < cost:
                    path, cost = cand, new_cost
            if cost > start_cost - 1e-9 * max(1.0, start_cost):
                break
        return path


def _path_cost(path: og.PathGeometric, objective: ob.OptimizationObjective | None) -> float:
    if objective is None:
        return float(path.length())
    return float(path.cost(objective).value())


def path_points(path: og.PathGeometric) -> np.ndarray:
    """An OMPL path as an (N, 3) float64 array."""
    return np.array([[s[0], s[1], s[2]] for s in path.getStates()], dtype=np.float64)

