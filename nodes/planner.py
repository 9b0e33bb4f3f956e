# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""planner: RRT* through the space outside {S > tau} of the latest field -> nav_msgs/Path.

Plans again whenever a new field or a new goal arrives, and publishes the set it avoids ({S > tau};
{S > tau_max} in cost_aware mode) as markers on ``tactile/superlevel`` for RViz and Foxglove. The path
is in the field's frame and units (metres for fields from tactile_fusion / field_predictor in metric
form). With ``mode: cost_aware`` it minimizes length + lambda * integral of S along the path, refusing S > tau_max.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactile_field_ros.planning import NoPathFoundError, path_to_planned_path, plan_path, plan_path_cost_aware
from tactile_field_ros.types import PlannedPath, PoseSample, SuperlevelSet, VoxelGrid
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.component import Component, In, Out, param
from tactile_field_ros_nodes.rclpy_host import run_component


@dataclass(frozen=True)
class PlannerParams:
    """Parameters of the planner node."""

    tau: float = param(0.09, "interaction threshold: states with S > tau are in collision", low=0.0, high=1.0,
                       live=True)
    start: list[float] = param([-1.5, 0.0, 0.0], "start x y z in the field's frame")
    goal: list[float] = param([1.5, 0.0, 0.0], "goal x y z in the field's frame (a planner/goal message overrides)")
    time_limit: float = param(1.0, "planning budget, seconds", low=0.01, high=600.0, live=True)
    seed: int = param(0, "random seed of the planner", low=0, high=2**31 - 1, live=True)
    max_iterations: int = param(0, "RRT* iterations per plan (0: until time_limit); with a budget that ends the "
                                "search before time_limit, a seed gives the same path on any host and load",
                                low=0, high=10**9, live=True)
    mode: str = param("threshold", "threshold (the paper's RRT*) or cost_aware", choices=("threshold", "cost_aware"),
                      live=True)
    lam: float = param(3.0, "cost_aware: weight of the integrated field against length", low=0.0, high=1e6, live=True)
    tau_max: float = param(0.3, "cost_aware: hard collision above this value", low=0.0, high=1.0, live=True)


class PlannerNode(Component):
    """See the module docstring."""

    name = "planner"
    Params = PlannerParams
    field = In("tactile/predicted_field", VoxelGrid, qos="latched")
    goal = In("planner/goal", PoseSample)
    path = Out("planner/path", PlannedPath)
    superlevel = Out("tactile/superlevel", SuperlevelSet, latched=True)

    def __init__(self, params: PlannerParams | None = None, **kwargs) -> None:
        super().__init__(params, **kwargs)
        for name in ("start", "goal"):
            value = getattr(self.params, name)
            if len(value) != 3 or not np.all(np.isfinite(np.asarray(value, float))):
                raise ValidationError(f"parameter {name!r}: expected 3 finite numbers x y z, got {value}")
        self._goal = np.asarray(self.params.goal, float)
        self._field: VoxelGrid | None = None
        self.last_path: PlannedPath | None = None
        self.failures = 0

    def on_field(self, grid: VoxelGrid) -> None:
        """A new field: keep it and plan on it."""
        self._field = grid
        # drawn once per field, not per goal: the set changes with the field (and the markers of a large
        # set cost one point per voxel)
        p = self.params
        self.superlevel.publish(SuperlevelSet(grid, p.tau if p.mode == "threshold" else p.tau_max))
        self.replan()

    def on_goal(self, sample: PoseSample) -> None:
        """A new goal (in the field's frame): plan towards it."""
        if self._field is not None and sample.frame_id != self._field.frame_id:
            raise ValidationError(f"goal in frame {sample.frame_id!r}, field in {self._field.frame_id!r}")
        self._goal = sample.pose.position.copy()
        self.replan()

    def replan(self) -> None:
        """Plan on the latest field; a failure is logged and counted, the node keeps running."""
        if self._field is None:
            return
        p = self.params
        start = np.asarray(p.start, float)
        budget = {"max_iterations": p.max_iterations} if p.max_iterations else {}
        try:
            if p.mode == "threshold":
                points = plan_path(self._field, p.tau, start, self._goal, time_limit=p.time_limit, seed=p.seed,
                                   **budget)
            else:
                points = plan_path_cost_aware(self._field, p.lam, p.tau_max, start, self._goal,
                                              time_limit=p.time_limit, seed=p.seed, **budget)
        except NoPathFoundError as exc:
            self.failures += 1
            self.log.warning("no path: %s", exc)
            return
        self.last_path = path_to_planned_path(points, self._field.frame_id, self._field.stamp)
        self.path.publish(self.last_path)


def main() -> int:
    """``ros2 run tactile_field_ros planner``."""
    return run_component(PlannerNode)
