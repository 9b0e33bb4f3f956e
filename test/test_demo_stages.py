# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The demo's stages: its recordings and GelSight calibration, and the shipped model's held-out report.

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


def test_demo_reports_the_shipped_models_held_out_figures(tmp_path: Path) -> None:
    """The line the demo prints carries the shipped report's own means, and says so when the report is absent."""
    import json

    from tactile_field_ros_nodes.field_predictor import DEFAULT_CHECKPOINT
    from tactile_field_ros_nodes.jobs.demo_inference import shipped_held_out_summary

    report = json.loads((DEFAULT_CHECKPOINT.parent / "evaluation" / "metrics.json").read_text())
    line = shipped_held_out_summary()
    assert f"{len(report['objects'])} held-out objects x {report['views_per_object']} views" in line
    for method in ("ours", "photometric_only"):
        assert f"{method} IoU {report[method]['mean']['iou']:.3f} / Chamfer {report[method]['mean']['chamfer']:.3f}" \
            in line
    assert "is missing" in shipped_held_out_summary(tmp_path / "tiny_tactile")
