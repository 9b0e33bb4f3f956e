# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The demo's capture stage: recordings of each kind and a GelSight calibration made by the library calls.

The demo calibrates through ``jobs.calibrate_gelsight`` (the functions ``tactile-field calibrate-gelsight``
calls), not through the CLI; the calibration it writes must load and serve the classical estimator.
"""

from __future__ import annotations

import json
from pathlib import Path

from tactile_field_ros.sensors.classical import ClassicalPressureEstimator
from tactile_field_ros.synth.tactile import GEL_STIFFNESS
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_nodes.jobs.demo import KINDS, DemoSettings, captures


def test_captures_stage_records_each_kind_and_calibrates(tmp_path: Path) -> None:
    settings = DemoSettings(views=2, gelsight_frames=60, image_size=(64, 48))
    recordings, calibration = captures(tmp_path, settings)
    assert [p.stem.split("-")[0] for p in recordings] == list(KINDS)
    for path in recordings:
        topics = {t.name for t in open_recording(path).topics()}
        assert {"/camera/color/image_raw", "/gelsight/image_raw", "/mocap/gelsight/pose"} <= topics, topics
    report = json.loads((tmp_path / "calibration_report.json").read_text())
    # every simulated ball press found, and the gel modulus recovered within 5 % of the simulator's
    assert report["circles_found"] == report["press_frames"] == 40, report
    assert abs(report["winkler_modulus_pa_per_m"] / GEL_STIFFNESS - 1) < 0.05, report
    ClassicalPressureEstimator.from_file(str(calibration))  # loads: a complete calibration file
