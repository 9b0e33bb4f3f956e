# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field synth-dataset --out DIR``: a training dataset straight from the synthetic world, at scale.

Thin: the work is :mod:`tactile_field_ros_nodes.jobs.synthetic_dataset` (train objects by the cheap
ground-truth route, validation and test by the full route; resumable, one sample per object).
"""

from __future__ import annotations

import argparse
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``synth-dataset`` subcommand."""
    p = subparsers.add_parser(
        "synth-dataset", help="build a train/validation/test dataset from the synthetic world's populations",
        description="Builds a dataset from procedural objects: --train objects whose ground truth takes the cheap "
                    "route (the simulator's pressures through the measured estimator error model), --validation "
                    "and --test objects (held-out designs and stiffness band) on the full route (rendered tactile "
                    "images through the classical estimator). Each object is kept under OUT/samples as soon as "
                    "it is done, so a rerun resumes; OUT/dataset is then written from the samples present.")
    p.add_argument("--out", type=Path, required=True, help="output directory (samples/ and dataset/)")
    p.add_argument("--train", type=int, default=1000, help="training objects (default 1000)")
    p.add_argument("--validation", type=int, default=24, help="validation objects (default 24)")
    p.add_argument("--test", type=int, default=24, help="held-out test objects (default 24)")
    p.add_argument("--calibration", default="", help="GelSight calibration for the full route "
                                                     "(tactile-field calibrate-gelsight)")
    p.add_argument("--views", type=int, default=24, help="rendered views per object (default 24)")
    p.add_argument("--image-size", type=int, default=64, help="square network input size (default 64)")
    p.add_argument("--grid", type=int, default=100, help="ground-truth voxels per axis (default 100)")
    p.add_argument("--gelsight-frames", type=int, default=None,
                   help="GelSight frames per capture (default: the paper's campaign size, as `synth` records)")
    p.add_argument("--population-seed", type=int, default=0, help="which population (default 0)")
    p.add_argument("--workers", type=int, default=1, help="parallel processes (default 1)")
    p.add_argument("--assemble-only", action="store_true", help="build nothing; write OUT/dataset from the samples")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Build the missing samples, then assemble the dataset; print a line per object and the counts."""
    from tactile_field_ros.sensors.calibration import GelSightCalibration
    from tactile_field_ros_nodes.jobs.outputs import check_output_dir
    from tactile_field_ros_nodes.jobs.synthetic_dataset import SyntheticDatasetParams, assemble, build_samples

    check_output_dir(args.out)
    frames = {} if args.gelsight_frames is None else {"gelsight_frames": args.gelsight_frames}
    params = SyntheticDatasetParams(train=args.train, validation=args.validation, test=args.test,
                                    calibration=args.calibration, views=args.views, image_size=args.image_size,
                                    grid_size=args.grid, population_seed=args.population_seed, workers=args.workers,
                                    **frames)
    if args.calibration:  # read once up front: a bad file is one error before any object is built
        GelSightCalibration.load(args.calibration)
    if not args.assemble_only:
        for line in build_samples(args.out, params, progress=not args.quiet):
            print(line, flush=True)
    manifest = assemble(args.out, args.out / "dataset", params)
    print(f"wrote {manifest}")
    return 0
