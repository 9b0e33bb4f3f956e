# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The §4 experiment: cost-aware planning versus the threshold planner, judged on the truth.

On plant- and light-like scenes, both planners plan on the same *predicted* field with the same hard
limit (threshold planner at tau = tau_max; cost-aware planner with hard collision above tau_max), on
the paper's trial problems. Each path is then judged on the *ground truth*: success (never enters
M_tau_max), its length, and the integrated ground-truth pressure ∫ S ds along it.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
from tqdm import tqdm

from tactile_field_ros.planning.cost_aware import plan_path_cost_aware_detailed
from tactile_field_ros.planning.grid_field import GridField
from tactile_field_ros.planning.ompl_setup import NoPathFoundError, PlannerSettings
from tactile_field_ros.planning.rrt_star import plan_path_detailed
from tactile_field_ros.planning.scenes import blurred_prediction, synthetic_field
from tactile_field_ros.planning.trials import circle_problems

__all__ = ["cost_aware_experiment", "format_cost_aware_report"]


def cost_aware_experiment(
    kinds: Sequence[str] = ("plant", "light"),
    lams: Sequence[float] = (1.0, 3.0),
    tau_max: float = 0.3,
    n_trials: int = 8,
    grid: int = 64,
    seed: int = 0,
    time_limit: float = 1.0,
    cost_time_limit: float = 2.0,
    progress: bool = True,
) -> list[dict]:
    """One row per (kind, planner): mean success, length, GT ∫S ds, and changes vs the threshold planner."""
    rows = []
    for kind in kinds:
        gt = synthetic_field(kind, grid, seed)
        pred = blurred_prediction(gt, seed)
        gt_f, pred_f = GridField(gt), GridField(pred)
        problems = circle_problems(kind, n_trials, seed)
        planners = [("threshold", None)] + [(f"cost_aware(lam={lam:g})", lam) for lam in lams]
        per = {name: {"success": [], "length": [], "gt_integral": [], "failed": 0} for name, _ in planners}
        bar = tqdm(total=len(problems) * len(planners), desc=f"cost-aware {kind}", disable=not progress)
        for t, (s, g) in enumerate(problems):
            for name, lam in planners:
                try:
                    if lam is None:
                        res = plan_path_detailed(pred_f, tau_max, s, g, PlannerSettings(time_limit=time_limit, seed=t))
                    else:
                        res = plan_path_cost_aware_detailed(
                            pred_f, lam, tau_max, s, g, PlannerSettings(time_limit=cost_time_limit, seed=t)
                        )
                except NoPathFoundError:
                    per[name]["failed"] += 1
                    per[name]["success"].append(False)
                    bar.update()
                    continue
                per[name]["success"].append(gt_f.path_max(res.points) <= tau_max)
                per[name]["length"].append(res.length)
                per[name]["gt_integral"].append(gt_f.path_integral(res.points))
                bar.update()
        bar.close()
        base = per["threshold"]
        for name, _ in planners:
            d = per[name]
            row = {
                "kind": kind,
                "planner": name,
                "tau_max": tau_max,
                "n_trials": n_trials,
                "failed": d["failed"],
                "success": float(np.mean(d["success"])),
                "length": float(np.mean(d["length"])) if d["length"] else float("nan"),
                "gt_integral": float(np.mean(d["gt_integral"])) if d["gt_integral"] else float("nan"),
            }
            row["length_growth"] = row["length"] / float(np.mean(base["length"])) - 1.0
            base_int = float(np.mean(base["gt_integral"]))
            row["gt_integral_reduction"] = (1.0 - row["gt_integral"] / base_int) if base_int > 0 else float("nan")
            rows.append(row)
    return rows


def format_cost_aware_report(rows: Sequence[dict]) -> str:
    """Plain aligned text of :func:`cost_aware_experiment` rows."""
    head = f"{'kind':<6} {'planner':<22} {'suc':>5} {'len':>7} {'∫S ds (GT)':>11} {'Δlen':>7} {'Δ∫S':>7}"
    lines = [head, "-" * len(head)]
    for r in rows:
        lines.append(
            f"{r['kind']:<6} {r['planner']:<22} {r['success']:>5.2f} {r['length']:>7.3f} {r['gt_integral']:>11.4f} "
            f"{100 * r['length_growth']:>+6.1f}% {-100 * r['gt_integral_reduction']:>+6.1f}%"
        )
    return "\n".join(lines)
