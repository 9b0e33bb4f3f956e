# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""PNG plots people look at: metrics against tau (paper Figs. 3-5) and a tactile field.

Matplotlib runs on the Agg backend so plotting works headless (CI, robot workstations over ssh).
"""

from __future__ import annotations

import os
from collections.abc import Mapping
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tactile_field_ros.types import VoxelGrid  # noqa: E402
from tactile_field_ros.validation import ValidationError  # noqa: E402

_PANELS = (
    ("iou", "Intersection-over-Union (higher is better)"),
    ("chamfer", "Chamfer distance (lower is better)"),
    ("f1", "F1@0.05 (higher is better)"),
)


def plot_metrics_vs_tau(
    results: Mapping[str, Mapping[float, Mapping[str, float]]], path: str | os.PathLike[str], title: str = ""
) -> Path:
    """Three panels (IoU, Chamfer, F1) of each method's metric against tau, one line per method."""
    if not results:
        raise ValidationError("results: no methods to plot")
    fig, axes = plt.subplots(1, 3, figsize=(15, 4.2))
    for ax, (key, label) in zip(axes, _PANELS):
        for method, per_tau in results.items():
            taus = sorted(per_tau)
            if not taus:
                raise ValidationError(f"results[{method!r}]: no tau values")
            ax.plot(taus, [per_tau[t][key] for t in taus], marker="o", linewidth=2, label=method)
        ax.set_xlabel(r"interaction threshold $\tau$")
        ax.set_title(label)
        ax.grid(alpha=0.3)
    axes[0].legend()
    if title:
        fig.suptitle(title)
    fig.tight_layout()
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=110)
    plt.close(fig)
    return path


def plot_field(
    grid: VoxelGrid | np.ndarray, path: str | os.PathLike[str], title: str = "", min_value: float | None = None
) -> Path:
    """Three mid-slices and a 3-D scatter of the voxels above ``min_value`` (default: > 0), blue -> red."""
    values = grid.values if isinstance(grid, VoxelGrid) else np.asarray(grid, dtype=np.float32)
    if values.ndim != 3 or min(values.shape) == 0:
        raise ValidationError(f"grid: expected a non-empty (D, H, W) field, got shape {values.shape}")
    vmax = max(float(values.max()), 1e-6)
    fig = plt.figure(figsize=(16, 4.2))
    d, h, w = values.shape
    slices = ((values[d // 2, :, :], "x = 0 (y, z)"), (values[:, h // 2, :], "y = 0 (x, z)"),
              (values[:, :, w // 2], "z = 0 (x, y)"))
    for i, (img, label) in enumerate(slices):
        ax = fig.add_subplot(1, 4, i + 1)
        im = ax.imshow(img.T, origin="lower", cmap="jet", vmin=0.0, vmax=vmax, extent=(-1, 1, -1, 1))
        ax.set_title(label)
    fig.colorbar(im, ax=fig.axes, shrink=0.8, label="S(x)")
    ax3 = fig.add_subplot(1, 4, 4, projection="3d")
    mask = values > (0.0 if min_value is None else min_value)
    idx = np.argwhere(mask)
    if idx.shape[0] > 30_000:  # keep the scatter legible and the file small
        idx = idx[np.random.default_rng(0).choice(idx.shape[0], 30_000, replace=False)]
    pts = -1.0 + (idx + 0.5) * (2.0 / np.asarray(values.shape))
    ax3.scatter(pts[:, 0], pts[:, 1], pts[:, 2], c=values[tuple(idx.T)], cmap="jet", vmin=0.0, vmax=vmax, s=2)
    ax3.set_xlim(-1, 1)
    ax3.set_ylim(-1, 1)
    ax3.set_zlim(-1, 1)
    ax3.set_title(f"{int(mask.sum()):,} voxels")
    if title:
        fig.suptitle(title)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
