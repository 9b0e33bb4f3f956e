# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The LRM-family network: shapes, sizes of the presets, camera conventions, renderer, exact grid queries."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from tactile_field_ros.model.camera import camera_feature, canonical_c2w, pixel_rays, source_normalization
from tactile_field_ros.model.config import PRESETS, ModelConfig, get_config
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.renderer import render_rays
from tactile_field_ros.model.toy_data import MICRO_MODEL, look_at_c2w
from tactile_field_ros.model.voxel_sampling import grid_points
from tactile_field_ros.types import ValidationError

MICRO = {**MICRO_MODEL, "image_size": 32}


def test_presets_reproduce_openlrm_v11_parameter_counts():
    # lrm.md: analytic counts that reproduce the released file sizes (fp32): 111.4M, 260.2M, 452.1M
    with torch.device("meta"):
        counts = {s: TactileLRM(s).num_parameters() / 1e6 for s in ("small", "base", "large")}
    assert counts["small"] == pytest.approx(111.4, abs=0.05)
    assert counts["base"] == pytest.approx(260.2, abs=0.05)
    assert counts["large"] == pytest.approx(452.1, abs=0.05)
    assert 1e6 <= TactileLRM("tiny").num_parameters() <= 3e6


def test_forward_shapes_and_gradients():
    torch.manual_seed(0)
    m = TactileLRM(MICRO)
    img, cam = torch.rand(2, 3, 32, 32), torch.randn(2, 16)
    planes = m.forward_planes(img, cam)
    assert planes.shape == (2, 3, 8, 8, 8)
    field = m.tactile_field(planes, torch.rand(2, 50, 3) * 2 - 1)
    assert field.shape == (2, 50) and bool((field >= 0).all())
    c2w = torch.from_numpy(look_at_c2w(np.array([0.0, -2.0, 0.5]))).float().expand(2, 4, 4)
    k = torch.tensor([[0.9, 0, 0.5], [0, 0.9, 0.5], [0, 0, 1.0]]).expand(2, 3, 3)
    out = m.render(planes, c2w, k, resolution=16, top=2, left=3, size=6)
    assert out["rgb"].shape == (2, 3, 6, 6) and out["opacity"].shape == (2, 6, 6)
    (out["rgb"].mean() + field.mean()).backward()
    assert m.upsampler.weight.grad is not None and m.encoder.model.patch_embed.proj.weight.grad is not None


def test_tactile_field_is_density_over_gamma():
    m = TactileLRM(MICRO)
    planes = torch.randn(1, 3, 8, 8, 8)
    pts = torch.rand(1, 20, 3) * 1.8 - 0.9
    sigma, _ = m.density_and_color(planes, pts)
    assert torch.allclose(m.tactile_field(planes, pts) * m.config.gamma, sigma, rtol=1e-5, atol=1e-6)
    outside = torch.tensor([[[1.5, 0.0, 0.0]]])
    assert float(m.tactile_field(planes, outside).detach()) == 0.0


def test_separable_grid_query_equals_pointwise():
    torch.manual_seed(1)
    m = TactileLRM(MICRO).eval()
    for p in m.synthesizer.parameters():
        torch.nn.init.normal_(p, std=0.5)
    planes = torch.randn(1, 3, 8, 8, 8)
    shape = (7, 5, 6)
    with torch.no_grad():
        pointwise = m.tactile_field(planes, torch.from_numpy(grid_points(shape))[None]).reshape(shape)
        grid = m.tactile_field_grid(planes, shape)
    assert pointwise.abs().max() > 1e-3  # a non-trivial field
    assert torch.allclose(grid, pointwise, atol=1e-6, rtol=1e-5)


def test_canonical_camera_is_openlrm_source_camera():
    # OpenLRM's inference source camera: OpenGL c2w [[1,0,0,0],[0,0,-1,-2],[0,1,0,0]], f = 0.75, c = 0.5
    k = np.array([[0.75, 0, 0.5], [0, 0.75, 0.5], [0, 0, 1]])
    feat = camera_feature(canonical_c2w(2.0), k)
    np.testing.assert_allclose(feat[:12], [1, 0, 0, 0, 0, 0, -1, -2, 0, 1, 0, 0], atol=1e-12)
    np.testing.assert_allclose(feat[12:], [0.75, 0.75, 0.5, 0.5])
    # the canonical camera sits on -y looking at the origin with z up (OpenCV axes)
    np.testing.assert_allclose(canonical_c2w(2.0), look_at_c2w(np.array([0.0, -2.0, 0.0])), atol=1e-12)


def test_source_normalization_maps_source_to_canonical_and_keeps_geometry():
    eye = np.array([1.3, 0.7, 1.1])
    c2w = look_at_c2w(eye)
    t = source_normalization(c2w)
    np.testing.assert_allclose(t @ c2w, canonical_c2w(np.linalg.norm(eye)), atol=1e-12)
    np.testing.assert_allclose(t[:3, :3] @ t[:3, :3].T, np.eye(3), atol=1e-12)  # rigid
    np.testing.assert_allclose(t[:3, 3], 0.0, atol=1e-12)  # the object centre stays at the origin


