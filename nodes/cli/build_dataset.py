# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field build-dataset RECORDINGS… --out DIR``: capture recordings -> training dataset shards."""

from __future__ import annotations

import argparse
import json
from pathlib import Path


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``build-dataset`` subcommand."""
    p = subparsers.add_parser(
        "build-dataset", help="fuse capture recordings into a training dataset (shards + JSON manifest)",
        description="Fuses each capture recording into its ground-truth field (paper eq. 5, 100^3 over [-1,1]^3), "
                    "takes its posed views (the recording's own images, or --views N renders over the paper's "
                    "evaluation sphere for synthetic recordings), resizes them to the network's input and writes "
                    "safetensors shards + manifest.json, split by object (stratified by kind).")
    p.add_argument("recordings", nargs="+", type=Path, help="capture recordings (.mcap), one object each")
    p.add_argument("--out", type=Path, required=True, help="dataset directory")
    p.add_argument("--views", type=int, default=None,
                   help="render N evaluation views per object (synthetic recordings); default: the recording's images")
    p.add_argument("--calibration", help="GelSight calibration (tactile-field calibrate-gelsight)")
    p.add_argument("--image-size", type=int, default=64, help="square network input size (default 64)")
    p.add_argument("--grid", type=int, default=100, help="ground-truth voxels per axis (default 100)")
    p.add_argument("--test-objects", type=int, default=8, help="held-out objects (default 8, the paper's)")
    p.add_argument("--seed", type=int, default=0, help="split and render-noise seed (default 0)")
    p.add_argument("--workers", type=int, default=1, help="parallel processes (default 1)")
    p.add_argument("--background", choices=("white", "scene"), default="white",
                   help="rendered views: white (segmented, LRM-style input; default) or the scene's table and backdrop")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Build the dataset and print its manifest summary."""
    from tactile_field_ros.model.dataset import SPLITS
    from tactile_field_ros.sensors.calibration import GelSightCalibration
    from tactile_field_ros.synth.capture import MAX_IMAGE_SIDE, MAX_VIEWS
    from tactile_field_ros.validation import ValidationError
    from tactile_field_ros_nodes.cli._args import check_grid_option
    from tactile_field_ros_nodes.jobs.dataset_builder import BuildParams, build_dataset
    from tactile_field_ros_nodes.jobs.outputs import check_output_dir

    check_output_dir(args.out)
    check_grid_option("--grid", args.grid)
    for option, value, most in (("--image-size", args.image_size, MAX_IMAGE_SIDE), ("--views", args.views, MAX_VIEWS)):
        if value is not None and value > most:
            raise ValidationError(f"{option}: at most {most}, got {value}")
    if args.calibration is not None:  # read once up front: a bad file is one error, not one per recording
        GelSightCalibration.load(args.calibration)
    params = BuildParams(calibration=args.calibration, views=args.views, image_size=args.image_size,
                         grid_size=args.grid, test_objects=args.test_objects, seed=args.seed, workers=args.workers,
                         background=args.background)
    manifest_path = build_dataset(args.recordings, args.out, params, progress=not args.quiet)
    manifest = json.loads(manifest_path.read_text())
    counts = {s: sum(1 for o in manifest["objects"] if o["split"] == s) for s in SPLITS}
    print(f"{len(manifest['objects'])} objects ({counts['train']} train / {counts['test']} test), "
          f"{manifest['views']} views of {manifest['image_size'][0]}x{manifest['image_size'][1]}, "
          f"grid {'x'.join(map(str, manifest['grid_shape']))}, {len(manifest['shards'])} shards")
    print(f"wrote {manifest_path}")
    return 0
