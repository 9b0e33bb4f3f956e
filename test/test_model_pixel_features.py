# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``pixel_features: true``: the decoder also reads the source image at the pixel each point projects to.

The projection must agree with the rays the renderer casts, the term must enter the decoder exactly where
the triplane term does, the grid path must equal point queries, and a model must never be queried without
(or with foreign) pixel features.
"""

from __future__ import annotations

import numpy as np
import pytest
import torch

from tactile_field_ros.model.camera import camera_feature, normalize_intrinsics, pixel_rays
from tactile_field_ros.model.checkpoint import load_checkpoint
from tactile_field_ros.model.config import get_config
from tactile_field_ros.model.dataset import write_dataset
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.pixel_features import PixelContext
from tactile_field_ros.model.predict import SourceCamera, predict_field
from tactile_field_ros.model.toy_data import MICRO_MODEL, look_at_c2w, toy_object_samples
from tactile_field_ros.model.training import train
from tactile_field_ros.model.triplane import decode_points
from tactile_field_ros.model.voxel_sampling import grid_points
from tactile_field_ros.types import ValidationError

MICRO = {**MICRO_MODEL, "network_frame": "object", "pixel_features": True}
K = np.array([[14.0, 0, 8], [0, 14.0, 8], [0, 0, 1]])


def _model(seed: int = 0) -> TactileLRM:
    torch.manual_seed(seed)
    model = TactileLRM(MICRO)
    for p in list(model.synthesizer.parameters()) + list(model.pixel_features.parameters()):
        torch.nn.init.normal_(p, std=0.3)
    return model.eval()


def _camera(eye=(1.5, -1.2, 0.9)) -> tuple[np.ndarray, torch.Tensor]:
    c2w = look_at_c2w(np.array(eye))
    return c2w, torch.from_numpy(camera_feature(c2w, normalize_intrinsics(K, 16, 16)))[None]


def _encode(model: TactileLRM, img: torch.Tensor, cam: torch.Tensor):
    """Planes, the pixel context and the image tokens of one (1, 3, H, W) image, as predict_field builds them."""
    with torch.no_grad():
        tokens = model.encode_image(img)
        planes = model.upsample(model.triplane_tokens(tokens, cam))
        return planes, model.pixel_context(img, tokens, cam), tokens


def test_the_option_is_validated_and_off_in_every_preset():
    assert not any(get_config(s).pixel_features for s in ("tiny", "small", "base", "large"))
    assert TactileLRM(MICRO_MODEL).pixel_features is None
    with pytest.raises(ValidationError, match="pixel_features: expected true or false"):
        get_config({**MICRO, "pixel_features": 1})


def test_a_point_reads_the_pixel_whose_ray_passes_through_it():
    model = _model()
    c2w, cam = _camera()
    maps = torch.randn(1, model.config.decoder_hidden, 16, 16)
    for p in model.pixel_features.depth_proj.parameters():
        torch.nn.init.zeros_(p)  # only the map's value is left
    ctx = PixelContext(maps, cam)
    k_norm = torch.from_numpy(normalize_intrinsics(K, 16, 16)).float()[None]
    o, d = pixel_rays(torch.from_numpy(c2w).float()[None], k_norm, 16, 0, 0, 16)
    rows, cols = [3, 8, 12, 0], [5, 8, 1, 15]
    for depth in (1.0, 2.4):
        idx = torch.tensor([r * 16 + c for r, c in zip(rows, cols)])
        pts = o[:, idx] + depth * d[:, idx]
        got = model.pixel_features(ctx, pts)[0]
        want = maps[0][:, rows, cols].T
        torch.testing.assert_close(got, want, rtol=1e-4, atol=1e-4)


def test_the_term_enters_before_the_first_relu_and_zero_is_the_triplane_decoder():
    model = _model()
    _, cam = _camera()
    img = torch.rand(1, 3, 16, 16)
    planes, pixels, tokens = _encode(model, img, cam)
    with torch.no_grad():
        pts = torch.rand(1, 50, 3) * 1.8 - 0.9
        extra = model.pixel_features(pixels, pts)
        raw, _ = decode_points(model.synthesizer.decoder, planes, pts, sigma_only=True, extra_hidden=extra)
        torch.testing.assert_close(model.tactile_field(planes, pts, pixels), model._activate(raw) / model.config.gamma)
        with_pixels = model.tactile_field(planes, pts, pixels)
        for m in (model.pixel_features.token_proj, model.pixel_features.rgb_conv, model.pixel_features.depth_proj):
            torch.nn.init.zeros_(m.weight)
            torch.nn.init.zeros_(m.bias)
        plain = TactileLRM({**MICRO, "pixel_features": False}).eval()
        plain.load_state_dict({k: v for k, v in model.state_dict().items() if not k.startswith("pixel_features.")})
        torch.testing.assert_close(model.tactile_field(planes, pts, model.pixel_context(img, tokens, cam)),
                                   plain.tactile_field(planes, pts))
    assert not torch.allclose(with_pixels, plain.tactile_field(planes, pts))  # the image term changed the field


def test_the_grid_equals_point_queries_and_prediction_uses_the_pixels():
    model = _model(1)
    c2w, cam = _camera((-0.8, 1.9, 1.1))
    img = torch.rand(3, 16, 16)
    shape = (6, 5, 4)  # unequal sides: an axis mix-up in the per-voxel path shows
    planes, pixels, _ = _encode(model, img[None], cam)
    with torch.no_grad():
        want = model.tactile_field(planes, torch.from_numpy(grid_points(shape))[None], pixels).reshape(shape)
        torch.testing.assert_close(model.tactile_field_grid(planes, shape, pixels), want, rtol=1e-4, atol=1e-6)
    field = predict_field(model, img, SourceCamera(c2w, K, 16, 16), grid_shape=shape)
    np.testing.assert_allclose(field, want.numpy(), rtol=1e-4, atol=1e-6)
    assert float(want.std()) > 1e-3  # a field that varies: an axis mix-up cannot hide in a constant
    other = predict_field(model, torch.rand(3, 16, 16), SourceCamera(c2w, K, 16, 16), grid_shape=shape)
    assert not np.allclose(other, field)  # another image, another field, through the pixels as well


def test_queries_without_or_with_foreign_pixels_are_refused():
    model = _model()
    _, cam = _camera()
    img = torch.rand(1, 3, 16, 16)
    planes, pixels, tokens = _encode(model, img, cam)
    pts = torch.zeros(1, 4, 3)
    with pytest.raises(ValueError, match="pass pixels"):
        model.tactile_field(planes, pts)
    with pytest.raises(ValueError, match="pass pixels"):
        model.tactile_field_grid(planes, (3, 3, 3))
    plain = TactileLRM(MICRO_MODEL)
    assert plain.pixel_context(img, tokens, cam) is None
    with pytest.raises(ValueError, match="without pixel_features"):
        plain.tactile_field(planes, pts, pixels)


def test_training_and_the_checkpoint_keep_the_pixel_features(tmp_path):
    write_dataset(tmp_path / "ds", toy_object_samples(3, views=3, image_size=16, grid=(10, 10, 10)), progress=False)
    cfg = {"dataset": str(tmp_path / "ds"), "out_dir": str(tmp_path / "run"), "model": MICRO, "max_steps": 3,
           "epochs": 1, "batch_size": 1, "patch_size": 8, "voxel_samples": 128, "freeze": [], "progress": False,
           "num_threads": 1, "name": "model", "seed": 0}
    torch.manual_seed(0)  # train() seeds with cfg seed before building the model: this is its initial state
    initial = TactileLRM(MICRO).pixel_features.state_dict()
    train(cfg)
    model, _ = load_checkpoint(tmp_path / "run" / "model")
    assert model.config.pixel_features
    trained = model.pixel_features.state_dict()
    assert set(trained) == set(initial)
    moved = [k for k in trained if not torch.equal(trained[k], initial[k])]
    assert "rgb_conv.weight" in moved and "token_proj.weight" in moved  # gradients reached the image terms
