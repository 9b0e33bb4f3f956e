# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Field files: one ``.npz`` holding a :class:`VoxelGrid` and its JSON metadata.

A single file (rather than arrays + a sidecar) cannot lose its metadata when copied. It is read with
``allow_pickle=False``: the metadata is stored as a JSON string array, never as a pickled object.
Layout: ``values`` (D, H, W) float32, ``bounds_min`` / ``bounds_max`` (3,) float64, ``metadata`` a
0-d unicode array with a JSON object that always has ``frame_id``, ``stamp`` and ``format``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.types import VoxelGrid
from tactile_field_ros.validation import NPZ_READ_ERRORS, ValidationError, json_object

FIELD_FORMAT = "tactile_field_ros.field/1"


def field_file_path(path: str | os.PathLike[str]) -> Path:
    """The file :func:`save_field` writes for ``path``: ``.npz`` appended unless it is the suffix."""
    path = Path(path)
    if path.suffix != ".npz":
        path = path.with_suffix(path.suffix + ".npz") if path.suffix else path.with_suffix(".npz")
    return path


def save_field(path: str | os.PathLike[str], grid: VoxelGrid, metadata: dict[str, Any] | None = None) -> Path:
    """Write ``grid`` and JSON-serializable ``metadata`` atomically (temp file, then rename)."""
    path = field_file_path(path)
    meta = dict(metadata or {})
    meta.update(format=FIELD_FORMAT, frame_id=grid.frame_id, stamp=grid.stamp)
    try:
        meta_text = json.dumps(meta)
    except TypeError as exc:
        raise ValidationError(f"metadata: not JSON-serializable: {exc}") from exc
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(path.name + ".tmp.npz")
    np.savez_compressed(
        tmp, values=grid.values, bounds_min=grid.bounds_min, bounds_max=grid.bounds_max, metadata=np.array(meta_text)
    )
    os.replace(tmp, path)
    return path


def _field_metadata(path: Path, text: str) -> dict[str, Any]:
    """The JSON metadata of a field file, checked: a mapping of our format with a frame and a stamp."""
    meta = json_object(text, f"{path}: field metadata")
    if meta.get("format") != FIELD_FORMAT:
        raise ValidationError(f"{path}: unknown field format {meta.get('format')!r}, expected {FIELD_FORMAT!r}")
    if not isinstance(meta.get("frame_id"), str):
        raise ValidationError(f"{path}: field metadata needs a string 'frame_id', got {meta.get('frame_id')!r}")
    stamp = meta.get("stamp")
    if isinstance(stamp, bool) or not isinstance(stamp, int):
        raise ValidationError(f"{path}: field metadata needs an integer 'stamp' (ns), got {stamp!r}")
    return meta


def load_field(path: str | os.PathLike[str]) -> tuple[VoxelGrid, dict[str, Any]]:
    """Read a field file written by :func:`save_field`, refusing anything else with a clear error."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"field file not found: {path}")
    try:
        with np.load(path, allow_pickle=False) as data:
            missing = {"values", "bounds_min", "bounds_max", "metadata"} - set(data.files)
            if missing:
                raise ValidationError(f"{path}: not a tactile field file, missing arrays {sorted(missing)}")
            meta = _field_metadata(path, str(data["metadata"]))
            values, lo, hi = data["values"], data["bounds_min"], data["bounds_max"]
    except NPZ_READ_ERRORS as exc:
        if isinstance(exc, ValidationError):
            raise
        raise ValidationError(f"{path}: cannot read field file: {exc}") from exc
    grid = VoxelGrid(values, lo, hi, frame_id=meta["frame_id"], stamp=int(meta["stamp"]))
    return grid, meta
