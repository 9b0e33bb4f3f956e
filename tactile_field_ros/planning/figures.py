# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Paths drawn over a field slice and in 3D (PNG), in the manner of the paper's Fig. 7."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tactile_field_ros.planning.grid_field import as_voxel_grid  # noqa: E402
from tactile_field_ros.types import VoxelGrid  # noqa: E402

__all__ = ["plot_paths"]


def plot_paths(
    field: VoxelGrid | np.ndarray,
    paths: Mapping[str, np.ndarray],
    out_png: str | Path,
    z: float = 0.0,
    tau: float = 0.09,
    title: str = "",
    max_voxels: int = 4000,
) -> Path:
    """Draw ``paths`` (label → (N, 3)) over the field's z-slice and in 3D over {field > tau}."""
    grid = as_voxel_grid(field)
    out = Path(out_png)
    out.parent.mkdir(parents=True, exist_ok=True)
    k = int(np.clip(np.floor((z - grid.bounds_min[2]) / grid.voxel_size[2]), 0, grid.shape[2] - 1))
    fig = plt.figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1)
    lo, hi = grid.bounds_min, grid.bounds_max
    im = ax.imshow(
        grid.values[:, :, k].T, origin="lower", extent=(lo[0], hi[0], lo[1], hi[1]), cmap="coolwarm", vmin=0, vmax=1
    )
    fig.colorbar(im, ax=ax, fraction=0.046, label="tactile field S")
    colors = plt.cm.tab10(np.linspace(0, 1, max(len(paths), 1)))
    for (label, pts), c in zip(paths.items(), colors):
        ax.plot(pts[:, 0], pts[:, 1], "-", color=c, lw=1.8, label=label)
        ax.plot(pts[[0, -1], 0], pts[[0, -1], 1], "o", color=c, ms=4)
    ax.set_xlim(min(lo[0], -1.6), max(hi[0], 1.6))
    ax.set_ylim(min(lo[1], -1.6), max(hi[1], 1.6))
    ax.set_aspect("equal")
    ax.set_xlabel("x")
    ax.set_ylabel("y")
    ax.set_title(f"field slice z = {z:+.2f}, paths projected onto xy")
    ax.legend(fontsize=7, loc="upper right")
    ax3 = fig.add_subplot(1, 2, 2, projection="3d")
    centres = grid.centres()
    vals = grid.values.reshape(-1)
    sel = np.flatnonzero(vals > tau)
    if sel.size > max_voxels:
        sel = np.random.default_rng(0).choice(sel, max_voxels, replace=False)
    ax3.scatter(*centres[sel].T, c=vals[sel], cmap="coolwarm", vmin=0, vmax=1, s=2, alpha=0.25)
    for (label, pts), c in zip(paths.items(), colors):
        ax3.plot(pts[:, 0], pts[:, 1], pts[:, 2], "-", color=c, lw=1.8, label=label)
    ax3.set_title(f"{{S > {tau:g}}} and paths")
    ax3.set_xlabel("x")
    ax3.set_ylabel("y")
    ax3.set_zlabel("z")
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(out, dpi=110)
    plt.close(fig)
    return out
