# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Our own checkpoints: ``<stem>.safetensors`` (weights) + ``<stem>.json`` (model config, training state).

Resume data (optimizer moments) goes to ``<stem>.optim.safetensors`` with its non-tensor part in the JSON,
so nothing is ever pickled.

Both files are untrusted input: a JSON of the wrong shape, weights cut off or of other shapes than the
config says are refused in one line naming the file and the key or tensor, before the model is built.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import torch
from safetensors.torch import save_file

from tactile_field_ros.model.config import ModelConfig
from tactile_field_ros.model.device import resolve_device
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.weights_io import check_state_dict, read_tensor_file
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


def _optimizer_from_flat(tensors: dict[str, torch.Tensor], meta: object, source: str) -> dict[str, Any]:
    """Rebuild an optimizer state dict, refusing a JSON or tensor file of the wrong shape by key."""
    groups = meta.get("param_groups") if isinstance(meta, dict) else None
    if not (isinstance(groups, list) and all(isinstance(g, dict) and isinstance(g.get("params"), list)
                                             for g in groups)):
        raise ValidationError(f"{source}: key 'optimizer.param_groups': expected a list of objects with 'params'")
    scalars = meta.get("scalars", {})
    if not isinstance(scalars, dict) or not all(isinstance(v, dict) for v in scalars.values()):
        raise ValidationError(f"{source}: key 'optimizer.scalars': expected an object of objects")
    state: dict[int, dict[str, Any]] = {}
    for name, t in tensors.items():
        pid, _, k = name.partition(".")
        if not (pid.isdigit() and k):
            raise ValidationError(f"{source}: optimizer tensor {name!r} is not named '<param id>.<state key>'")
        state.setdefault(int(pid), {})[k] = t
    for pid, sc in scalars.items():
        if not pid.isdigit():
            raise ValidationError(f"{source}: key 'optimizer.scalars': {pid!r} is not a parameter id")
        state.setdefault(int(pid), {}).update(sc)
    return {"state": state, "param_groups": meta["param_groups"]}


def save_checkpoint(path: str | os.PathLike[str], model: TactileLRM, *, train_state: dict[str, Any] | None = None,
                    optimizer: torch.optim.Optimizer | None = None, extra: dict[str, Any] | None = None) -> Path:
    """Write the weights (+ JSON config, optional optimizer state); returns the ``.safetensors`` path.

    Every file is written beside its target and renamed over it only once all are complete, the JSON last:
    a run killed while it checkpoints keeps the previous checkpoint whole (training resumes from it), and a
    reader scoring ``last`` during training opens either the old files or the new ones, never a torn one.
    """
    stem = checkpoint_stem(path)
    stem.parent.mkdir(parents=True, exist_ok=True)
    state = {k: v.detach().cpu().contiguous() for k, v in model.state_dict().items()}
    meta: dict[str, Any] = {"format": FORMAT, "model": model.config.to_dict(), "train_state": train_state or {},
                            "extra": extra or {}}
    written: list[tuple[Path, Path]] = []  # (temporary, final), renamed in this order
    try:
        weights = _temporary_beside(stem, ".safetensors")
        written.append(weights)
        save_file(state, str(weights[0]), metadata={"format": FORMAT})
        if optimizer is not None:
            tensors, opt_meta = _optimizer_to_flat(optimizer)
            moments = _temporary_beside(stem, ".optim.safetensors")
            written.append(moments)
            save_file(tensors, str(moments[0]))
            meta["optimizer"] = opt_meta
        config = _temporary_beside(stem, ".json")
        written.append(config)
        config[0].write_text(json.dumps(meta, indent=2))
    except BaseException:
        for temporary, _ in written:
            temporary.unlink(missing_ok=True)
        raise
    for temporary, final in written:
        temporary.replace(final)
    return stem.with_name(stem.name + ".safetensors")


