# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field calibrate-gelsight`` and ``train-pressure`` through the real CLI, MCAP and files."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tactile_field_ros.sensors.calibration import GelSightCalibration
from tactile_field_ros.sensors.calibration_data import METADATA_KEY
from tactile_field_ros.sensors.classical import ClassicalPressureEstimator
from tactile_field_ros.sensors.learned import LearnedPressureEstimator, config_path
from tactile_field_ros_nodes.cli import main
from tactile_field_ros_nodes.jobs.gelsight_frames import read_frames, recording_metadata


def test_calibrate_from_synthetic_ball_recording(tmp_path, capsys):
    rec, out = tmp_path / "ball.mcap", tmp_path / "gs.safetensors"
    assert main(["calibrate-gelsight", "--synthetic-ball", str(rec), "--presses", "12", "--out", str(out)]) == 0
    meta = recording_metadata(rec, METADATA_KEY)
    assert meta["reference_frames"] == 10 and len(meta["press_forces_n"]) == 12
    stamps, frames, truth = read_frames(rec, "gelsight/image_raw", "gelsight/pressure_truth")
    assert frames.shape == (22, 240, 320, 3) and set(truth) == set(stamps)
    calib = GelSightCalibration.load(out)
    assert calib.report["circles_found"] == 12
    # the recording alone (metadata gives radius, P_max, forces) reproduces the same calibration
    again = tmp_path / "again.safetensors"
    assert main(["calibrate-gelsight", str(rec), "--out", str(again)]) == 0
    assert np.array_equal(GelSightCalibration.load(again).lut.table, calib.lut.table)
    est = ClassicalPressureEstimator.from_file(str(out))
    press = int(np.argmax([t.max() for t in truth.values()]))
    assert est.estimate_array(frames[press]).max() > 0.1
    assert "winkler_modulus_pa_per_m" in capsys.readouterr().out


def test_calibrate_errors_exit_1(tmp_path, capsys):
    assert main(["calibrate-gelsight", "--out", str(tmp_path / "x.safetensors")]) == 1
    assert "RECORDING or --synthetic-ball" in capsys.readouterr().err
    rec = tmp_path / "ball.mcap"
    assert main(["calibrate-gelsight", "--synthetic-ball", str(rec), "--presses", "2"]) == 1
    assert "--out" in capsys.readouterr().err
    assert main(["calibrate-gelsight", str(tmp_path / "missing.mcap"), "--out", str(tmp_path / "x.safetensors")]) == 1


def test_train_pressure_tiny(tmp_path, capsys):
    out = tmp_path / "unet.safetensors"
    assert main(["train-pressure", "--out", str(out), "--objects", "1", "--frames-per-object", "22", "--steps", "3",
                 "--batch-size", "4", "--channels", "4", "8", "8", "8"]) == 0
    cfg = json.loads(config_path(out).read_text())
    assert cfg["training"]["steps_run"] == 3 and cfg["training"]["command"].startswith("tactile-field")
    est = LearnedPressureEstimator.from_file(out)
    assert est.estimate_array(np.zeros((240, 320, 3), np.uint8)).shape == (24, 32)
    assert "wrote" in capsys.readouterr().out
    assert main(["train-pressure", "--out", str(out), "--objects", "0"]) == 1


@pytest.fixture(scope="module")
def ball_frames():
    """A real simulated ball-press session of 2 presses (frames and their honest metadata)."""
    from tactile_field_ros.sensors.calibration_data import BallPressConfig, ball_press_frames, session_metadata
    from tactile_field_ros.synth.gelsight_sim import GelSightConfig

    cfg, gel = BallPressConfig(presses=2, seed=0), GelSightConfig()
    frames = ball_press_frames(cfg, gel)
    return frames, session_metadata(cfg, frames, gel.p_max)


def _session_recording(path, ball_frames, **meta_changes):
    from tactile_field_ros.sensors.calibration_data import calibration_stream
    from tactile_field_ros_nodes.jobs.capture import record_stream

    frames, meta = ball_frames
    meta = meta_changes.pop("replace") if "replace" in meta_changes else {**meta, **meta_changes}
    record_stream(calibration_stream(frames), path, {METADATA_KEY: meta})
    return path


@pytest.mark.parametrize(("changes", "options", "problem"), [
    ({"replace": [1, 2]}, [], "metadata 'gelsight_calibration': expected a JSON object, got list"),
    ({"replace": "[" * 100_000 + "]" * 100_000}, [], "metadata 'gelsight_calibration': not valid JSON: nested too "
                                                     "deeply to parse"),
    ({"ball_radius_m": "abc"}, [], "key 'ball_radius_m': expected a positive number, got 'abc'"),
    ({"p_max_pa": -5.0}, [], "key 'p_max_pa': expected a positive number, got -5.0"),
    ({"reference_frames": 2.5}, [], "key 'reference_frames': expected a positive integer, got 2.5"),
    ({"press_forces_n": [1.0]}, [], "key 'press_forces_n': expected an object of stamp -> force, got list"),
    ({"press_forces_n": {"12x": 1.0}}, [], "expected integer stamps and finite forces >= 0, got '12x': 1.0"),
    ({}, ["--ball-radius=-0.004"], "--ball-radius: expected a positive number, got -0.004"),
    ({}, ["--reference-frames", "0"], "--reference-frames: expected a positive integer, got 0"),
])
def test_calibrate_refuses_bad_session_metadata_in_one_line(tmp_path, capsys, ball_frames, changes, options,
                                                            problem):
    rec = _session_recording(tmp_path / "session.mcap", ball_frames, **changes)
    out = tmp_path / "cal.safetensors"
    assert main(["calibrate-gelsight", str(rec), "--out", str(out), *options]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and problem in err[0] and "Traceback" not in err[0], err
    assert not out.exists()


@pytest.mark.parametrize(("options", "problem"), [
    (["--input-shrink", "0"], "--input-shrink: must divide both sides of the 320x240 image, got 0"),
    (["--input-shrink", "7"], "--input-shrink: must divide both sides of the 320x240 image, got 7"),
    (["--input-shrink", "20"], "--input-shrink 20: the 16x12 input is too small for the U-Net"),
    (["--steps", "0"], "--steps: must be a positive integer, got 0"),
    (["--batch-size", "0"], "--batch-size: must be a positive integer, got 0"),
    (["--threads", "-2"], "--threads: must be a positive integer, got -2"),
    (["--max-minutes", "-1"], "--max-minutes: must be > 0, got -1.0"),
    (["--frames-per-object", "0"], "--frames-per-object: expected an integer in [1, "),
])
def test_train_pressure_refuses_bad_options_before_simulating(tmp_path, capsys, options, problem):
    out = tmp_path / "unet.safetensors"
    assert main(["train-pressure", "--out", str(out), *options]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and problem in err[0], err  # one line: no progress bar ever started
    assert not list(tmp_path.iterdir())
