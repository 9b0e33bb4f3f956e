# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The estimator error model and the cheap ground-truth route, against the full route on one tiny capture."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tactile_field_ros.model.losses import CONTACT_EPS
from tactile_field_ros.sensors.estimator_error import (
    DEFAULT_MODEL_PATH,
    fit_error_model,
    load_error_model,
    model_from_json,
    press_rng,
)
from tactile_field_ros.synth.capture import CaptureConfig, capture_events, plan_capture
from tactile_field_ros.synth.objects import make_object
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.jobs.calibrate_gelsight import calibrate_from_recording, record_synthetic_ball_session
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.jobs.cheap_truth import cheap_truth_field, press_truth
from tactile_field_ros_nodes.jobs.fuse import fuse_recording

GRID = 32


@pytest.fixture(scope="module")
def plan():
    """Sixteen presses on a palm, one tiny view (the routes never look at the camera)."""
    cfg = CaptureConfig(seed=3, views=1, image_width=32, image_height=24, gelsight_frames=22 * 16)
    return plan_capture(make_object("plant", 200, "palm"), cfg)


@pytest.fixture(scope="module")
def model():
    return load_error_model()


def test_shipped_model_loads_and_round_trips(model, tmp_path):
    assert model.measured_on["estimator"] == "classical"
    assert len(model.measured_on["objects"]) >= 3
    again = load_error_model(model.save(tmp_path / "m.json"))
    assert again.to_json() == model.to_json()
    # the measured behaviour the fused field depends on is there: flat frames come out blank, others do not
    assert model.p_blank[-1].max() > 0.5 and model.p_blank[0, 0] < 0.1


def test_sampling_is_seeded_and_shaped(model, plan):
    truth = press_truth(plan, 0)
    a = model.sample_press(truth, press_rng(7, 0))
    b = model.sample_press(truth, press_rng(7, 0))
    c = model.sample_press(truth, press_rng(8, 0))
    assert a.shape == truth.shape and a.dtype == np.float32
    assert np.array_equal(a, b)
    assert not np.array_equal(a, c)
    assert a.min() >= 0.0 and a.max() <= 1.0
    median = model.sample_press(truth, None)  # conditional medians: no draws at all
    assert np.array_equal(median, model.sample_press(truth, None))
    assert not np.array_equal(median, a)


def test_fit_recovers_a_known_gain():
    """Estimates that are exactly 0.5 x truth on sloped contacts: the fitted gain is 0.5, nothing is blank."""
    rng = np.random.default_rng(0)
    yy, xx = np.mgrid[0:24, 0:32]
    presses = []
    for _ in range(30):
        cy, cx = rng.uniform(6, 18), rng.uniform(8, 24)
        frames = np.stack([np.clip(a * (1 - np.hypot(yy - cy, xx - cx) / 6.0), 0, 1) for a in np.linspace(.2, 1, 22)])
        presses.append((frames, 0.5 * frames))
    fitted = fit_error_model(presses)
    assert np.allclose(np.median(fitted.gains, axis=-1), 0.5, atol=1e-6)
    assert fitted.summary["blank_frames_total"] == 0


def test_cheap_route_close_to_full_route(tmp_path, plan, model):
    cal = tmp_path / "cal.safetensors"
    ball, _ = record_synthetic_ball_session(tmp_path / "ball.mcap", presses=12)
    calibrate_from_recording(ball, cal)
    rec = tmp_path / "capture.mcap"
    record_stream(capture_events(plan), rec, plan.metadata())
    full = fuse_recording(rec, calibration=str(cal), grid_size=GRID, progress=False).field.grid.values
    cheap = cheap_truth_field(plan, model=model, seed=3, grid_size=GRID)
    s = cheap.field.grid.values
    assert s.shape == full.shape == (GRID,) * 3
    assert cheap.fusion.frames_fused > 0
    touched = (s > CONTACT_EPS) | (full > CONTACT_EPS)
    mae = float(np.abs(s[touched] - full[touched]).mean())
    a, b = s > 0.05, full > 0.05
    iou = (a & b).sum() / max((a | b).sum(), 1)
    assert touched.sum() > 20
    # measured 0.87 and 0.067 here; a broken gain, blank or false-positive model moves either past its bound
    assert iou > 0.6, f"IoU(0.05) {iou:.3f}"
    assert mae < 0.12, f"touched MAE {mae:.3f}"
    # same seed, same field
    again = cheap_truth_field(plan, model=model, seed=3, grid_size=GRID).field.grid.values
    assert np.array_equal(again, s)


def _shipped_json() -> dict:
    return json.loads(DEFAULT_MODEL_PATH.read_text())


@pytest.mark.parametrize("damage, needle", [
    (lambda m: m.update(format="other/1"), "format"),
    (lambda m: m["residual"]["quantiles"][0].__setitem__(3, float("nan")), "residual.quantiles"),
    (lambda m: m.update(p_blank=[[0.5]]), "p_blank"),
    (lambda m: m.update(temporal_rho=1.5), "temporal_rho"),
    (lambda m: m["untouched"].pop(), "untouched"),
    (lambda m: m.update(gains="high"), "gains"),
])
def test_damaged_model_is_refused(damage, needle):
    obj = _shipped_json()
    damage(obj)
    with pytest.raises(ValidationError, match=needle):
        model_from_json(obj)


def test_bad_model_files_are_refused(tmp_path):
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(ValidationError, match="not JSON"):
        load_error_model(bad)
    with pytest.raises(ValidationError, match="cannot be read"):
        load_error_model(tmp_path / "missing.json")
    bad.write_text("[1, 2]")
    with pytest.raises(ValidationError, match="expected a JSON object"):
        load_error_model(bad)


def test_bad_inputs_are_refused(model, plan):
    truth = press_truth(plan, 0).astype(np.float64)
    nan = truth.copy()
    nan[2, 3, 4] = np.nan
    with pytest.raises(ValidationError, match="non-finite"):
        model.sample_press(nan, press_rng(0, 0))
    with pytest.raises(ValidationError, match="expected"):
        model.sample_press(truth[:, :12], press_rng(0, 0))
    with pytest.raises(ValidationError, match=r"\[0, 1\]"):
        model.sample_press(truth + 2.0, press_rng(0, 0))
    with pytest.raises(ValidationError, match="plan"):
        cheap_truth_field("capture.mcap")
    with pytest.raises(ValidationError, match="seed"):
        cheap_truth_field(plan, seed=-1)
    with pytest.raises(ValidationError, match="differ"):
        fit_error_model([(truth, truth[:5])])
