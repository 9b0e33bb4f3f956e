# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A small U-Net in the spirit of FEATS: tactile image -> 24x32 normal-pressure map.

FEATS (Helmut, Dziarski et al. 2024) maps the Mini's raw 320x240 RGB image through a U-Net
(encoder channels 16..256) to force distributions on a 24x32 grid. This one is smaller, to train
in minutes on a CPU: the image is averaged down (to 80x60 by default, see ``learned.UNetConfig``), a
stride-2 stem halves it again, three
encoder levels (two 3x3 conv + BatchNorm + ReLU each) and a dilated bottleneck give a receptive
field of most of the pad (pressure inside a contact depends on its edges, as in Poisson
integration), the decoder climbs back to the stem's resolution with skip connections, and an area resample lands
on the 24x32 skin grid. One output channel: normalised normal pressure s (paper eq. 3).
"""

from __future__ import annotations

from collections.abc import Sequence

import torch
from torch import nn
from torch.nn import functional as F  # noqa: N812

from tactile_field_ros.sensors import gelsight_mini as mini


def _block(cin: int, cout: int, dilation: int = 1) -> nn.Sequential:
    return nn.Sequential(
        nn.Conv2d(cin, cout, 3, padding=dilation, dilation=dilation, bias=False), nn.BatchNorm2d(cout),
        nn.ReLU(inplace=True),
        nn.Conv2d(cout, cout, 3, padding=dilation, dilation=dilation, bias=False), nn.BatchNorm2d(cout),
        nn.ReLU(inplace=True))


class FeatsUNet(nn.Module):
    """(B, in_channels, H, W) normalised image -> (B, 1, rows, cols) pressure (unclipped)."""

    def __init__(self, channels: Sequence[int] = (16, 32, 64, 128), in_channels: int = 3,
                 output_size: tuple[int, int] = (mini.GRID_ROWS, mini.GRID_COLS)) -> None:
        super().__init__()
        if len(channels) != 4 or any(int(c) <= 0 for c in channels):
            raise ValueError(f"FeatsUNet.channels: expected 4 positive widths, got {list(channels)}")
        c1, c2, c3, c4 = (int(c) for c in channels)
        self.channels = (c1, c2, c3, c4)
        self.in_channels = int(in_channels)
        self.output_size = (int(output_size[0]), int(output_size[1]))
        self.stem = nn.Sequential(nn.Conv2d(in_channels, c1, 3, stride=2, padding=1, bias=False), nn.BatchNorm2d(c1),
                                  nn.ReLU(inplace=True))
        self.enc1 = _block(c1, c1)
        self.enc2 = _block(c1, c2)
        self.enc3 = _block(c2, c3)
        self.bottleneck = _block(c3, c4, dilation=2)
        self.up3 = nn.Conv2d(c4, c3, 1)
        self.dec3 = _block(2 * c3, c3)
        self.up2 = nn.Conv2d(c3, c2, 1)
        self.dec2 = _block(2 * c2, c2)
        self.up1 = nn.Conv2d(c2, c1, 1)
        self.dec1 = _block(2 * c1, c1)
        self.head = nn.Conv2d(c1, 1, 1)

    @staticmethod
    def _up(x: torch.Tensor, like: torch.Tensor, proj: nn.Module) -> torch.Tensor:
        return F.interpolate(proj(x), size=like.shape[-2:], mode="bilinear", align_corners=False)

    def forward(self, x: torch.Tensor) -> torch.Tensor:
        """Pressure map for a batch of normalised images."""
        if x.ndim != 4 or x.shape[1] != self.in_channels:
            raise ValueError(f"FeatsUNet: expected (B, {self.in_channels}, H, W), got {tuple(x.shape)}")
        s1 = self.enc1(self.stem(x))
        s2 = self.enc2(F.max_pool2d(s1, 2))
        s3 = self.enc3(F.max_pool2d(s2, 2))
        b = self.bottleneck(F.max_pool2d(s3, 2))
        d3 = self.dec3(torch.cat([self._up(b, s3, self.up3), s3], dim=1))
        d2 = self.dec2(torch.cat([self._up(d3, s2, self.up2), s2], dim=1))
        d1 = self.dec1(torch.cat([self._up(d2, s1, self.up1), s1], dim=1))
        return F.adaptive_avg_pool2d(self.head(d1), self.output_size)
