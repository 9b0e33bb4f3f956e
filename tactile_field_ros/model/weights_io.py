# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Reading tensor files without ever unpickling arbitrary objects.

``.safetensors`` is read with safetensors; the legacy ``.bin``/``.pth``/``.pt`` files only through
``torch.load(weights_only=True)``, which refuses anything but tensors and plain containers. Everything else
is refused with a message naming the file, because a pickle can run code when it is loaded.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Any

import torch
from safetensors.torch import load_file

from tactile_field_ros.types import ValidationError

LEGACY_SUFFIXES = (".bin", ".pth", ".pt")


def read_tensor_file(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Load a state dict (or, for legacy files, the weights-only object) from ``path`` on the CPU."""
    path = Path(path)
    if not path.is_file():
        raise ValidationError(f"weights file {path}: does not exist")
    if path.suffix == ".safetensors":
        try:
            return load_file(str(path), device="cpu")
        except Exception as exc:  # safetensors raises its own error types
            raise ValidationError(f"weights file {path}: not a valid safetensors file: {exc}") from exc
    if path.suffix in LEGACY_SUFFIXES:
        try:
            obj = torch.load(str(path), map_location="cpu", weights_only=True)
        except Exception as exc:
            raise ValidationError(
                f"weights file {path}: refused by torch.load(weights_only=True) (it holds more than tensors, or "
                f"is damaged); convert it to safetensors: {exc}") from exc
        if not isinstance(obj, dict):
            raise ValidationError(f"weights file {path}: expected a dict, got {type(obj).__name__}")
        return obj
    raise ValidationError(
        f"weights file {path}: unsupported format {path.suffix!r}; use .safetensors (or a legacy "
        f"{'/'.join(LEGACY_SUFFIXES)} loaded with weights_only=True); pickles are never unpickled")


def only_tensors(state: dict[str, Any], source: str) -> dict[str, torch.Tensor]:
    """Check that a loaded mapping is a flat name -> tensor state dict."""
    bad = [k for k, v in state.items() if not isinstance(v, torch.Tensor)]
    if bad:
        raise ValidationError(f"{source}: entries {bad[:5]} are not tensors (expected a flat state dict)")
    return state
