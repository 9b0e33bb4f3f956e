# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Our own checkpoints: ``<stem>.safetensors`` (weights) + ``<stem>.json`` (model config, training state).

Resume data (optimizer moments) goes to ``<stem>.optim.safetensors`` with its non-tensor part in the JSON,
so nothing is ever pickled.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import torch
from safetensors.torch import load_file, save_file

from tactile_field_ros.model.config import ModelConfig
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.types import ValidationError

FORMAT = "tactile_field_ros.checkpoint/1"


def checkpoint_stem(path: str | os.PathLike[str]) -> Path:
    """``x``, ``x.json`` or ``x.safetensors`` -> ``x``."""
    p = Path(path)
    name = p.name
    for suffix in (".optim.safetensors", ".safetensors", ".json"):
        if name.endswith(suffix):
            return p.with_name(name[: -len(suffix)])
    return p


def _optimizer_to_flat(opt: torch.optim.Optimizer) -> tuple[dict[str, torch.Tensor], dict[str, Any]]:
    sd = opt.state_dict()
    tensors: dict[str, torch.Tensor] = {}
    scalars: dict[str, dict[str, Any]] = {}
    for pid, st in sd["state"].items():
        for k, v in st.items():
            if isinstance(v, torch.Tensor):
                tensors[f"{pid}.{k}"] = v.detach().cpu().contiguous()
            else:
                scalars.setdefault(str(pid), {})[k] = v
    return tensors, {"param_groups": sd["param_groups"], "scalars": scalars}


def _optimizer_from_flat(tensors: dict[str, torch.Tensor], meta: dict[str, Any]) -> dict[str, Any]:
    state: dict[int, dict[str, Any]] = {}
    for name, t in tensors.items():
        pid, k = name.split(".", 1)
        state.setdefault(int(pid), {})[k] = t
    for pid, sc in meta.get("scalars", {}).items():
        state.setdefault(int(pid), {}).update(sc)
    return {"state": state, "param_groups": meta["param_groups"]}


def save_checkpoint(path: str | os.PathLike[str], model: TactileLRM, *, train_state: dict[str, Any] | None = None,
                    optimizer: torch.optim.Optimizer | None = None, extra: dict[str, Any] | None = None) -> Path:
    """Write the weights (+ JSON config, optional optimizer state); returns the ``.safetensors`` path."""
    stem = checkpoint_stem(path)
    stem.parent.mkdir(parents=True, exist_ok=True)
    state = {k: v.detach().cpu().contiguous() for k, v in model.state_dict().items()}
    save_file(state, str(stem.with_name(stem.name + ".safetensors")), metadata={"format": FORMAT})
    meta: dict[str, Any] = {"format": FORMAT, "model": model.config.to_dict(), "train_state": train_state or {},
                            "extra": extra or {}}
    if optimizer is not None:
        tensors, opt_meta = _optimizer_to_flat(optimizer)
        save_file(tensors, str(stem.with_name(stem.name + ".optim.safetensors")))
        meta["optimizer"] = opt_meta
    tmp = stem.with_name(stem.name + ".json.tmp")
    tmp.write_text(json.dumps(meta, indent=2))
    tmp.replace(stem.with_name(stem.name + ".json"))
    return stem.with_name(stem.name + ".safetensors")


def read_checkpoint_meta(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The JSON part of a checkpoint."""
    stem = checkpoint_stem(path)
    js = stem.with_name(stem.name + ".json")
    if not js.is_file():
        raise ValidationError(f"checkpoint {stem}: missing {js.name}")
    meta = json.loads(js.read_text())
    if meta.get("format") != FORMAT:
        raise ValidationError(f"checkpoint {js}: format {meta.get('format')!r}, expected {FORMAT!r}")
    return meta


def load_checkpoint(path: str | os.PathLike[str], device: str | torch.device = "cpu"
                    ) -> tuple[TactileLRM, dict[str, Any]]:
    """Load (model, meta) from ``<stem>.safetensors`` + ``<stem>.json``."""
    stem = checkpoint_stem(path)
    meta = read_checkpoint_meta(stem)
    weights = stem.with_name(stem.name + ".safetensors")
    if not weights.is_file():
        raise ValidationError(f"checkpoint {stem}: missing {weights.name}")
    model = TactileLRM(ModelConfig.from_dict(meta["model"]))
    state = load_file(str(weights), device="cpu")
    result = model.load_state_dict(state, strict=False)
    if result.missing_keys or result.unexpected_keys:
        raise ValidationError(f"checkpoint {weights}: missing keys {result.missing_keys[:5]}, unexpected "
                              f"{result.unexpected_keys[:5]}")
    return model.to(device), meta


def load_optimizer_state(path: str | os.PathLike[str], optimizer: torch.optim.Optimizer) -> bool:
    """Restore optimizer moments saved with the checkpoint; False when the checkpoint has none."""
    stem = checkpoint_stem(path)
    meta = read_checkpoint_meta(stem)
    opt_file = stem.with_name(stem.name + ".optim.safetensors")
    if "optimizer" not in meta or not opt_file.is_file():
        return False
    optimizer.load_state_dict(_optimizer_from_flat(load_file(str(opt_file)), meta["optimizer"]))
    return True
