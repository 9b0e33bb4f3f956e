# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field plan-eval FIELDS_DIR``: the paper's Table II (planning length and success)."""

from __future__ import annotations

import argparse

from tactile_field_ros_nodes.cli._args import check_like_parameter, finite_float


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``plan-eval`` subcommand."""
    p = subparsers.add_parser(
        "plan-eval",
        help="RRT* planning trials over predicted fields, judged on ground truth (paper Table II)",
        description="Reads FIELDS_DIR/<object_id>/gt.npz and <method>.npz field files (metadata 'kind' in "
        "plant/light/heavy), plans start→goal across a circle of radius 1.5 around each object on the "
        "method's field, checks every path against the ground-truth collision space, prints Table II "
        "and each method's paired success against photometric_only, and writes OUT/table2.json and "
        "OUT/paths_<object_id>.png.",
    )
    p.add_argument("fields_dir", help="directory of <object_id>/{gt,ours,photometric_only,gt_occupancy}.npz")
    p.add_argument("--out", default="plan_eval_out", help="output directory (default: %(default)s)")
    p.add_argument("--tau", type=finite_float, nargs="+", default=[0.09, 0.3], help="interaction thresholds")
    p.add_argument("--methods", nargs="+", default=["ours", "photometric_only", "gt_occupancy"],
                   help="method file names to evaluate (missing files are skipped)")
    p.add_argument("--trials", type=int, default=20, help="trials per object, method and tau")
    p.add_argument("--time-limit", type=finite_float, default=1.0, help="planning budget per trial in seconds")
    p.add_argument("--seed", type=int, default=0, help="seed for start/goal draws and the planner")
    p.add_argument("--no-figures", action="store_true", help="skip the PNG path figures")
    p.set_defaults(func=run)


def _check_options(args: argparse.Namespace) -> None:
    """The planner node's ranges for tau, the time budget and the seed, checked before the first trial."""
    from tactile_field_ros_nodes.planner import PlannerParams

    for tau in args.tau:
        check_like_parameter("--tau", tau, PlannerParams, "tau")
    check_like_parameter("--time-limit", args.time_limit, PlannerParams, "time_limit")
    check_like_parameter("--seed", args.seed, PlannerParams, "seed")
    if args.trials < 1:
        raise ValueError(f"--trials: must be a positive integer, got {args.trials}")


def run(args: argparse.Namespace) -> int:
    """Run the trials, print the table; exit 0 when every requested file was read."""
    from tactile_field_ros.planning.plan_eval import format_paired, format_table2, run_plan_eval
    from tactile_field_ros_nodes.jobs.outputs import check_output_dir

    check_output_dir(args.out)
    _check_options(args)
    result = run_plan_eval(
        args.fields_dir, args.out, taus=args.tau, methods=args.methods, n_trials=args.trials, seed=args.seed,
        time_limit=args.time_limit, figures=not args.no_figures,
    )
    print(format_table2(result))
    paired = format_paired(result)
    if paired:
        print("\nsame problems, same planner seeds (McNemar's exact test on the trials only one method solved):")
        print(paired)
    print(f"wrote {args.out}/table2.json" + "".join(f"\nwrote {f}" for f in result["figures"]))
    return 0
