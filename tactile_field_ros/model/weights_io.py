# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Reading tensor files without ever unpickling arbitrary objects.

``.safetensors`` is read with safetensors; the legacy ``.bin``/``.pth``/``.pt`` files only through
``torch.load(weights_only=True)``, which refuses anything but tensors and plain containers. Everything else
is refused with a message naming the file, because a pickle can run code when it is loaded.

A safetensors file's layout is checked before it is handed to the library, so that a cut-off or
inconsistent file is refused in one line naming the first tensor that does not fit, and a header
length read from the file is never trusted for an allocation.
"""

from __future__ import annotations

import json
import math
import os
import struct
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import torch
from safetensors import SafetensorError
from safetensors.torch import load_file

from tactile_field_ros.types import ValidationError

LEGACY_SUFFIXES = (".bin", ".pth", ".pt")
#: The safetensors library's own limit on the JSON header.
MAX_SAFETENSORS_HEADER = 100_000_000
#: Bytes per element of the safetensors dtypes.
SAFETENSORS_DTYPE_SIZE = {"BOOL": 1, "U8": 1, "I8": 1, "F8_E4M3": 1, "F8_E5M2": 1, "U16": 2, "I16": 2, "F16": 2,
                          "BF16": 2, "U32": 4, "I32": 4, "F32": 4, "U64": 8, "I64": 8, "F64": 8}


def check_safetensors_layout(path: str | os.PathLike[str]) -> None:
    """Refuse a safetensors file whose header or tensors do not fit in it, naming the first bad tensor."""
    path = Path(path)
    size = path.stat().st_size
    with path.open("rb") as f:
        head = f.read(8)
        if len(head) < 8:
            raise ValidationError(f"weights file {path}: truncated: {size} bytes, shorter than the 8-byte header "
                                  f"length")
        (header_len,) = struct.unpack("<Q", head)
        if header_len > min(size - 8, MAX_SAFETENSORS_HEADER):
            raise ValidationError(f"weights file {path}: truncated or damaged: the header claims {header_len} bytes, "
                                  f"{size - 8} follow")
        raw = f.read(header_len)
    try:
        header = json.loads(raw)
    except (UnicodeDecodeError, json.JSONDecodeError, RecursionError) as exc:  # RecursionError: nesting too deep
        raise ValidationError(f"weights file {path}: damaged header (not JSON: {exc})") from None
    if not isinstance(header, dict):
        raise ValidationError(f"weights file {path}: damaged header (a JSON {type(header).__name__}, not an object)")
    data_size = size - 8 - header_len
    tensors = [(name, entry) for name, entry in header.items() if name != "__metadata__"]
    for name, entry in sorted(tensors, key=lambda item: _begin(item[1])):
        _check_tensor_entry(path, name, entry, data_size)


def _begin(entry: object) -> int:
    offsets = entry.get("data_offsets") if isinstance(entry, dict) else None
    return offsets[0] if isinstance(offsets, list) and offsets and isinstance(offsets[0], int) else -1


def _check_tensor_entry(path: Path, name: str, entry: object, data_size: int) -> None:
    where = f"weights file {path}: tensor {name!r}"
    if not isinstance(entry, dict):
        raise ValidationError(f"{where}: damaged header entry {entry!r}")
    offsets, shape, dtype = entry.get("data_offsets"), entry.get("shape"), entry.get("dtype")
    if not (isinstance(offsets, list) and len(offsets) == 2 and all(isinstance(o, int) for o in offsets)
            and 0 <= offsets[0] <= offsets[1]):
        raise ValidationError(f"{where}: damaged data_offsets {offsets!r}")
    if not (isinstance(shape, list) and all(isinstance(n, int) and n >= 0 for n in shape)):
        raise ValidationError(f"{where}: damaged shape {shape!r}")
    if offsets[1] > data_size:
        raise ValidationError(f"{where}: truncated: its data ends at byte {offsets[1]} of the data section, the file "
                              f"holds {data_size}")
    itemsize = SAFETENSORS_DTYPE_SIZE.get(dtype) if isinstance(dtype, str) else None
    if itemsize is not None and math.prod(shape) * itemsize != offsets[1] - offsets[0]:
        raise ValidationError(f"{where}: shape {shape} of {dtype} needs {math.prod(shape) * itemsize} bytes, its "
                              f"data_offsets span {offsets[1] - offsets[0]}")


def check_state_dict(state: Mapping[str, torch.Tensor], expected: Mapping[str, torch.Tensor], source: str) -> None:
    """Refuse weights that do not match a model: the first missing, misshapen or unexpected tensor is named.

    Checked before ``load_state_dict``, whose own error is a multi-line list of every mismatch.
    """
    for name, want in expected.items():
        if name not in state:
            raise ValidationError(f"{source}: tensor {name!r} is missing ({_more(state, expected)})")
        got = state[name]
        if tuple(got.shape) != tuple(want.shape):
            raise ValidationError(f"{source}: tensor {name!r} has shape {list(got.shape)}, the model config needs "
                                  f"{list(want.shape)} ({_more(state, expected)})")
    unexpected = [name for name in state if name not in expected]
    if unexpected:
        raise ValidationError(f"{source}: unexpected tensor {unexpected[0]!r} ({_more(state, expected)})")


def _more(state: Mapping[str, torch.Tensor], expected: Mapping[str, torch.Tensor]) -> str:
    """How many tensors disagree in all, for the one-line error."""
    bad = sum(1 for name, want in expected.items()
              if name not in state or tuple(state[name].shape) != tuple(want.shape))
    bad += sum(1 for name in state if name not in expected)
    return f"{bad} of {len(expected)} tensors differ from the model"


def read_tensor_file(path: str | os.PathLike[str]) -> dict[str, Any]:
    """Load a state dict (or, for legacy files, the weights-only object) from ``path`` on the CPU."""
    path = Path(path)
    if not path.is_file():
        raise ValidationError(f"weights file {path}: does not exist")
    if path.suffix == ".safetensors":
        check_safetensors_layout(path)
        try:
            return load_file(str(path), device="cpu")
        except SafetensorError as exc:  # a damaged file; anything else (a bug, an OSError) is not hidden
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
