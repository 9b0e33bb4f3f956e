# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Classical GelSight estimator: accuracy on held-out simulated presses, zero at rest, clear errors."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.sensors.calibration import fit_calibration
from tactile_field_ros.sensors.calibration_data import BallPressConfig, ball_press_frames, split_session
from tactile_field_ros.sensors.classical import ClassicalPressureEstimator, pool_to_grid
from tactile_field_ros.sensors.metrics import pressure_scores
from tactile_field_ros.sensors.protocol import PressureEstimator
from tactile_field_ros.sensors.sim_data import simulated_pairs
from tactile_field_ros.synth.tactile import P_MAX
from tactile_field_ros.types import ImageFrame, PressureMap, ValidationError


@pytest.fixture(scope="module")
def estimator():
    cfg = BallPressConfig(presses=25, seed=0)
    refs, presses, forces = split_session(ball_press_frames(cfg))
    return ClassicalPressureEstimator(fit_calibration(refs, presses, cfg.ball_radius_m, P_MAX, forces))


@pytest.fixture(scope="module")
def held_out_objects():
    # objects and capture seeds far from anything used elsewhere; calibration saw only ball presses
    return simulated_pairs(objects=3, frames_per_object=66, seed=3003)


def test_held_out_objects(estimator, held_out_objects):
    pairs = held_out_objects
    pred = np.stack([estimator.estimate_array(img) for img in pairs.images])
    s = pressure_scores(pred, pairs.truth)
    # measured for these frames: MAE 0.054, r 0.85, contact IoU 0.50 (whole-pad contacts show no gradient)
    assert s.mae < 0.08
    assert s.pearson_r > 0.75
    assert s.contact_iou > 0.35
    frac = (pairs.truth > 0.01).mean(axis=(1, 2))
    partial = (frac > 0) & (frac < 0.9)  # contact edge in view
    sp = pressure_scores(pred[partial], pairs.truth[partial])
    assert sp.mae < 0.04 and sp.pearson_r > 0.9 and sp.contact_iou > 0.7  # measured 0.024, 0.97, 0.85


def test_held_out_ball_presses_are_accurate(estimator):
    frames = ball_press_frames(BallPressConfig(presses=10, seed=21, reference_frames=1))[1:]
    pred = np.stack([estimator.estimate_array(f.image) for f in frames])
    s = pressure_scores(pred, np.stack([f.truth for f in frames]))
    # measured: MAE 0.0007, r 0.999, IoU 0.87
    assert s.mae < 0.005 and s.pearson_r > 0.98 and s.contact_iou > 0.75


def test_no_contact_gives_zero_pressure(estimator):
    rest = ball_press_frames(BallPressConfig(presses=1, seed=99, reference_frames=6))[:6]
    for f in rest:
        assert estimator.estimate_array(f.image).max() < 0.01


def test_estimate_returns_pressure_map_and_handles_bgr(estimator, held_out_objects):
    img = held_out_objects.images[10]
    assert isinstance(estimator, PressureEstimator)
    out = estimator.estimate(ImageFrame(123, mini.SKIN_FRAME, "rgb8", img))
    assert isinstance(out, PressureMap) and out.stamp == 123 and out.frame_id == mini.SKIN_FRAME
    assert out.values.shape == (mini.GRID_ROWS, mini.GRID_COLS)
    assert float(out.values.min()) >= 0.0 and float(out.values.max()) <= 1.0
    bgr = estimator.estimate(ImageFrame(123, mini.SKIN_FRAME, "bgr8", np.ascontiguousarray(img[:, :, ::-1])))
    assert np.array_equal(bgr.values, out.values)


def test_bad_input_is_refused(estimator, tmp_path):
    with pytest.raises(ValidationError, match="must be 320x240"):
        estimator.estimate(ImageFrame(0, mini.SKIN_FRAME, "rgb8", np.zeros((480, 640, 3), np.uint8)))
    with pytest.raises(ValidationError, match="encoding"):
        estimator.estimate(ImageFrame(0, mini.SKIN_FRAME, "mono8", np.zeros((240, 320), np.uint8)))
    with pytest.raises(TypeError, match="ImageFrame"):
        estimator.estimate(np.zeros((240, 320, 3), np.uint8))
    with pytest.raises(FileNotFoundError, match="no such file"):
        ClassicalPressureEstimator.from_file(str(tmp_path / "none.safetensors"))
    with pytest.raises(TypeError, match="GelSightCalibration"):
        ClassicalPressureEstimator("calib.safetensors")


def test_rezero_and_pooling(estimator):
    rest = ball_press_frames(BallPressConfig(presses=1, seed=5, reference_frames=4))
    est = ClassicalPressureEstimator(estimator.calibration)
    est.rezero([f.image for f in rest[:4]])
    assert est.estimate_array(rest[0].image).max() < 0.01
    assert est.estimate_array(rest[4].image).max() > 0.05  # the press is still seen
    with pytest.raises(ValidationError):
        est.rezero([np.zeros((10, 10, 3), np.uint8)])
    assert np.allclose(pool_to_grid(np.ones((120, 160))), 1.0)
    with pytest.raises(ValueError, match="equal cells"):
        pool_to_grid(np.ones((100, 160)))
