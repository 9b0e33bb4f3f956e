# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""RRT* planning over superlevel sets of tactile fields, planning trials, and cost-aware planning.

Entry points: :func:`plan_path` (threshold RRT*, paper §IV-B), :func:`plan_path_cost_aware`
(length + λ ∫ Ŝ ds), :func:`reference_shortest_path` (grid optimum for benches),
:func:`planning_trials` / :func:`summarize_trials` (Table II), :func:`path_to_planned_path`.
"""

from tactile_field_ros.planning.conversions import path_to_planned_path
from tactile_field_ros.planning.cost_aware import interaction_cost, plan_path_cost_aware
from tactile_field_ros.planning.grid_field import GridField, path_length
from tactile_field_ros.planning.ompl_setup import NoPathFoundError, PlannerSettings
from tactile_field_ros.planning.reference import reference_shortest_path
from tactile_field_ros.planning.rrt_star import PlanResult, plan_path, plan_path_detailed
from tactile_field_ros.planning.trials import TrialResult, circle_problems, planning_trials, summarize_trials

__all__ = [
    "GridField",
    "NoPathFoundError",
    "PlanResult",
    "PlannerSettings",
    "TrialResult",
    "circle_problems",
    "interaction_cost",
    "path_length",
    "path_to_planned_path",
    "plan_path",
    "plan_path_cost_aware",
    "plan_path_detailed",
    "planning_trials",
    "reference_shortest_path",
    "summarize_trials",
]
