# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Triplane sampling and the OSG-style MLP decoder (density + colour), as OpenLRM's synthesizer.

Planes are (N, 3, C, H, W) over the [-1, 1]^3 box; a point (x, y, z) reads plane 0 at (x, y), plane 1 at
(x, z) and plane 2 at (z, y) (EG3D with the axis fix of its issue #67) with bilinear ``grid_sample``
(zero padding, ``align_corners=False``). The three features are concatenated (3C) and decoded by
Linear/ReLU layers into raw sigma and rgb = sigmoid * 1.002 - 0.001 (MipNeRF clamp).
"""

from __future__ import annotations

from collections.abc import Callable

import torch
import torch.nn.functional as F
from torch import nn


def sample_triplane(planes: torch.Tensor, points: torch.Tensor) -> torch.Tensor:
    """Features (N, M, 3C) of points (N, M, 3) in [-1, 1]^3 from planes (N, 3, C, H, W)."""
    n, _, c, h, w = planes.shape
    x, y, z = points.unbind(-1)
    coords = torch.stack([torch.stack([x, y], -1), torch.stack([x, z], -1), torch.stack([z, y], -1)], dim=1)
    feats = F.grid_sample(planes.reshape(n * 3, c, h, w), coords.reshape(n * 3, 1, -1, 2).to(planes.dtype),
                          mode="bilinear", padding_mode="zeros", align_corners=False)
    # (N*3, C, 1, M) -> (N, M, 3C) with plane-major channel order as OpenLRM's concat
    return feats.reshape(n, 3, c, -1).permute(0, 3, 1, 2).reshape(n, -1, 3 * c)


class OSGDecoder(nn.Module):
    """``net.{0,2,4,...}``: Linear(3C -> H), ReLU, ..., Linear(H -> 4); biases start at 0."""

    def __init__(self, in_dim: int, hidden: int = 64, layers: int = 4) -> None:
        super().__init__()
        dims = [in_dim] + [hidden] * (layers - 1) + [4]
        mods: list[nn.Module] = []
        for i in range(layers):
            mods.append(nn.Linear(dims[i], dims[i + 1]))
            if i < layers - 1:
                mods.append(nn.ReLU())
        self.net = nn.Sequential(*mods)
        for m in self.net:
            if isinstance(m, nn.Linear):
                nn.init.zeros_(m.bias)

    def forward(self, feats: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        """Raw sigma (N, M) and rgb (N, M, 3) in [-0.001, 1.001]."""
        out = self.net(feats)
        return out[..., 0], torch.sigmoid(out[..., 1:]) * 1.002 - 0.001

    def raw_sigma(self, feats: torch.Tensor) -> torch.Tensor:
        """Only the density channel (skips the colour rows of the last layer: cheaper field queries)."""
        h = self.net[:-1](feats)
        last = self.net[-1]
        return F.linear(h, last.weight[:1], last.bias[:1])[..., 0]


def decode_points(decoder: OSGDecoder, planes: torch.Tensor, points: torch.Tensor, sigma_only: bool = False,
                  extra_hidden: torch.Tensor | None = None) -> tuple[torch.Tensor, torch.Tensor | None]:
    """Same result as ``decoder(sample_triplane(planes, points))``, computed in a cheaper order.

    The first decoder layer is linear and bilinear sampling is linear, so W0 [f_xy; f_xz; f_zy] equals the
    sum of the three planes first projected by their blocks of W0 and then sampled. That skips the
    (N, M, 3C) concatenation (a large copy in forward and backward) and the widest matmul.
    ``extra_hidden`` (N, M, hidden), if given, is added before the first ReLU (``pixel_features``).
    Returns raw sigma (N, M) and rgb (N, M, 3) (None when ``sigma_only``).
    """
    n, _, c, h, w = planes.shape
    first: nn.Linear = decoder.net[0]
    hid = first.out_features
    w_planes = first.weight.reshape(hid, 3, c).permute(1, 0, 2)  # (3, hid, C)
    proj = torch.einsum("npchw,pkc->npkhw", planes, w_planes.to(planes.dtype)).reshape(n * 3, hid, h, w)
    x, y, z = points.unbind(-1)
    coords = torch.stack([torch.stack([x, y], -1), torch.stack([x, z], -1), torch.stack([z, y], -1)], dim=1)
    feats = F.grid_sample(proj, coords.reshape(n * 3, 1, -1, 2).to(proj.dtype), mode="bilinear",
                          padding_mode="zeros", align_corners=False)
    hidden = feats.reshape(n, 3, hid, -1).sum(1).transpose(1, 2) + first.bias  # (N, M, hid)
    if extra_hidden is not None:
        hidden = hidden + extra_hidden
    z_ = decoder.net[1:-1](hidden)
    last: nn.Linear = decoder.net[-1]
    if sigma_only:
        return F.linear(z_, last.weight[:1], last.bias[:1])[..., 0], None
    out = last(z_)
    return out[..., 0], torch.sigmoid(out[..., 1:]) * 1.002 - 0.001


def raw_sigma_on_grid(decoder: OSGDecoder, planes: torch.Tensor, shape: tuple[int, int, int],
                      slab: int = 2, extra_hidden: Callable[[torch.Tensor], torch.Tensor] | None = None
                      ) -> torch.Tensor:
    """Raw sigma (D, H, W) on the regular grid of voxel centres over [-1, 1]^3, for one object (planes[0]).

    Exact and cheaper than sampling 10^6 points: the first decoder layer is linear and each plane depends on
    two axes only, so W0 [f_xy; f_xz; f_zy] = A[i, j] + B[i, k] + C[k, j]: three small 2-D samplings and a
    broadcast sum replace D*H*W trilinear reads and the widest matmul. ``extra_hidden`` maps a slab's voxel
    centres (1, slab*H*W, 3) to a term (1, slab*H*W, hidden) added before the first ReLU (``pixel_features``,
    which is not separable and so is read per voxel).
    """
    d, h, w = shape
    _, _, c, _, _ = planes.shape
    ax = [-1.0 + (torch.arange(n, device=planes.device, dtype=planes.dtype) + 0.5) * 2.0 / n for n in shape]
    first: nn.Linear = decoder.net[0]
    w_a, w_b, w_c = first.weight.split(c, dim=1)

    def plane_feats(plane: torch.Tensor, u: torch.Tensor, v: torch.Tensor) -> torch.Tensor:
        # sample plane at (u = width coord, v = height coord) on the u x v grid -> (len(u), len(v), C)
        gu, gv = torch.meshgrid(u, v, indexing="ij")
        grid = torch.stack([gu, gv], -1)[None]
        out = F.grid_sample(plane[None], grid, mode="bilinear", padding_mode="zeros", align_corners=False)
        return out[0].permute(1, 2, 0)

    a = plane_feats(planes[0, 0], ax[0], ax[1]) @ w_a.T + first.bias  # (D, H, hid)  plane (x, y)
    b = plane_feats(planes[0, 1], ax[0], ax[2]) @ w_b.T  # (D, W, hid)  plane (x, z)
    cc = plane_feats(planes[0, 2], ax[2], ax[1]) @ w_c.T  # (W, H, hid)  plane (z, y)
    cc = cc.permute(1, 0, 2)  # (H, W, hid)
    hidden = [m for m in decoder.net[1:-1] if isinstance(m, nn.Linear)]
    last = decoder.net[-1]
    out = torch.empty(d, h, w, device=planes.device, dtype=planes.dtype)
    for s in range(0, d, slab):  # small slabs stay in cache; in-place ReLUs avoid extra passes over memory
        z = a[s:s + slab, :, None] + b[s:s + slab, None]
        z += cc[None]
        if extra_hidden is not None:
            e = min(s + slab, d)
            pts = torch.stack(torch.meshgrid(ax[0][s:e], ax[1], ax[2], indexing="ij"), dim=-1).reshape(1, -1, 3)
            z += extra_hidden(pts).reshape(e - s, h, w, -1)
        z.relu_()
        for lin in hidden:
            z = F.linear(z, lin.weight, lin.bias).relu_()
        out[s:s + slab] = F.linear(z, last.weight[:1], last.bias[:1])[..., 0]
    return out


class Synthesizer(nn.Module):
    """Holds the decoder under ``synthesizer.decoder`` (OpenLRM name); the renderer itself has no weights."""

    def __init__(self, triplane_dim: int, hidden: int, layers: int) -> None:
        super().__init__()
        self.decoder = OSGDecoder(3 * triplane_dim, hidden, layers)
