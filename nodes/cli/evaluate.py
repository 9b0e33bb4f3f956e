# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field evaluate CHECKPOINT DATASET --out DIR``: the paper's Table I and Figs 3-6."""

from __future__ import annotations

import argparse

from tactile_field_ros_nodes.cli._args import check_like_parameter, finite_float
from tactile_field_ros_nodes.jobs.evaluate import DEFAULT_BASELINE, DEFAULT_OURS, EVAL_SPLITS, SCENE_SEGMENTATIONS


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``evaluate`` subcommand."""
    p = subparsers.add_parser(
        "evaluate", help="Table I (IoU, Chamfer, F1@0.05 over tau) on held-out objects, with baselines",
        description="Predicts a field from each input view of the dataset's held-out objects and scores it "
                    "against the ground truth over the interaction thresholds tau, for ours (CHECKPOINT), the "
                    "photometric-only network read as binary occupancy (the paper's LRM row) and the ground-truth "
                    "geometry as occupancy. Writes DIR/metrics.json, DIR/metrics_vs_tau.png (Figs 3-5), "
                    "DIR/qualitative.png (Fig. 6) and DIR/fields/<object>/*.npz for plan-eval. "
                    f"Shipped checkpoints: {DEFAULT_OURS}.safetensors (ours) and "
                    f"{DEFAULT_BASELINE}.safetensors (photometric only).")
    p.add_argument("checkpoint", nargs="?", default=str(DEFAULT_OURS),
                   help=f"our checkpoint (stem or .safetensors; default {DEFAULT_OURS})")
    p.add_argument("dataset", help="dataset directory (tactile-field build-dataset)")
    p.add_argument("--out", required=True, help="output directory")
    p.add_argument("--baseline", default=str(DEFAULT_BASELINE),
                   help="photometric-only checkpoint (default: the shipped one); 'none' to skip it")
    p.add_argument("--views", type=int, default=120, help="input views per held-out object (default 120)")
    p.add_argument("--objects", type=int, default=None, help="only the first N held-out objects")
    p.add_argument("--split", default="test", choices=EVAL_SPLITS,
                   help="objects to score: validation while choosing a recipe, test (the held-out objects, "
                        "default) once per shipped model")
    p.add_argument("--taus", type=finite_float, nargs="+", default=None,
                   help="interaction thresholds (default: EVAL_TAUS)")
    p.add_argument("--occupancy-sigma", type=finite_float, default=None,
                   help="density level of the baseline's occupancy (default: chosen on training objects)")
    p.add_argument("--exact", action="store_true", help="exact object-frame queries (about 4x slower)")
    p.add_argument("--workers", type=int, default=2, help="worker processes (default 2)")
    p.add_argument("--scene-segmentation", default="grabcut", choices=SCENE_SEGMENTATIONS,
                   help="also predict from each view re-rendered on its table and segmented this way (synthetic "
                        "held-out objects; rows ours_scene, ours_scene_raw); none: skip (default grabcut)")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Evaluate and print Table I."""
    from tactile_field_ros.evaluation.report import EVAL_TAUS
    from tactile_field_ros_nodes.jobs.evaluate import EvalParams, evaluate
    from tactile_field_ros_nodes.jobs.outputs import check_output_dir
    from tactile_field_ros_nodes.planner import PlannerParams

    params = EvalParams(baseline=None if args.baseline.lower() == "none" else args.baseline, views=args.views,
                        taus=tuple(args.taus) if args.taus else EVAL_TAUS, occupancy_sigma=args.occupancy_sigma,
                        exact=args.exact, workers=args.workers, objects=args.objects, split=args.split,
                        scene_segmentation=args.scene_segmentation)
    check_output_dir(args.out)
    if args.objects is not None and args.objects < 1:
        raise ValueError(f"--objects: must be a positive integer, got {args.objects}")
    for tau in args.taus or ():  # the interaction threshold the planner node takes
        check_like_parameter("--taus", tau, PlannerParams, "tau")
    report = evaluate(args.checkpoint, args.dataset, args.out, params, progress=not args.quiet)
    print(report["table1"])
    scene = report["scene_inputs"]
    print(f"\nours from scene-background inputs ({scene['segmentation']}; mask IoU mean "
          f"{scene['mask_iou']['mean']:.3f}, min {scene['mask_iou']['min']:.3f}):\n{scene['table']}"
          if "table" in scene else f"scene-background rows: skipped ({scene['skipped']})")
    t = report["timing_s"]
    print(f"{len(report['objects'])} objects x {report['views_per_object']} views, "
          f"occupancy level sigma = {report['occupancy']['sigma_threshold']}; {t['total']:.1f} s "
          f"({t['workers']} workers)")
    print(f"wrote {args.out}/metrics.json and " + ", ".join(report["figures"]))
    return 0
