# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""How good and how fast are the RRT* paths? Ratio to the grid reference, planning time, check rate.

For the paper's trial problems on synthetic plant / light / heavy fields (both taus) plus the 3D ball
problem, the reference planner (26-connected Dijkstra + any-angle shortening, measured in the same
run) gives a near-optimal length. Problems whose straight line is already free are left out (both
planners return it). Goal: median RRT* / reference length <= 1.05 at a 1 s budget.

    python bench/planning.py [--grid 64] [--trials 4] [--budget 1.0]
"""

from __future__ import annotations

import argparse
import statistics
import time

import numpy as np
from tqdm import tqdm

from tactile_field_ros.planning.grid_field import GridField
from tactile_field_ros.planning.ompl_setup import PlannerSettings
from tactile_field_ros.planning.reference import reference_shortest_path
from tactile_field_ros.planning.rrt_star import plan_path_detailed
from tactile_field_ros.planning.scenes import KINDS, ball_obstacle, blurred_prediction, synthetic_field
from tactile_field_ros.planning.trials import circle_problems


def problems(grid: int, trials: int) -> list[tuple[str, GridField, float, np.ndarray, np.ndarray]]:
    out = [("ball3d", GridField(ball_obstacle(grid, (0.5, 0.5, 0.5), 0.25)), 0.5, np.zeros(3), np.ones(3))]
    for kind in KINDS:
        field = GridField(blurred_prediction(synthetic_field(kind, grid)))
        for tau in (0.09, 0.3):
            for s, g in circle_problems(kind, trials, seed=1):
                if field.segment_max(s, g) > tau:
                    out.append((f"{kind}@{tau:g}", field, tau, s, g))
    return out


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--grid", type=int, default=64, help="voxels per axis of the synthetic fields")
    ap.add_argument("--trials", type=int, default=4, help="circle problems per kind and tau")
    ap.add_argument("--budget", type=float, default=1.0, help="RRT* wall-clock budget per problem (s)")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    rows = []
    for name, field, tau, s, g in tqdm(problems(args.grid, args.trials), desc="problems"):
        t0 = time.perf_counter()
        ref = reference_shortest_path(field, tau, s, g)
        t_ref = time.perf_counter() - t0
        res = plan_path_detailed(field, tau, s, g, PlannerSettings(time_limit=args.budget, seed=args.seed))
        rows.append((name, ref.length, res.raw_length, res.length, res.planning_time, t_ref, res))
    print(f"\n{'problem':<12} {'ref len':>8} {'rrt raw':>8} {'rrt+simp':>8} {'ratio':>7} {'t_rrt':>6} {'t_ref':>6}"
          f" {'iters':>6} {'states/s':>10}")
    for name, ref_len, raw, length, t_plan, t_ref, res in rows:
        rate = res.states_checked / res.check_seconds if res.check_seconds > 0 else float("nan")
        print(f"{name:<12} {ref_len:8.4f} {raw:8.4f} {length:8.4f} {length / ref_len:7.4f} {t_plan:6.2f} {t_ref:6.2f}"
              f" {res.iterations:6d} {rate:10.3g}")
    ratios = [r[3] / r[1] for r in rows]
    raw_ratios = [r[2] / r[1] for r in rows]
    states = sum(r[6].states_checked for r in rows)
    secs = sum(r[6].check_seconds for r in rows)
    plan_secs = sum(r[4] for r in rows)
    print(f"\nproblems: {len(rows)}   budget: {args.budget:g} s   grid: {args.grid}^3")
    print(f"median ratio RRT*+simplify / reference: {statistics.median(ratios):.4f}   (goal <= 1.05)"
          f"   max {max(ratios):.4f}")
    print(f"median ratio raw RRT* / reference:      {statistics.median(raw_ratios):.4f}")
    print(f"median planning time: {statistics.median(r[4] for r in rows):.3f} s   "
          f"median reference time: {statistics.median(r[5] for r in rows):.3f} s")
    print(f"voxel states checked per second (in the motion validator): {states / secs:.3g}   "
          f"validator share of planning time: {secs / plan_secs:.0%}")
    print(f"motions checked: {sum(r[6].motions_checked for r in rows)}, of which O(1) clearance accepts are "
          f"counted as 2 states each")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
