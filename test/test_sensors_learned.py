# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""FEATS-style U-Net: shapes, a short training run that learns, safetensors round trip, bad files."""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.sensors.calibration_data import BallPressConfig, ball_press_frames
from tactile_field_ros.sensors.learned import (
    LearnedPressureEstimator,
    TrainSettings,
    UNetConfig,
    config_path,
    load_model,
    network_input,
    save_model,
    train_unet,
)
from tactile_field_ros.sensors.unet import FeatsUNet
from tactile_field_ros.types import ImageFrame, PressureMap, ValidationError

TINY = (4, 8, 8, 8)


@pytest.fixture(scope="module")
def frames():
    fr = ball_press_frames(BallPressConfig(presses=24, seed=3, reference_frames=4))
    return np.stack([f.image for f in fr]), np.stack([f.truth for f in fr])


@pytest.mark.parametrize("shrink", [2, 4])
def test_forward_shapes(shrink):
    cfg = UNetConfig(TINY, shrink)
    x = network_input(np.zeros((2, mini.IMAGE_HEIGHT, mini.IMAGE_WIDTH, 3), np.uint8), cfg)
    assert x.shape == (2, 3, mini.IMAGE_HEIGHT // shrink, mini.IMAGE_WIDTH // shrink)
    out = FeatsUNet(TINY)(x)
    assert out.shape == (2, 1, mini.GRID_ROWS, mini.GRID_COLS)
    with pytest.raises(ValueError, match="expected"):
        FeatsUNet(TINY)(torch.zeros(2, 1, 60, 80))
    with pytest.raises(ValueError, match="4 positive widths"):
        FeatsUNet((4, 8))


def test_training_reduces_loss_and_round_trips(frames, tmp_path):
    images, truth = frames
    model, cfg, losses = train_unet(images, truth, TrainSettings(steps=40, batch_size=8, lr=5e-3, channels=TINY))
    assert len(losses) == 40
    assert np.mean(losses[-5:]) < 0.5 * np.mean(losses[:5])
    assert cfg.training["steps_run"] == 40 and cfg.training["frames"] == images.shape[0]
    path = save_model(model, cfg, tmp_path / "unet.safetensors")
    assert config_path(path).is_file()
    est = LearnedPressureEstimator.from_file(path)
    a = LearnedPressureEstimator(model, cfg).estimate_batch(images[:4])
    b = est.estimate_batch(images[:4])
    assert np.array_equal(a, b)
    assert a.shape == (4, mini.GRID_ROWS, mini.GRID_COLS) and a.min() >= 0.0 and a.max() <= 1.0
    out = est.estimate(ImageFrame(7, mini.SKIN_FRAME, "rgb8", images[5]))
    assert isinstance(out, PressureMap) and out.stamp == 7
    assert np.allclose(out.values, est.estimate_array(images[5]))


def test_bad_files_and_input(frames, tmp_path):
    images, truth = frames
    with pytest.raises(FileNotFoundError, match="train-pressure"):
        LearnedPressureEstimator.from_file(tmp_path / "none.safetensors")
    model = FeatsUNet(TINY)
    path = save_model(model, UNetConfig(TINY), tmp_path / "m.safetensors")
    cfg = json.loads(config_path(path).read_text())
    config_path(path).write_text(json.dumps({**cfg, "arch": "resnet"}))
    with pytest.raises(ValidationError, match="arch"):
        load_model(path)
    config_path(path).write_text(json.dumps({**cfg, "channels": [8, 8, 8, 8]}))
    with pytest.raises(ValidationError, match="do not fit"):
        load_model(path)
    config_path(path).unlink()
    with pytest.raises(FileNotFoundError, match="config"):
        load_model(path)
    with pytest.raises(ValueError, match="suffix"):
        save_model(model, UNetConfig(TINY), tmp_path / "m.pt")
    with pytest.raises(ValidationError, match="uint8"):
        train_unet(images.astype(np.float32), truth, TrainSettings(steps=1, channels=TINY))
    with pytest.raises(ValidationError, match="truth"):
        train_unet(images, truth[:, :10], TrainSettings(steps=1, channels=TINY))
    est = LearnedPressureEstimator(model, UNetConfig(TINY))
    with pytest.raises(ValidationError, match="320x240"):
        est.estimate(ImageFrame(0, mini.SKIN_FRAME, "rgb8", np.zeros((10, 10, 3), np.uint8)))
