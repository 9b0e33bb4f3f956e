# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Fuse a capture recording into its ground-truth tactile field (paper §III-A), without ROS.

The recording is replayed through the same two nodes a workstation runs (``gelsight`` for
pressure estimation, ``tactile_fusion`` for pose sync and eq. 5), in the local host, so the
result is what the live graph would publish. The geometry density sigma comes from a
density-grid file (e.g. exported from a NeRF) or, for recordings of the built-in synthetic
world, from the object the recording's metadata names.
"""

from __future__ import annotations

import json
import os
import tempfile
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.field_io import field_file_path, save_field
from tactile_field_ros.fusion import GroundTruthField, load_density_grid, unit_cube_transform
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_nodes.gelsight import GelSightNode, GelSightParams
from tactile_field_ros_nodes.graph_runner import run_graph
from tactile_field_ros_nodes.local_host import HostStats
from tactile_field_ros_nodes.tactile_fusion import FusionParams, TactileFusionNode

OBJECT_METADATA = "tactile_field_ros"


def recording_metadata(path: str | os.PathLike[str]) -> dict[str, Any]:
    """The capture's own metadata record (JSON values decoded), or {} for foreign recordings."""
    raw = open_recording(path, log_problems=False).metadata().get(OBJECT_METADATA, {})  # the replay logs them
    out: dict[str, Any] = {}
    for key, value in raw.items():
        try:
            out[key] = json.loads(value)
        except (TypeError, ValueError):
            out[key] = value
    return out


def synthetic_density(meta: dict[str, Any], grid_size: int) -> tuple[Any, tuple[np.ndarray, np.ndarray]]:
    """Sigma and the object's box for a recording of the synthetic world.

    A NeRF's density is band-limited: a 1 mm leaf still occupies the voxels it crosses. So sigma here
    is positive within half a voxel diagonal of the surface, not only strictly inside it; otherwise
    thin foliage would fall between voxel centres and vanish from the field.
    """
    if meta.get("world") != "tactile_field_ros.synth":
        raise ValidationError("recording: not from the synthetic world; give a density grid file (--density)")
    from tactile_field_ros.synth.rebuild import object_from_metadata

    obj = object_from_metadata(meta)
    lo, hi = np.asarray(meta["bbox_min_m"], float), np.asarray(meta["bbox_max_m"], float)
    voxel = 2.0 / unit_cube_transform(lo, hi).scale / grid_size
    reach = 0.5 * np.sqrt(3.0) * voxel

    def sigma(points: np.ndarray) -> np.ndarray:
        return np.clip((reach - obj.sdf(points)) / reach, 0.0, 1.0)

    return sigma, (lo, hi)


@dataclass
class FuseResult:
    """A fused field with the nodes that made it and what the host counted."""

    field: GroundTruthField
    fusion: TactileFusionNode
    gelsight: GelSightNode
    stats: HostStats
    metadata: dict[str, Any]


def fusion_node(meta: dict[str, Any], *, grid_size: int = 100, density_file: str | None = None,
                fusion_overrides: dict[str, Any] | None = None) -> TactileFusionNode:
    """The tactile_fusion node for a capture with metadata ``meta``: its mocap clock offset, grid and density.

    Shared by every route from contact points to a ground-truth field (:func:`fuse_recording`, the
    cheap route of ``jobs.cheap_truth``), so they normalize and voxelize the same way.
    """
    fusion_values = {"grid_size": grid_size}
    mocap = meta.get("mocap", {})
    if "clock_offset_ns" in mocap:
        fusion_values["clock_offset_ns"] = int(mocap["clock_offset_ns"])
    fusion_values.update(fusion_overrides or {})
    if density_file:
        fusion = TactileFusionNode(FusionParams(density_file=density_file, **fusion_values))
        density = load_density_grid(density_file)
        fusion.bbox = density.occupied_bounds(fusion.params.density_threshold)
        return fusion
    sigma, bbox = synthetic_density(meta, grid_size)
    return TactileFusionNode(FusionParams(**fusion_values), sigma=sigma, bbox=bbox)


def fuse_recording(
    recording: str | os.PathLike[str],
    *,
    calibration: str | None = None,
    estimator: str = "classical",
    weights: str | None = None,
    density_file: str | None = None,
    grid_size: int = 100,
    fusion_overrides: dict[str, Any] | None = None,
    progress: bool = True,
) -> FuseResult:
    """Replay ``recording`` through gelsight + tactile_fusion and return the ground-truth field."""
    meta = recording_metadata(recording)
    gel = GelSightNode(GelSightParams(estimator=estimator, calibration_file=calibration or "",
                                      weights_file=weights or ""))
    fusion = fusion_node(meta, grid_size=grid_size, density_file=density_file, fusion_overrides=fusion_overrides)
    run = run_graph("", [recording], components=[gel, fusion], progress=progress)
    if fusion.result is None:
        raise ValidationError(f"{recording}: no contact frame could be fused "
                              f"(dropped: {dict(fusion.frames_dropped)}, host: {run.stats.dropped_total} messages)")
    return FuseResult(fusion.result, fusion, gel, run.stats, meta)


def fused_field_outputs(out: str | os.PathLike[str], *, picture: bool = True) -> list[Path]:
    """The files :func:`save_fused_field` writes for ``out``: the field file, and its PNG."""
    path = field_file_path(out)
    return [path, path.with_suffix(".png")] if picture else [path]


def refuse_existing_outputs(out: str | os.PathLike[str], *, picture: bool = True) -> None:
    """FileExistsError naming the first output of ``out`` that exists (checked before fusing)."""
    for path in fused_field_outputs(out, picture=picture):
        if path.exists():
            raise FileExistsError(f"out: {path} exists (use --force to replace it)")


def save_fused_field(result: FuseResult, out: str | os.PathLike[str], *, picture: bool = True,
                     overwrite: bool = True) -> Path:
    """Write the field file (normalized grid + transform + object metadata) and a PNG next to it.

    Both are written into a temporary folder beside ``out`` and renamed into place only when
    both are complete, so a failure leaves no partial file and no temporary file behind.
    ``overwrite=False`` refuses outputs that exist.
    """
    outputs = fused_field_outputs(out, picture=picture)
    if not overwrite:
        refuse_existing_outputs(out, picture=picture)
    for path in outputs:
        if path.is_dir():
            raise FileExistsError(f"out: {path} is a directory")
    meta = {**result.field.metadata, "frames_fused": result.fusion.frames_fused,
            "frames_dropped": dict(result.fusion.frames_dropped)}
    for key in ("name", "kind", "design", "seed", "bbox_min_m", "bbox_max_m"):
        if key in result.metadata:
            meta[key] = result.metadata[key]
    folder = outputs[0].parent
    folder.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=folder, prefix=f".{outputs[0].name}.") as tmp:
        staged = [Path(tmp) / p.name for p in outputs]
        save_field(staged[0], result.field.grid, meta)
        if picture:
            from tactile_field_ros.evaluation.plots import plot_field

            plot_field(result.field.grid, staged[1], title=f"S(x): {meta.get('name', outputs[0].stem)}")
        for source, target in zip(staged, outputs, strict=True):
            os.replace(source, target)
    return outputs[0]
