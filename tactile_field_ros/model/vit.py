# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""DINOv2-style ViT image encoder returning CLS + patch tokens (register tokens dropped), as OpenLRM v1.1.

Parameter names follow Meta's DINOv2 code (``blocks.i.attn.qkv``, ``ls1.gamma``, ``register_tokens`` ...)
so that OpenLRM's ``encoder.model.*`` weights load without renaming. The image is fed in [0, 1] without
mean/std normalization, as OpenLRM's wrapper does.
"""

from __future__ import annotations

import torch
import torch.nn.functional as F
from torch import nn


class LayerScale(nn.Module):
    """Per-channel residual scale (DINOv2 ``ls1``/``ls2``)."""

    def __init__(self, dim: int, init: float) -> None:
        super().__init__()
        self.gamma = nn.Parameter(torch.full((dim,), float(init)))

    def forward(self, x: torch.Tensor) -> torch.Tensor:  # noqa: D102
        return x * self.gamma


class ViTAttention(nn.Module):
    """Multi-head self-attention with a packed ``qkv`` projection (with bias), as DINOv2."""

    def __init__(self, dim: int, heads: int) -> None:
        super().__init__()
        self.heads = heads
        self.qkv = nn.Linear(dim, 3 * dim)
        self.proj = nn.Linear(dim, dim)

    def forward(self, x: torch.Tensor) -> torch.Tensor:  # noqa: D102
        n, t, d = x.shape
        qkv = self.qkv(x).reshape(n, t, 3, self.heads, d // self.heads).permute(2, 0, 3, 1, 4)
        out = F.scaled_dot_product_attention(qkv[0], qkv[1], qkv[2])
        return self.proj(out.transpose(1, 2).reshape(n, t, d))


class ViTMlp(nn.Module):
    """fc1 -> GELU -> fc2 (DINOv2 ``mlp``)."""

    def __init__(self, dim: int, hidden: int) -> None:
        super().__init__()
        self.fc1 = nn.Linear(dim, hidden)
        self.fc2 = nn.Linear(hidden, dim)

    def forward(self, x: torch.Tensor) -> torch.Tensor:  # noqa: D102
        return self.fc2(F.gelu(self.fc1(x)))


class ViTBlock(nn.Module):
    """Pre-norm transformer block with LayerScale."""

    def __init__(self, dim: int, heads: int, ls_init: float) -> None:
        super().__init__()
        self.norm1 = nn.LayerNorm(dim, eps=1e-6)
        self.attn = ViTAttention(dim, heads)
        self.ls1 = LayerScale(dim, ls_init)
        self.norm2 = nn.LayerNorm(dim, eps=1e-6)
        self.mlp = ViTMlp(dim, 4 * dim)
        self.ls2 = LayerScale(dim, ls_init)

    def forward(self, x: torch.Tensor) -> torch.Tensor:  # noqa: D102
        x = x + self.ls1(self.attn(self.norm1(x)))
        return x + self.ls2(self.mlp(self.norm2(x)))


class PatchEmbed(nn.Module):
    """Non-overlapping patch projection (``patch_embed.proj``)."""

    def __init__(self, patch: int, dim: int) -> None:
        super().__init__()
        self.proj = nn.Conv2d(3, dim, kernel_size=patch, stride=patch)

    def forward(self, x: torch.Tensor) -> torch.Tensor:  # noqa: D102
        return self.proj(x).flatten(2).transpose(1, 2)


class DinoViT(nn.Module):
    """The ViT itself (OpenLRM's ``encoder.model``)."""

    def __init__(self, *, patch: int, dim: int, layers: int, heads: int, registers: int, pos_grid: int,
                 ls_init: float) -> None:
        super().__init__()
        self.patch = patch
        self.pos_grid = pos_grid
        self.patch_embed = PatchEmbed(patch, dim)
        self.cls_token = nn.Parameter(torch.zeros(1, 1, dim))
        self.pos_embed = nn.Parameter(torch.zeros(1, 1 + pos_grid * pos_grid, dim))
        self.register_tokens = nn.Parameter(torch.zeros(1, registers, dim)) if registers else None
        self.blocks = nn.ModuleList(ViTBlock(dim, heads, ls_init) for _ in range(layers))
        self.norm = nn.LayerNorm(dim, eps=1e-6)
        nn.init.trunc_normal_(self.pos_embed, std=0.02)
        nn.init.normal_(self.cls_token, std=1e-6)
        if self.register_tokens is not None:
            nn.init.normal_(self.register_tokens, std=1e-6)

    def interpolated_pos_embed(self, grid_h: int, grid_w: int) -> torch.Tensor:
        """pos_embed for a grid_h x grid_w patch grid: bicubic resize of the stored grid as DINOv2 does."""
        if grid_h == grid_w == self.pos_grid:
            return self.pos_embed
        cls_pos, patch_pos = self.pos_embed[:, :1], self.pos_embed[:, 1:]
        dim = patch_pos.shape[-1]
        grid = patch_pos.reshape(1, self.pos_grid, self.pos_grid, dim).permute(0, 3, 1, 2)
        # DINOv2: scale factor with interpolate_offset 0.1 (kept for numerical parity with its checkpoints)
        scale = ((grid_h + 0.1) / self.pos_grid, (grid_w + 0.1) / self.pos_grid)
        grid = F.interpolate(grid.float(), scale_factor=scale, mode="bicubic", antialias=False)
        grid = grid[..., :grid_h, :grid_w].to(patch_pos.dtype)
        return torch.cat([cls_pos, grid.permute(0, 2, 3, 1).reshape(1, grid_h * grid_w, dim)], dim=1)

    def forward(self, image: torch.Tensor) -> torch.Tensor:
        """(N, 3, H, W) in [0, 1] -> (N, 1 + patches, E): normalized CLS + patch tokens."""
        n, _, h, w = image.shape
        if h % self.patch or w % self.patch:
            raise ValueError(f"image: size {h}x{w} is not a multiple of the patch size {self.patch}")
        x = self.patch_embed(image)
        x = torch.cat([self.cls_token.expand(n, -1, -1), x], dim=1)
        x = x + self.interpolated_pos_embed(h // self.patch, w // self.patch)
        regs = 0
        if self.register_tokens is not None:
            regs = self.register_tokens.shape[1]
            x = torch.cat([x[:, :1], self.register_tokens.expand(n, -1, -1), x[:, 1:]], dim=1)
        for block in self.blocks:
            x = block(x)
        x = self.norm(x)
        return torch.cat([x[:, :1], x[:, 1 + regs:]], dim=1)


class ImageEncoder(nn.Module):
    """Wrapper named like OpenLRM's ``Dinov2Wrapper`` (so weights live under ``encoder.model.*``)."""

    def __init__(self, *, image_size: int, patch: int, dim: int, layers: int, heads: int, registers: int = 0,
                 pos_grid: int = 0, ls_init: float = 1.0) -> None:
        super().__init__()
        self.image_size = image_size
        self.model = DinoViT(patch=patch, dim=dim, layers=layers, heads=heads, registers=registers,
                             pos_grid=pos_grid or image_size // patch, ls_init=ls_init)

    @property
    def num_tokens(self) -> int:
        """Tokens per image at the configured input size (CLS + patches)."""
        return 1 + (self.image_size // self.model.patch) ** 2

    def forward(self, image: torch.Tensor) -> torch.Tensor:
        """Resize to the configured input size if needed, then encode."""
        if image.shape[-1] != self.image_size or image.shape[-2] != self.image_size:
            image = F.interpolate(image, size=(self.image_size, self.image_size), mode="bilinear",
                                  align_corners=False, antialias=True)
        return self.model(image)


