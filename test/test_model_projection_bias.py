# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The camera-projection prior of the cross-attention: geometry against camera.py and triplane.py, and the knob."""

import numpy as np
import pytest
import torch

from tactile_field_ros.model.camera import camera_feature, canonical_c2w, pixel_rays
from tactile_field_ros.model.config import get_config
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.projection_bias import cross_attention_bias, project_points, triplane_cell_lines
from tactile_field_ros.model.triplane import sample_triplane
from tactile_field_ros.types import ValidationError

K_NORM = np.array([[0.96, 0.0, 0.52], [0.0, 1.28, 0.47], [0.0, 0.0, 1.0]])


def _camera(c2w: np.ndarray) -> torch.Tensor:
    return torch.from_numpy(camera_feature(c2w, K_NORM))[None].float()


@pytest.mark.parametrize("tilted", [False, True])
def test_points_on_a_pixel_ray_project_back_to_that_pixel(tilted):
    c2w = canonical_c2w(3.0)
    if tilted:  # any pose, not only the canonical one
        from scipy.spatial.transform import Rotation

        c2w = c2w.copy()
        c2w[:3, :3] = Rotation.from_euler("xyz", [0.3, -0.2, 0.5]).as_matrix() @ c2w[:3, :3]
        c2w[:3, 3] = [0.4, -2.8, 0.9]
    res = 12
    o, d = pixel_rays(torch.from_numpy(c2w)[None].float(), torch.from_numpy(K_NORM)[None].float(), res, 0, 0, res)
    for t in (1.5, 3.0):
        uv, depth = project_points(_camera(c2w), o[0] + t * d[0])
        v, u = torch.meshgrid(torch.arange(res, dtype=torch.float32), torch.arange(res, dtype=torch.float32),
                              indexing="ij")
        expected = torch.stack([(u.reshape(-1) + 0.5) / res, (v.reshape(-1) + 0.5) / res], dim=-1)
        assert torch.allclose(uv[0], expected, atol=1e-5)
        assert bool((depth > 0).all())


def test_cell_lines_follow_the_token_order_and_the_triplane_layout():
    r = 4
    lines = triplane_cell_lines(r, samples=5)
    assert lines.shape == (3 * r * r, 5, 3)
    for token in (0, 7, r * r + 5, 2 * r * r + 14):
        plane, cell = divmod(token, r * r)
        planes = torch.zeros(1, 3, 1, r, r)
        planes[0, plane, 0].view(-1)[cell] = 1.0  # the token's own cell, as TactileLRM.upsample lays tokens out
        feats = sample_triplane(planes, lines[token][None])  # (1, 5, 3): one channel per plane
        assert torch.allclose(feats[0, :, plane], torch.ones(5)), token  # the line runs through its own cell
        others = [p for p in range(3) if p != plane]
        assert float(feats[0, :, others].abs().max()) < 1.0


def test_bias_peaks_on_the_patch_a_cell_projects_to():
    cam = _camera(canonical_c2w(4.3))
    r, grid = 16, 8
    bias = cross_attention_bias(cam, r, grid, sigma=1.0)
    assert bias.shape == (1, 3 * r * r, 1 + grid * grid)
    assert torch.all(bias[..., 0] == 0)  # CLS: no prior
    assert float(bias.max()) <= 0.0 and bool(torch.isfinite(bias).all())
    # plane 1 (x, z) lies in the image plane of the canonical camera: its lines run along the depth axis y
    lines = triplane_cell_lines(r, 8)[r * r:2 * r * r]
    uv, _ = project_points(cam, lines[:, 4])  # a point on each line
    row, col = (uv[0, :, 1] * grid).floor().long(), (uv[0, :, 0] * grid).floor().long()
    own = bias[0, r * r:2 * r * r, 1:].gather(1, (row * grid + col)[:, None])[:, 0]
    assert float(own.min()) >= -0.25 - 1e-6  # the patch holding a projected point: centre within sqrt(0.5)
    best = bias[0, r * r:2 * r * r, 1:].argmax(-1)
    assert int((best // grid - row).abs().max()) <= 1 and int((best % grid - col).abs().max()) <= 1
    assert int((best == row * grid + col).sum()) > 0.5 * r * r  # mostly that very patch
    # a wider sigma spreads attention: the bias is less negative everywhere
    assert bool((cross_attention_bias(cam, r, grid, sigma=3.0) >= bias - 1e-6).all())
    with pytest.raises(ValueError, match="sigma"):
        cross_attention_bias(cam, r, grid, sigma=0.0)


def test_knob_is_off_by_default_keeps_the_parameter_layout_and_trains():
    assert get_config("tiny").cross_attn_projection_sigma == 0.0
    assert all(get_config(s).cross_attn_projection_sigma == 0.0 for s in ("small", "base", "large"))
    torch.manual_seed(0)
    cfg = get_config({"preset": "tiny", "encoder_layers": 1, "transformer_layers": 1, "triplane_low_res": 4,
                      "cross_attn_projection_sigma": 1.5})
    plain, prior = TactileLRM(cfg.replace(cross_attn_projection_sigma=0.0)), TactileLRM(cfg)
    assert [n for n, _ in plain.named_parameters()] == [n for n, _ in prior.named_parameters()]
    prior.load_state_dict(plain.state_dict())
    img = torch.rand(2, 3, 64, 64)
    cam = _camera(canonical_c2w(4.3)).repeat(2, 1)
    planes = prior.forward_planes(img, cam)
    assert not torch.allclose(planes, plain.forward_planes(img, cam))  # the prior changes what tokens read
    with torch.autocast("cpu", dtype=torch.bfloat16):  # mixed precision: the float bias meets bf16 attention
        assert bool(torch.isfinite(prior.forward_planes(img, cam).float()).all())
    planes.square().mean().backward()
    assert prior.pos_embed.grad is not None and float(prior.pos_embed.grad.abs().sum()) > 0
    for bad in (-1.0, float("inf"), True):
        with pytest.raises(ValidationError, match="cross_attn_projection_sigma"):
            cfg.replace(cross_attn_projection_sigma=bad)
