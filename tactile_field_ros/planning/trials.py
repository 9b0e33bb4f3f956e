# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The paper's planning trials (§IV-B, Table II): plan on the predicted field, judge on the truth.

For each trial a start is drawn uniformly on a circle of radius 1.5 about the origin of the
normalized frame, at height 0.0 for light and heavy objects and -0.8 for plants, and the goal is the
antipodal point. The paper says only "start and goal sampled uniformly on the circle"; antipodal pairs
are the reading that matches its Table II, whose shortest mean length (3.00, light objects at high
tau) is the circle's diameter; independent angles would give a mean chord of 4R/pi = 1.91 and most
paths would miss the object. ``pairing="independent"`` draws both ends independently instead.

The path is planned against M̂_tau of the *predicted* field; its length is reported, and it
succeeds when no voxel it crosses lies in the *ground-truth* M_tau (every crossed voxel is checked,
see :mod:`grid_field`). A trial whose planner finds no path counts as a failure and has no length.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import asdict, dataclass

import numpy as np

from tactile_field_ros.planning.grid_field import GridField
from tactile_field_ros.planning.ompl_setup import NoPathFoundError, PlannerSettings
from tactile_field_ros.planning.rrt_star import PlanResult, plan_path_detailed
from tactile_field_ros.types import VoxelGrid
from tactile_field_ros.validation import ValidationError

__all__ = [
    "TRIAL_HEIGHTS",
    "TrialResult",
    "circle_problems",
    "planning_trials",
    "summarize_trials",
]

#: Start/goal height per object kind in the normalized frame (paper §IV-B).
TRIAL_HEIGHTS = {"plant": -0.8, "light": 0.0, "heavy": 0.0}
TRIAL_RADIUS = 1.5

Planner = Callable[[GridField, float, np.ndarray, np.ndarray, PlannerSettings], PlanResult]


@dataclass(frozen=True)
class TrialResult:
    """One trial: where it went, whether a path was found, its length and how it fared on the truth."""

    trial: int
    start: tuple[float, float, float]
    goal: tuple[float, float, float]
    planned: bool
    success: bool
    length: float
    gt_max: float
    gt_integral: float
    planning_time: float
    points: np.ndarray | None = None
    error: str = ""

    def to_json(self) -> dict:
        """A JSON-friendly record (without the waypoints)."""
        d = asdict(self)
        d.pop("points")
        for key in ("length", "gt_max", "gt_integral"):
            if not math.isfinite(d[key]):
                d[key] = None
        return d


def circle_problems(
    kind: str, n_trials: int, seed: int = 0, radius: float = TRIAL_RADIUS, pairing: str = "antipodal"
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Start/goal pairs on the circle at the kind's height (antipodal, or independent angles)."""
    if kind not in TRIAL_HEIGHTS:
        raise ValidationError(f"kind: expected one of {sorted(TRIAL_HEIGHTS)}, got {kind!r}")
    if n_trials < 1:
        raise ValidationError(f"n_trials: must be >= 1, got {n_trials}")
    if pairing not in ("antipodal", "independent"):
        raise ValidationError(f"pairing: expected 'antipodal' or 'independent', got {pairing!r}")
    rng = np.random.default_rng(seed)
    angles = rng.uniform(0.0, 2.0 * np.pi, size=(n_trials, 2))
    if pairing == "antipodal":
        angles[:, 1] = angles[:, 0] + np.pi
    z = TRIAL_HEIGHTS[kind]

    def on_circle(a: float) -> np.ndarray:
        return np.array([radius * math.cos(a), radius * math.sin(a), z])

    return [(on_circle(a), on_circle(b)) for a, b in angles]


def planning_trials(
    pred_field: VoxelGrid | np.ndarray,
    gt_field: VoxelGrid | np.ndarray,
    tau: float,
    kind: str,
    n_trials: int,
    seed: int = 0,
    time_limit: float = 1.0,
    planner: Planner | None = None,
    keep_points: bool = False,
    pairing: str = "antipodal",
) -> list[TrialResult]:
    """Run ``n_trials`` paper trials; ``planner`` defaults to threshold RRT* (plan_path_detailed)."""
    pred = GridField(pred_field)
    gt = GridField(gt_field)
    plan = planner or (lambda f, t, s, g, st: plan_path_detailed(f, t, s, g, st))
    results = []
    for t, (s, g) in enumerate(circle_problems(kind, n_trials, seed, pairing=pairing)):
        settings = PlannerSettings(time_limit=time_limit, seed=seed * 100003 + t)
        try:
            res = plan(pred, tau, s, g, settings)
        except (NoPathFoundError, ValidationError) as exc:
            results.append(
                TrialResult(
                    t, tuple(s), tuple(g), False, False, math.nan, math.nan, math.nan, time_limit, None, str(exc)
                )
            )
            continue
        gt_max = gt.path_max(res.points)
        results.append(
            TrialResult(
                trial=t,
                start=tuple(float(v) for v in s),
                goal=tuple(float(v) for v in g),
                planned=True,
                success=bool(gt_max <= tau),
                length=res.length,
                gt_max=gt_max,
                gt_integral=gt.path_integral(res.points),
                planning_time=res.planning_time,
                points=res.points if keep_points else None,
            )
        )
    return results


def summarize_trials(results: Sequence[TrialResult]) -> dict[str, float | int | None]:
    """Table II cell: mean length over planned trials, success rate over all trials."""
    n = len(results)
    lengths = [r.length for r in results if r.planned]
    return {
        "len": float(np.mean(lengths)) if lengths else None,
        "suc": float(sum(r.success for r in results) / n) if n else None,
        "n_trials": n,
        "n_planned": len(lengths),
        "gt_integral": float(np.mean([r.gt_integral for r in results if r.planned])) if lengths else None,
    }
