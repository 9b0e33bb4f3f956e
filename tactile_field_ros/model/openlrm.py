# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Import of OpenLRM v1.1 weights (``config.json`` + ``model.safetensors``) into :class:`TactileLRM`.

TactileLRM uses OpenLRM's module names, so the v1.1 state dict maps key for key. What needs care:

* the nn.MultiheadAttention packing rule: with ``bias=False`` torch stores a packed ``in_proj_weight``
  [3D, D] when kdim == vdim == D (cross-attention of *base*: 768 = 768, and every self-attention), and
  separate ``q_proj_weight`` [D, D], ``k_proj_weight``/``v_proj_weight`` [D, E] otherwise (small, large).
  A checkpoint in the other layout is converted (split or packed) when the shapes allow it;
* ``encoder.model.mask_token`` (removed by OpenLRM) is dropped if present;
* the legacy ``pytorch_model.bin`` is read with ``torch.load(weights_only=True)`` only.

``expected_openlrm_shapes`` gives the full-size key list from the config on the meta device (no memory).
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import torch

from tactile_field_ros.model.config import ModelConfig, from_openlrm_config
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.weights_io import only_tensors, read_tensor_file
from tactile_field_ros.types import ValidationError

DROPPED_KEYS = ("encoder.model.mask_token",)
WEIGHT_FILES = ("model.safetensors", "pytorch_model.bin")


def expected_openlrm_shapes(cfg: dict[str, Any] | ModelConfig) -> dict[str, tuple[int, ...]]:
    """Key -> shape of the state dict for an OpenLRM ``config.json`` (built on the meta device)."""
    mcfg = cfg if isinstance(cfg, ModelConfig) else from_openlrm_config(cfg)
    with torch.device("meta"):
        model = TactileLRM(mcfg)
    return {k: tuple(v.shape) for k, v in model.state_dict().items()}


def _convert_attention_layout(state: dict[str, torch.Tensor], expected: dict[str, tuple[int, ...]]
                              ) -> dict[str, torch.Tensor]:
    """Split a packed in_proj_weight or pack q/k/v so that the layout matches the model's."""
    out = dict(state)
    prefixes = {k.rsplit(".", 1)[0] for k in state if k.endswith(("in_proj_weight", "q_proj_weight"))}
    for pre in sorted(prefixes):
        packed, q, k, v = (f"{pre}.{n}" for n in ("in_proj_weight", "q_proj_weight", "k_proj_weight",
                                                   "v_proj_weight"))
        if packed in out and packed not in expected and q in expected:
            out[q], out[k], out[v] = out.pop(packed).chunk(3, dim=0)
        elif q in out and q not in expected and packed in expected:
            qw, kw, vw = out.pop(q), out.pop(k), out.pop(v)
            if not (qw.shape == kw.shape == vw.shape):
                raise ValidationError(f"{pre}: cannot pack q/k/v of shapes {qw.shape}, {kw.shape}, {vw.shape}")
            out[packed] = torch.cat([qw, kw, vw], dim=0)
    return out


def adapt_openlrm_state(state: dict[str, torch.Tensor], model: TactileLRM) -> dict[str, torch.Tensor]:
    """Map an OpenLRM v1.1 state dict onto ``model``'s keys and check every shape; errors name the key."""
    expected = {k: tuple(v.shape) for k, v in model.state_dict().items()}
    state = {k: v for k, v in state.items() if k not in DROPPED_KEYS}
    state = _convert_attention_layout(state, expected)
    missing = sorted(set(expected) - set(state))
    unexpected = sorted(set(state) - set(expected))
    if missing or unexpected:
        raise ValidationError(f"OpenLRM weights: {len(missing)} missing keys {missing[:6]}, "
                              f"{len(unexpected)} unexpected keys {unexpected[:6]}")
    for key, shape in expected.items():
        if tuple(state[key].shape) != shape:
            raise ValidationError(f"OpenLRM weights {key}: shape {tuple(state[key].shape)}, expected {shape}")
    return state


def load_openlrm(model_dir: str | os.PathLike[str], *, image_size: int | None = None) -> TactileLRM:
    """Build a TactileLRM from an OpenLRM v1.1 repository folder (``config.json`` + weights)."""
    model_dir = Path(model_dir)
    cfg_path = model_dir / "config.json"
    if not cfg_path.is_file():
        raise ValidationError(f"OpenLRM folder {model_dir}: no config.json")
    try:
        cfg = json.loads(cfg_path.read_text())
    except json.JSONDecodeError as exc:
        raise ValidationError(f"{cfg_path}: not valid JSON: {exc}") from exc
    if "_model_name" in cfg and "transformer_dim" not in cfg:
        raise ValidationError(f"{cfg_path}: an OpenLRM v1.0 release (model.pth with a HF ViT encoder); "
                              "only v1.1 (DINOv2) is supported")
    weights = next((model_dir / f for f in WEIGHT_FILES if (model_dir / f).is_file()), None)
    if weights is None:
        raise ValidationError(f"OpenLRM folder {model_dir}: none of {list(WEIGHT_FILES)} found")
    mcfg = from_openlrm_config(cfg, name=f"openlrm:{model_dir.name}", image_size=image_size)
    state = only_tensors(read_tensor_file(weights), str(weights))
    with torch.device("meta"):
        model = TactileLRM(mcfg)
    state = adapt_openlrm_state(state, model)
    model.load_state_dict(state, strict=True, assign=True)
    return model