def test_renderer_empty_field_gives_background_and_opaque_ball_covers_centre():
    o = torch.tensor([[[0.0, -3.0, 0.0], [0.0, -3.0, 0.0], [0.0, -3.0, 2.5]]])
    d = torch.tensor([[[0.0, 1.0, 0.0], [0.0, 1.0, 0.0], [0.0, 1.0, 0.0]]])  # 3rd ray misses the box
    bg = torch.tensor([[0.2, 0.4, 0.6]])

    def empty(p):
        return torch.zeros(p.shape[:-1]), torch.zeros(*p.shape[:-1], 3)

    def ball(p):
        sigma = torch.where(p.norm(dim=-1) < 0.5, torch.full(p.shape[:-1], 200.0), torch.zeros(p.shape[:-1]))
        return sigma, torch.ones(*p.shape[:-1], 3) * torch.tensor([1.0, 0.0, 0.0])

    out = render_rays(empty, o, d, 32, bg, deterministic=True)
    assert torch.allclose(out["rgb"], bg.expand(3, 3)[None], atol=1e-6)
    out = render_rays(ball, o, d, 32, bg)
    assert float(out["opacity"][0, 0]) > 0.95 and float(out["opacity"][0, 2]) == 0.0
    assert torch.allclose(out["rgb"][0, 0], torch.tensor([1.0, 0.0, 0.0]), atol=0.05)


def test_importance_samples_concentrate_on_the_surface():
    # with 4 coarse + 28 fine samples, a thin shell is still hit: opacity close to the analytic value
    o, d = torch.tensor([[[0.0, -3.0, 0.0]]]), torch.tensor([[[0.0, 1.0, 0.0]]])

    def shell(p):
        r = p.norm(dim=-1)
        return torch.where((r > 0.4) & (r < 0.5), torch.full(r.shape, 30.0), torch.zeros(r.shape)), \
            torch.ones(*r.shape, 3)

    torch.manual_seed(0)
    full = render_rays(shell, o, d, 512, torch.ones(1, 3), deterministic=True)["opacity"]
    few = render_rays(shell, o, d, 32, torch.ones(1, 3), deterministic=True)["opacity"]
    expected = 1 - np.exp(-30 * 0.2)  # two 0.1 crossings
    assert float(full) == pytest.approx(expected, abs=0.02)
    assert float(few) == pytest.approx(expected, abs=0.1)


def test_pixel_rays_pass_through_the_principal_point():
    c2w = torch.from_numpy(look_at_c2w(np.array([0.0, -2.0, 0.0]))).float()[None]
    k = torch.tensor([[[1.0, 0, 0.5], [0, 1.0, 0.5], [0, 0, 1.0]]])
    o, d = pixel_rays(c2w, k, resolution=2, top=0, left=0, size=2)
    centre = d.mean(1)[0]
    assert torch.allclose(centre / centre.norm(), torch.tensor([0.0, 1.0, 0.0]), atol=1e-6)
    # pixel (0, 0) is up-left: x negative, z positive (image y down = world -z)
    assert float(d[0, 0, 0]) < 0 and float(d[0, 0, 2]) > 0


def test_pos_embed_interpolates_to_other_resolutions():
    cfg = get_config(MICRO).replace(encoder_pos_grid=6)
    m = TactileLRM(cfg)
    tokens = m.encode_image(torch.rand(1, 3, 32, 32))
    assert tokens.shape == (1, 1 + 16, 32)


def test_config_validation_names_the_field():
    with pytest.raises(ValidationError, match="transformer_heads"):
        ModelConfig(transformer_dim=30, transformer_heads=4)
    with pytest.raises(ValidationError, match="unknown keys"):
        get_config({"preset": "tiny", "transformer_width": 3})
    with pytest.raises(ValidationError, match="unknown preset"):
        get_config("huge")
    assert PRESETS["small"].to_dict() == ModelConfig.from_dict(PRESETS["small"].to_dict()).to_dict()


def test_projected_plane_decoding_equals_concatenated_features():
    from tactile_field_ros.model.triplane import decode_points, sample_triplane

    torch.manual_seed(2)
    m = TactileLRM(MICRO)
    for p in m.synthesizer.parameters():
        torch.nn.init.normal_(p, std=0.5)
    planes = torch.randn(2, 3, 8, 8, 8, requires_grad=True)
    pts = torch.rand(2, 300, 3) * 2.2 - 1.1  # some outside the box: zero padding in both
    raw_ref, rgb_ref = m.synthesizer.decoder(sample_triplane(planes, pts))
    raw, rgb = decode_points(m.synthesizer.decoder, planes, pts)
    assert torch.allclose(raw, raw_ref, atol=1e-5) and torch.allclose(rgb, rgb_ref, atol=1e-6)
    g_ref = torch.autograd.grad(raw_ref.sum() + rgb_ref.sum(), planes)[0]
    g = torch.autograd.grad(raw.sum() + rgb.sum(), planes)[0]
    assert torch.allclose(g, g_ref, atol=1e-4)
