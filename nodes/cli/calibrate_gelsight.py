# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field calibrate-gelsight``: build the classical estimator's calibration from ball presses.

Thin: the procedure is :mod:`tactile_field_ros_nodes.jobs.calibrate_gelsight`.

From a recording: ``tactile-field calibrate-gelsight CALIB.mcap --out gelsight.safetensors``. The
recording holds the session on ``gelsight/image_raw``; its metadata entry ``gelsight_calibration``
(or the command-line options) gives the ball radius, P_max, how many leading frames are no-contact
reference frames, and the load-cell force of each press frame by stamp. Without a real rig,
``--synthetic-ball CALIB.mcap`` first records a simulated session of that shape.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from tactile_field_ros_nodes.cli._args import finite_float


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``calibrate-gelsight`` subcommand."""
    p = subparsers.add_parser(
        "calibrate-gelsight", help="fit the GelSight gradient table and gel modulus from ball presses",
        description="Fit a GelSight calibration (reference frame, colour->gradient table, Winkler modulus, P_max) "
                    "from a recording of ball presses, written as one .safetensors file. With --synthetic-ball, "
                    "first record a simulated ball-press session to that path.")
    p.add_argument("recording", nargs="?", help="calibration recording (.mcap); not needed with --synthetic-ball")
    p.add_argument("--out", type=Path, help="calibration file to write (.safetensors)")
    p.add_argument("--synthetic-ball", type=Path, metavar="MCAP",
                   help="record a simulated ball-press session to MCAP and calibrate from it")
    p.add_argument("--presses", type=int, default=40, help="presses in the synthetic session (default 40)")
    p.add_argument("--seed", type=int, default=0, help="seed of the synthetic session (default 0)")
    p.add_argument("--ball-radius", type=finite_float, help="ball radius in metres (default: recording metadata; "
                                                     "synthetic 0.0025)")
    p.add_argument("--p-max", type=finite_float, help="P_max in Pa (default: recording metadata)")
    p.add_argument("--reference-frames", type=int, help="leading no-contact frames (default: recording metadata)")
    p.add_argument("--modulus", type=finite_float, help="gel Winkler modulus Pa/m, if the recording has no forces")
    p.add_argument("--image-topic", default="gelsight/image_raw", help="image topic (default gelsight/image_raw)")
    p.add_argument("--overwrite", action="store_true", help="replace an existing synthetic recording")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Record (optionally), then calibrate; print the fit report. Exit 0 on success."""
    from tactile_field_ros_nodes.jobs.calibrate_gelsight import calibrate_from_recording, record_synthetic_ball_session
    from tactile_field_ros_nodes.jobs.outputs import check_output_file

    if args.synthetic_ball is None and args.recording is None:
        raise ValueError("give a calibration RECORDING or --synthetic-ball MCAP")
    if args.synthetic_ball is not None and args.recording is not None:
        raise ValueError("give either a RECORDING or --synthetic-ball, not both")
    if args.out is None:
        raise ValueError("--out: the calibration file to write is required")
    check_output_file(args.out)
    path = args.recording
    if args.synthetic_ball is not None:
        if Path(args.synthetic_ball).exists() and not args.overwrite:
            raise FileExistsError(f"--synthetic-ball: {args.synthetic_ball} exists (pass --overwrite to replace it)")
        path, frames = record_synthetic_ball_session(args.synthetic_ball, args.presses, args.seed, args.ball_radius)
        print(f"wrote {path} ({frames} frames, {args.presses} presses)")
    report = calibrate_from_recording(path, args.out, ball_radius=args.ball_radius, p_max=args.p_max,
                                      reference_frames=args.reference_frames, modulus=args.modulus,
                                      image_topic=args.image_topic)
    summary = {k: v for k, v in report.items() if not isinstance(v, list)}
    print(json.dumps(summary, indent=2, sort_keys=True))
    print(f"wrote {args.out}")
    return 0
