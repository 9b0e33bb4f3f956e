# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field demo``: the whole pipeline on the synthetic world, writing everything under --out."""

from __future__ import annotations

import argparse
import dataclasses

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.cli._args import check_grid_option
from tactile_field_ros_nodes.jobs.demo import DemoSettings, run_demo
from tactile_field_ros_nodes.jobs.outputs import check_output_dir


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``demo`` subcommand."""
    p = sub.add_parser("demo", help="run the whole pipeline on the synthetic world (the main job)",
                       description="Records every message type to MCAP and replays it; records synthetic "
                                   "captures of a plant, a light and a heavy object; calibrates the GelSight; "
                                   "fuses ground-truth tactile fields; predicts fields from single images with "
                                   "the shipped network and scores them over tau; plans RRT* paths through them.")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--seed", type=int, default=0, help="seed of the synthetic objects")
    p.add_argument("--gelsight-frames", type=int, default=DemoSettings.gelsight_frames,
                   help=f"GelSight frames per object (default {DemoSettings.gelsight_frames}; the paper used 7000+)")
    p.add_argument("--grid", type=int, default=DemoSettings.grid, help=f"voxels per axis (default {DemoSettings.grid})")
    p.set_defaults(func=run)


def _check_options(args: argparse.Namespace) -> None:
    """Refuse option values the stages would refuse, before the first stage runs (it takes a while)."""
    from tactile_field_ros.synth.capture import MAX_GELSIGHT_FRAMES

    if args.seed < 0:
        raise ValidationError(f"--seed: must be >= 0, got {args.seed}")
    if not 0 < args.gelsight_frames <= MAX_GELSIGHT_FRAMES:
        raise ValidationError(f"--gelsight-frames: expected an integer in [1, {MAX_GELSIGHT_FRAMES}], "
                              f"got {args.gelsight_frames}")
    check_grid_option("--grid", args.grid)


def run(args: argparse.Namespace) -> int:
    """Run the demo."""
    check_output_dir(args.out)
    _check_options(args)
    settings = dataclasses.replace(DemoSettings(), seed=args.seed, gelsight_frames=args.gelsight_frames, grid=args.grid)
    run_demo(args.out, settings)
    return 0
