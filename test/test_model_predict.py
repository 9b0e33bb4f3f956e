# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""predict_field: grid convention, frames (object vs network), input forms, checkpoint round trip."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from tactile_field_ros.model.camera import source_normalization
from tactile_field_ros.model.checkpoint import load_checkpoint, save_checkpoint
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.predict import PredictTimings, SourceCamera, default_camera_feature, predict_field
from tactile_field_ros.model.toy_data import MICRO_MODEL, look_at_c2w
from tactile_field_ros.model.voxel_sampling import grid_points
from tactile_field_ros.types import ValidationError

MICRO = MICRO_MODEL


@pytest.fixture(scope="module")
def model():
    torch.manual_seed(0)
    m = TactileLRM(MICRO)
    for p in m.synthesizer.parameters():
        torch.nn.init.normal_(p, std=0.3)
    return m.eval()


def test_network_frame_grid_matches_pointwise_queries(model):
    img = np.random.default_rng(0).integers(0, 256, (16, 16, 3), dtype=np.uint8)
    t = PredictTimings()
    field = predict_field(model, img, None, grid_shape=(9, 7, 5), timings=t)
    assert field.shape == (9, 7, 5) and field.dtype == np.float32
    assert t.encoder_s > 0 and t.transformer_s > 0 and t.field_s > 0
    with torch.no_grad():
        x = torch.from_numpy(img).permute(2, 0, 1).float()[None] / 255
        planes = model.forward_planes(x, torch.from_numpy(default_camera_feature())[None])
        # field[i, j, k] at x_i = -1 + (i + 0.5) * 2 / D etc.
        p = torch.tensor([[[-1 + 3.5 * 2 / 9, -1 + 1.5 * 2 / 7, -1 + 4.5 * 2 / 5]]])
        assert float(model.tactile_field(planes, p)) == pytest.approx(float(field[3, 1, 4]), rel=1e-5, abs=1e-7)
    # chunked pointwise path (object frame) with the identity transform agrees too
    assert np.allclose(predict_field(model, x[0], default_camera_feature(), (9, 7, 5)), field, atol=1e-7)


def test_object_frame_grid_uses_the_source_normalization(model):
    img = torch.rand(3, 16, 16)
    c2w = look_at_c2w(np.array([1.5, -1.2, 0.9]))
    k = np.array([[14.0, 0, 8], [0, 14.0, 8], [0, 0, 1]])
    cam = SourceCamera(c2w, k, 16, 16)
    field = predict_field(model, img, cam, grid_shape=(6, 6, 6))
    feat, t = cam.network_inputs()
    np.testing.assert_allclose(t, source_normalization(c2w))
    pts = grid_points((6, 6, 6)) @ t[:3, :3].T.astype(np.float32) + t[:3, 3].astype(np.float32)
    with torch.no_grad():
        planes = model.forward_planes(img[None], torch.from_numpy(feat)[None])
        want = model.tactile_field(planes, torch.from_numpy(pts)[None]).reshape(6, 6, 6).numpy()
    np.testing.assert_allclose(field, want, rtol=1e-5, atol=1e-7)
    # the resampling shortcut is close to the exact field (smooth network, fine grid)
    fine = (40, 40, 40)
    exact = predict_field(model, img, cam, grid_shape=fine)
    approx = predict_field(model, img, cam, grid_shape=fine, exact=False)
    inner = np.linalg.norm(grid_points(fine), axis=-1).reshape(fine) < 0.9  # away from the box edge
    assert np.abs(approx - exact)[inner].mean() < 0.05 * np.abs(exact[inner]).mean()


def test_bad_inputs_are_refused(model):
    with pytest.raises(ValidationError, match="image"):
        predict_field(model, np.zeros((16, 16)), None, (4, 4, 4))
    with pytest.raises(ValidationError, match="camera"):
        predict_field(model, np.zeros((16, 16, 3)), np.zeros(12), (4, 4, 4))
    with pytest.raises(ValidationError, match="grid_shape"):
        predict_field(model, np.zeros((16, 16, 3)), None, (4, 0, 4))


def test_checkpoint_round_trip_predicts_the_same(model, tmp_path):
    path = save_checkpoint(tmp_path / "m", model)
    loaded, meta = load_checkpoint(path)
    assert meta["model"]["name"] == "tiny"
    img = np.full((16, 16, 3), 128, np.uint8)
    np.testing.assert_array_equal(predict_field(loaded, img, None, (5, 5, 5)),
                                  predict_field(model, img, None, (5, 5, 5)))
    with pytest.raises(ValidationError, match="missing"):
        load_checkpoint(tmp_path / "nothing")
