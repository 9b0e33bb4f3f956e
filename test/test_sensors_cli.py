# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field calibrate-gelsight`` and ``train-pressure`` through the real CLI, MCAP and files."""

from __future__ import annotations

import json

import numpy as np

from nodes.cli import main
from nodes.cli._gelsight_io import read_frames, recording_metadata
from tactile_field_ros.sensors.calibration import GelSightCalibration
from tactile_field_ros.sensors.calibration_data import METADATA_KEY
from tactile_field_ros.sensors.classical import ClassicalPressureEstimator
from tactile_field_ros.sensors.learned import LearnedPressureEstimator, config_path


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
