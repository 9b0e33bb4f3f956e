# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The GelSight calibration procedure: ball presses in a recording -> the classical estimator's calibration.

A recording holds the session on ``gelsight/image_raw``; its metadata entry ``gelsight_calibration``
(or the caller's values) gives the ball radius, P_max, how many leading frames are no-contact
reference frames, and the load-cell force of each press frame by stamp. Without a real rig,
:func:`record_synthetic_ball_session` first records a simulated session of that shape. The
``calibrate-gelsight`` subcommand and the demo both call these functions.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.jobs.gelsight_frames import read_frames, recording_metadata
from tactile_field_ros_nodes.jobs.outputs import atomic_output, check_output_file

#: Where a recording keeps its camera frames of the gel.
DEFAULT_IMAGE_TOPIC = "gelsight/image_raw"


def record_synthetic_ball_session(path: str | Path, presses: int = 40, seed: int = 0,
                                  ball_radius_m: float | None = None) -> tuple[Path, int]:
    """Record a simulated ball-press session to ``path`` (written whole or not at all); (path, frames)."""
    from tactile_field_ros.sensors.calibration_data import (
        METADATA_KEY,
        BallPressConfig,
        ball_press_frames,
        calibration_stream,
        session_metadata,
    )
    from tactile_field_ros.synth.gelsight_sim import GelSightConfig

    radius = ball_radius_m if ball_radius_m is not None else BallPressConfig.ball_radius_m
    cfg = BallPressConfig(ball_radius_m=radius, presses=presses, seed=seed)
    gel = GelSightConfig()
    frames = ball_press_frames(cfg, gel)
    path = Path(path)
    check_output_file(path)
    with atomic_output(path) as partial:
        record_stream(calibration_stream(frames), partial, {METADATA_KEY: session_metadata(cfg, frames, gel.p_max)},
                      overwrite=True)
    return path, len(frames)


def session_parameters(path: Path, meta: dict | None, ball_radius: float | None = None, p_max: float | None = None,
                       reference_frames: int | None = None) -> tuple[float, float, int, dict[int, float]]:
    """Ball radius, P_max, reference frames and forces by stamp: from the given values, else the recording's metadata.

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

    radius = float(pick("--ball-radius", ball_radius, "ball_radius_m", False))
    pmax = float(pick("--p-max", p_max, "p_max_pa", False))
    n_ref = int(pick("--reference-frames", reference_frames, "reference_frames", True))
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
    return radius, pmax, n_ref, by_stamp


def calibrate_from_recording(recording: str | Path, out: str | Path, *, ball_radius: float | None = None,
                             p_max: float | None = None, reference_frames: int | None = None,
                             modulus: float | None = None,
                             image_topic: str = DEFAULT_IMAGE_TOPIC) -> dict[str, Any]:
    """Read the session, fit the calibration, write it to ``out`` (whole or not at all); its fit report."""
    from tactile_field_ros.sensors.calibration import fit_calibration
    from tactile_field_ros.sensors.calibration_data import METADATA_KEY

    path = Path(recording)
    check_output_file(out)
    radius, pmax, n_ref, forces_by_stamp = session_parameters(path, recording_metadata(path, METADATA_KEY),
                                                              ball_radius, p_max, reference_frames)
    stamps, frames, _ = read_frames(path, image_topic)
    if not 0 < n_ref < len(frames):
        raise ValueError(f"--reference-frames: {n_ref} leaves no press frames of the {len(frames)} recorded")
    press_idx = [i for i in range(n_ref, len(frames)) if not forces_by_stamp or stamps[i] in forces_by_stamp]
    forces = [forces_by_stamp[stamps[i]] for i in press_idx] if forces_by_stamp else None
    calib = fit_calibration(frames[:n_ref], frames[press_idx], radius, pmax, forces, modulus)
    with atomic_output(out) as partial:
        calib.save(partial)
    return calib.report


__all__ = ["DEFAULT_IMAGE_TOPIC", "calibrate_from_recording", "record_synthetic_ball_session", "session_parameters"]
