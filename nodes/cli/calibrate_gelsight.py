# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field calibrate-gelsight``: build the classical estimator's calibration from ball presses.

From a recording: ``tactile-field calibrate-gelsight CALIB.mcap --out gelsight.safetensors``. The
recording holds the session on ``gelsight/image_raw``; its metadata entry ``gelsight_calibration``
(or the command-line options) gives the ball radius, P_max, how many leading frames are no-contact
reference frames, and the load-cell force of each press frame by stamp. Without a real rig,
``--synthetic-ball CALIB.mcap`` first records a simulated session of that shape.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

from nodes.cli._args import finite_float
from tactile_field_ros.validation import ValidationError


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


def _write_synthetic(args: argparse.Namespace) -> Path:
    from nodes.capture import record_stream
    from nodes.cli._outputs import atomic_output
    from tactile_field_ros.sensors.calibration_data import (
        METADATA_KEY,
        BallPressConfig,
        ball_press_frames,
        calibration_stream,
        session_metadata,
    )
    from tactile_field_ros.synth.gelsight_sim import GelSightConfig

    radius = args.ball_radius if args.ball_radius is not None else BallPressConfig.ball_radius_m
    cfg = BallPressConfig(ball_radius_m=radius, presses=args.presses, seed=args.seed)
    gel = GelSightConfig()
    frames = ball_press_frames(cfg, gel)
    with atomic_output(args.synthetic_ball) as partial:
        record_stream(calibration_stream(frames), partial, {METADATA_KEY: session_metadata(cfg, frames, gel.p_max)},
                      overwrite=True)
    print(f"wrote {args.synthetic_ball} ({len(frames)} frames, {cfg.presses} presses)")
    return Path(args.synthetic_ball)


def _session(args: argparse.Namespace, path: Path, meta: dict | None) -> tuple[float, float, int, dict[int, float]]:
    """Ball radius, P_max, reference frames and forces by stamp: from the options, else the recording's metadata.

    The metadata comes from a file, so each value is checked (type, finite, positive), naming where it came from.
    """
    from tactile_field_ros.sensors.calibration_data import METADATA_KEY

    meta = meta or {}  # recording_metadata gives a JSON object or None

    def pick(option: str, given: object, key: str, want_int: bool) -> float | int:
        source = option if given is not None else f"{path}: metadata {METADATA_KEY!r} key {key!r}"
        value = given if given is not None else meta.get(key)
        if value is None:
            raise ValidationError(f"{option}: not in the recording's {METADATA_KEY!r} metadata; give it on the "
                                  f"command line")
        if want_int:
            ok = isinstance(value, int) and not isinstance(value, bool) and value > 0
        else:
            ok = isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value) and value > 0
        if not ok:
            raise ValidationError(f"{source}: expected a positive {'integer' if want_int else 'number'}, "
                                  f"got {value!r}")
        return value

    radius = float(pick("--ball-radius", args.ball_radius, "ball_radius_m", False))
    p_max = float(pick("--p-max", args.p_max, "p_max_pa", False))
    n_ref = int(pick("--reference-frames", args.reference_frames, "reference_frames", True))
    forces = meta.get("press_forces_n", {})
    where = f"{path}: metadata {METADATA_KEY!r} key 'press_forces_n'"
    if not isinstance(forces, dict):
        raise ValidationError(f"{where}: expected an object of stamp -> force, got {type(forces).__name__}")
    by_stamp: dict[int, float] = {}
    for stamp, force in forces.items():
        if not stamp.isdigit() or isinstance(force, bool) or not isinstance(force, int | float) \
                or not math.isfinite(force) or force < 0:
            raise ValidationError(f"{where}: expected integer stamps and finite forces >= 0, got {stamp!r}: {force!r}")
        by_stamp[int(stamp)] = float(force)
    return radius, p_max, n_ref, by_stamp


def run(args: argparse.Namespace) -> int:
    """Record (optionally), read, fit, save; print the fit report. Exit 0 on success."""
    from nodes.cli._gelsight_io import read_frames, recording_metadata
    from nodes.cli._outputs import atomic_output, check_output_file
    from tactile_field_ros.sensors.calibration import fit_calibration
    from tactile_field_ros.sensors.calibration_data import METADATA_KEY

    if args.synthetic_ball is None and args.recording is None:
        raise ValueError("give a calibration RECORDING or --synthetic-ball MCAP")
    if args.synthetic_ball is not None and args.recording is not None:
        raise ValueError("give either a RECORDING or --synthetic-ball, not both")
    if args.out is None:
        raise ValueError("--out: the calibration file to write is required")
    check_output_file(args.out)
    if args.synthetic_ball is not None:
        check_output_file(args.synthetic_ball)
        if Path(args.synthetic_ball).exists() and not args.overwrite:
            raise FileExistsError(f"--synthetic-ball: {args.synthetic_ball} exists (pass --overwrite to replace it)")
    path = _write_synthetic(args) if args.synthetic_ball is not None else Path(args.recording)
    radius, p_max, n_ref, forces_by_stamp = _session(args, path, recording_metadata(path, METADATA_KEY))
    stamps, frames, _ = read_frames(path, args.image_topic)
    if not 0 < n_ref < len(frames):
        raise ValueError(f"--reference-frames: {n_ref} leaves no press frames of the {len(frames)} recorded")
    press_idx = [i for i in range(n_ref, len(frames)) if not forces_by_stamp or stamps[i] in forces_by_stamp]
    forces = [forces_by_stamp[stamps[i]] for i in press_idx] if forces_by_stamp else None
    calib = fit_calibration(frames[:n_ref], frames[press_idx], float(radius), float(p_max), forces, args.modulus)
    with atomic_output(args.out) as partial:
        calib.save(partial)
    summary = {k: v for k, v in calib.report.items() if not isinstance(v, list)}
    print(json.dumps(summary, indent=2, sort_keys=True))
    print(f"wrote {args.out}")
    return 0
