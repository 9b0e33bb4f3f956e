# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Pixel-aligned image features for the triplane decoder (PixelNeRF-style; a model option, off in OpenLRM presets).

Why: the triplanes carry what the transformer wrote into them, and a small network trained on tens of objects
writes coarse planes. Every query point also has a place in the source image: project it with the source camera
and read the image there. This module gives the decoder's first hidden layer an additive term from the pixel a
point projects to: a linear map of the ViT patch token under it (bilinearly upsampled to the image), a 3x3
convolution of the RGB image itself, and a linear map of the point's depth relative to the object's centre (so
points in front of and behind the visible surface can differ). The triplane still decides what is occluded.

The term enters before the first ReLU, where the triplanes' term is already a sum (``triplane.decode_points``), so
a zero term is exactly the triplane-only decoder. Projection follows ``projection_bias.project_points``: the
16-d camera feature in the network frame, normalized intrinsics; points off the image read its border.
"""

from __future__ import annotations

from dataclasses import dataclass

import torch
import torch.nn.functional as F
from torch import nn

from tactile_field_ros.model.projection_bias import project_per_camera

#: Initial scale of the three maps' weights: the decoder starts close to the triplane-only one.
INIT_SCALE = 0.1


@dataclass
class PixelContext:
    """What a point needs to read its pixel: the per-pixel maps (N, hidden, H, W) and the 16-d cameras (N, 16)."""

    maps: torch.Tensor
    camera: torch.Tensor


class PixelAlignedFeatures(nn.Module):
    """Patch tokens + RGB -> per-pixel maps of the decoder's hidden width; points -> their pixel's term."""

    def __init__(self, encoder_dim: int, hidden: int) -> None:
        super().__init__()
        self.token_proj = nn.Linear(encoder_dim, hidden)
        self.rgb_conv = nn.Conv2d(3, hidden, kernel_size=3, padding=1)
        self.depth_proj = nn.Linear(1, hidden)
        for m in (self.token_proj, self.rgb_conv, self.depth_proj):
            nn.init.zeros_(m.bias)
            with torch.no_grad():
                m.weight.mul_(INIT_SCALE)

    def context(self, image: torch.Tensor, tokens: torch.Tensor, camera: torch.Tensor) -> PixelContext:
        """Maps from the image (N, 3, H, W) and the encoder's tokens (N, 1 + G*G, E) (CLS first, row-major)."""
        n, g2 = tokens.shape[0], tokens.shape[1] - 1
        g = round(g2 ** 0.5)
        if g * g != g2:
            raise ValueError(f"pixel_features: {g2} patch tokens are not a square grid")
        tok = self.token_proj(tokens[:, 1:]).transpose(1, 2).reshape(n, -1, g, g)
        maps = F.interpolate(tok, size=image.shape[-2:], mode="bilinear", align_corners=False)
        return PixelContext(maps + self.rgb_conv(image.to(maps.dtype)), camera)

    def forward(self, ctx: PixelContext, points: torch.Tensor) -> torch.Tensor:
        """The additive hidden term (N, M, hidden) of points (N, M, 3), each read in its own sample's camera."""
        cam = ctx.camera.to(points.dtype)
        uv, depth = project_per_camera(cam, points)
        grid = (2.0 * uv - 1.0)[:, None]  # (N, 1, M, 2), align_corners=False
        feats = F.grid_sample(ctx.maps, grid.to(ctx.maps.dtype), mode="bilinear", padding_mode="border",
                              align_corners=False)[:, :, 0].transpose(1, 2)
        centre_depth = cam[:, [3, 7, 11]].norm(dim=-1, keepdim=True)  # camera to the object's centre (origin)
        return feats + self.depth_proj((depth - centre_depth)[..., None].to(feats.dtype))
