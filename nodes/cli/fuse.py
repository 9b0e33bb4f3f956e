# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field fuse``: a capture recording -> its ground-truth tactile field (field file + PNG)."""

from __future__ import annotations

import argparse

from tactile_field_ros_nodes.jobs.fuse import fuse_recording, refuse_existing_outputs, save_fused_field


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``fuse`` subcommand."""
    p = sub.add_parser("fuse", help="fuse a capture recording into its ground-truth tactile field",
                       description="Replays a capture (synthetic or real) through GelSight pressure estimation, "
                                   "pose sync and fusion (paper eq. 5), and writes the field as .npz (normalized "
                                   "[-1,1]^3 grid + JSON metadata with the transform to metres) and a PNG.")
    p.add_argument("recording", help="capture recording (.mcap)")
    p.add_argument("--out", required=True, help="output field file (.npz; a .png is written beside it)")
    p.add_argument("--calibration", help="GelSight calibration (tactile-field calibrate-gelsight)")
    p.add_argument("--estimator", choices=("classical", "learned"), default="classical")
    p.add_argument("--weights", help="learned estimator weights (.safetensors)")
    p.add_argument("--density", help="geometry density grid (.npz); default: the synthetic object of the recording")
    p.add_argument("--grid", type=int, default=100, help="voxels per axis (default 100)")
    p.add_argument("--force", action="store_true", help="replace the field file and PNG if they exist")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Fuse, save, report; existing outputs are refused before any work unless --force."""
    if not args.force:
        refuse_existing_outputs(args.out)
    result = fuse_recording(args.recording, calibration=args.calibration, estimator=args.estimator,
                            weights=args.weights, density_file=args.density, grid_size=args.grid,
                            progress=not args.quiet)
    path = save_fused_field(result, args.out, overwrite=args.force)
    values = result.field.grid.values
    print(f"fused {result.fusion.frames_fused} contact frames ({sum(result.fusion.frames_dropped.values())} "
          f"dropped) into a {'x'.join(map(str, values.shape))} field: max {values.max():.3f}, "
          f"{int((values > 0).sum())} voxels inside")
    print(f"wrote {path} and {path.with_suffix('.png')}")
    return 0