def _temporary_beside(stem: Path, suffix: str) -> tuple[Path, Path]:
    """(where ``<stem><suffix>`` is written until it is complete, the file itself).

    The temporary name ends in ``.partial`` so that nothing looking for ``*.safetensors`` or ``*.json`` takes
    a half-written file for a checkpoint.
    """
    final = stem.with_name(stem.name + suffix)
    return final.with_name(final.name + ".partial"), final


def read_checkpoint_meta(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The JSON part of a checkpoint: an object with the expected format and a ``model`` object."""
    stem = checkpoint_stem(path)
    js = stem.with_name(stem.name + ".json")
    if not js.is_file():
        raise ValidationError(f"checkpoint {stem}: missing {js.name}")
    try:
        meta = json.loads(js.read_text(encoding="utf-8"))
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:  # RecursionError: nesting too deep
        raise ValidationError(f"checkpoint {js}: not valid JSON: {exc}") from None
    if not isinstance(meta, dict):
        raise ValidationError(f"checkpoint {js}: expected a JSON object at the top level, got a "
                              f"{type(meta).__name__}")
    if meta.get("format") != FORMAT:
        raise ValidationError(f"checkpoint {js}: format {meta.get('format')!r}, expected {FORMAT!r}")
    if "model" not in meta:
        raise ValidationError(f"checkpoint {js}: missing key 'model' (the model config)")
    for key in ("model", "train_state", "extra"):
        if key in meta and not isinstance(meta[key], dict):
            raise ValidationError(f"checkpoint {js}: key {key!r}: expected an object, got a "
                                  f"{type(meta[key]).__name__}")
    return meta


def _model_config(meta: dict[str, Any], stem: Path) -> ModelConfig:
    try:
        return ModelConfig.from_dict(meta["model"])
    except ValidationError as exc:
        raise ValidationError(f"checkpoint {stem.with_name(stem.name + '.json')}: key 'model': {exc}") from None


def load_checkpoint(path: str | os.PathLike[str], device: str | torch.device = "cpu"
                    ) -> tuple[TactileLRM, dict[str, Any]]:
    """Load (model, meta) from ``<stem>.safetensors`` + ``<stem>.json``; the device is checked first.

    The model is laid out on the meta device and the weights checked against it before anything is
    allocated, so a config claiming huge widths costs nothing until the weights file backs it.
    """
    target = resolve_device(device)
    stem = checkpoint_stem(path)
    meta = read_checkpoint_meta(stem)
    config = _model_config(meta, stem)
    weights = stem.with_name(stem.name + ".safetensors")
    if not weights.is_file():
        raise ValidationError(f"checkpoint {stem}: missing {weights.name}")
    state = read_tensor_file(weights)
    with torch.device("meta"):
        model = TactileLRM(config)
    expected = model.state_dict()
    check_state_dict(state, expected, f"checkpoint {weights}")
    # Each tensor gets its own allocation: views into the file's buffer are not 64-byte aligned, and the
    # vectorised kernels then round differently, so the loaded model would not reproduce the saved one's
    # output bit for bit (measured: 1e-7 differences on this machine's AMD EPYC).
    owned = {k: state[k].to(expected[k].dtype).clone(memory_format=torch.contiguous_format) for k in list(state)}
    del state
    model.load_state_dict(owned, strict=True, assign=True)
    return model.to(target), meta


def load_optimizer_state(path: str | os.PathLike[str], optimizer: torch.optim.Optimizer) -> bool:
    """Restore optimizer moments saved with the checkpoint; False when the checkpoint has none."""
    stem = checkpoint_stem(path)
    meta = read_checkpoint_meta(stem)
    opt_file = stem.with_name(stem.name + ".optim.safetensors")
    if "optimizer" not in meta or not opt_file.is_file():
        return False
    source = f"checkpoint {opt_file}"
    flat = _optimizer_from_flat(read_tensor_file(opt_file), meta["optimizer"], source)
    try:
        optimizer.load_state_dict(flat)
    except (ValueError, KeyError) as exc:  # torch's own refusal of a state that does not fit this optimizer
        raise ValidationError(f"{source}: does not fit the optimizer: {exc}") from None
    return True
