# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Triplane transformer: blocks that modulate their layer norms with the camera (OpenLRM ``cond_mod``).

Each block: x += CrossAttn(ModLN1(x, c), img); x += SelfAttn(ModLN2(x, c)); x += MLP(ModLN3(x, c)),
then a final LayerNorm. Attention is ``nn.MultiheadAttention(bias=False)``, so torch itself names the
cross-attention weights packed (``in_proj_weight``) when the image width equals the transformer width and
unpacked (``q/k/v_proj_weight``) otherwise, exactly as the OpenLRM checkpoints are laid out.
"""

from __future__ import annotations

import torch
from torch import nn


class ModLN(nn.Module):
    """adaLN: LN(x) * (1 + scale) + shift with [shift, scale] = Linear(SiLU(c)) (names ``norm``, ``mlp.1``)."""

    def __init__(self, dim: int, cond_dim: int) -> None:
        super().__init__()
        self.norm = nn.LayerNorm(dim, eps=1e-6)
        self.mlp = nn.Sequential(nn.SiLU(), nn.Linear(cond_dim, 2 * dim))

    def forward(self, x: torch.Tensor, cond: torch.Tensor) -> torch.Tensor:  # noqa: D102
        shift, scale = self.mlp(cond).chunk(2, dim=-1)
        return self.norm(x) * (1 + scale[:, None]) + shift[:, None]


class ConditionModulationBlock(nn.Module):
    """Cross-attention to image tokens, self-attention among triplane tokens, MLP; each behind a ModLN."""

    def __init__(self, dim: int, heads: int, image_dim: int, cond_dim: int) -> None:
        super().__init__()
        self.norm1 = ModLN(dim, cond_dim)
        self.cross_attn = nn.MultiheadAttention(dim, heads, kdim=image_dim, vdim=image_dim, batch_first=True,
                                                bias=False)
        self.norm2 = ModLN(dim, cond_dim)
        self.self_attn = nn.MultiheadAttention(dim, heads, batch_first=True, bias=False)
        self.norm3 = ModLN(dim, cond_dim)
        self.mlp = nn.Sequential(nn.Linear(dim, 4 * dim), nn.GELU(), nn.Dropout(0.0), nn.Linear(4 * dim, dim),
                                 nn.Dropout(0.0))

    def forward(self, x: torch.Tensor, image_tokens: torch.Tensor, cond: torch.Tensor,
                cross_bias: torch.Tensor | None = None) -> torch.Tensor:
        """``cross_bias`` (N * heads, L, S): optional additive cross-attention logits (``projection_bias.py``)."""
        h = self.norm1(x, cond)
        x = x + self.cross_attn(h, image_tokens, image_tokens, attn_mask=cross_bias, need_weights=False)[0]
        h = self.norm2(x, cond)
        x = x + self.self_attn(h, h, h, need_weights=False)[0]
        return x + self.mlp(self.norm3(x, cond))


class TriplaneTransformer(nn.Module):
    """L modulated blocks and a final LayerNorm (OpenLRM ``transformer.layers.i`` / ``transformer.norm``)."""

    def __init__(self, dim: int, layers: int, heads: int, image_dim: int, cond_dim: int) -> None:
        super().__init__()
        self.layers = nn.ModuleList(ConditionModulationBlock(dim, heads, image_dim, cond_dim) for _ in range(layers))
        self.norm = nn.LayerNorm(dim, eps=1e-6)

    def forward(self, x: torch.Tensor, image_tokens: torch.Tensor, cond: torch.Tensor,
                cross_bias: torch.Tensor | None = None) -> torch.Tensor:
        """``cross_bias`` (N, L, S) is shared by every block's heads (expanded to (N * heads, L, S))."""
        if cross_bias is not None:
            heads = self.layers[0].cross_attn.num_heads
            cross_bias = cross_bias.to(x.dtype).repeat_interleave(heads, dim=0)
        for layer in self.layers:
            x = layer(x, image_tokens, cond, cross_bias)
        return self.norm(x)
