# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The paper's Fig. 6: per object, the input image and the fields seen from the input camera, blue -> red.

A field is drawn by projecting its voxels (S > ``min_value``) through the source camera and keeping, per
pixel, the nearest voxel's value (a z-buffer), so every column is view-aligned with the input image and
the colours are the field's values on the visible surface (jet: blue low, red high, white = empty).
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from dataclasses import dataclass
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tactile_field_ros.validation import ValidationError  # noqa: E402


@dataclass
class QualitativeRow:
    """One object: its input image (H, W, 3) uint8, camera (OpenCV c2w in the unit frame, pixel K), fields."""

    title: str
    image: np.ndarray
    c2w: np.ndarray
    intrinsics: np.ndarray
    fields: dict[str, np.ndarray]  # column name -> (D, H, W) field over [-1, 1]^3


def project_field(field: np.ndarray, c2w: np.ndarray, intrinsics: np.ndarray, width: int, height: int,
                  min_value: float = 0.0, scale: int = 2) -> np.ndarray:
    """(height*scale, width*scale) image of the nearest visible voxel's value; NaN where nothing is seen."""
    values = np.asarray(field, dtype=np.float32)
    if values.ndim != 3:
        raise ValidationError(f"field: expected (D, H, W), got shape {values.shape}")
    idx = np.argwhere(values > min_value)
    out = np.full((height * scale, width * scale), np.nan, np.float32)
    if idx.size == 0:
        return out
    pts = -1.0 + (idx + 0.5) * (2.0 / np.asarray(values.shape, dtype=np.float64))
    w2c = np.linalg.inv(np.asarray(c2w, dtype=np.float64))
    pc = pts @ w2c[:3, :3].T + w2c[:3, 3]
    front = pc[:, 2] > 1e-6
    pc, v = pc[front], values[tuple(idx[front].T)]
    k = np.asarray(intrinsics, dtype=np.float64)
    u = ((pc[:, 0] / pc[:, 2] * k[0, 0] + k[0, 2]) * scale).astype(np.int64)
    r = ((pc[:, 1] / pc[:, 2] * k[1, 1] + k[1, 2]) * scale).astype(np.int64)
    inside = (u >= 0) & (u < width * scale) & (r >= 0) & (r < height * scale)
    u, r, z, v = u[inside], r[inside], pc[inside, 2], v[inside]
    # a near voxel covers several pixels: splat it over a small square, then keep the nearest per pixel
    radius = max(1, int(np.ceil(scale * k[0, 0] * (2.0 / values.shape[0]) / max(float(np.median(z)), 1e-6) / 2)))
    offsets = [(dr, du) for dr in range(-radius + 1, radius) for du in range(-radius + 1, radius)]
    rr = np.concatenate([np.clip(r + dr, 0, height * scale - 1) for dr, _ in offsets])
    uu = np.concatenate([np.clip(u + du, 0, width * scale - 1) for _, du in offsets])
    zz, vv = np.tile(z, len(offsets)), np.tile(v, len(offsets))
    flat = rr * (width * scale) + uu
    depth = np.full(out.size, np.inf)
    np.minimum.at(depth, flat, zz)
    keep = zz <= depth[flat]
    out.reshape(-1)[flat[keep]] = vv[keep]
    return out


def plot_qualitative(rows: Sequence[QualitativeRow], path: str | os.PathLike[str], vmax: float = 1.0,
                     min_value: float = 0.0) -> Path:
    """Grid of rows x (input + one column per field), fields coloured with jet on [0, vmax]."""
    if not rows:
        raise ValidationError("rows: nothing to plot")
    columns = list(rows[0].fields)
    fig, axes = plt.subplots(len(rows), 1 + len(columns), figsize=(2.6 * (1 + len(columns)), 2.6 * len(rows)),
                             squeeze=False)
    cmap = matplotlib.colormaps["jet"].with_extremes(bad="white")
    im = None
    for i, row in enumerate(rows):
        h, w = row.image.shape[:2]
        axes[i, 0].imshow(row.image)
        axes[i, 0].set_ylabel(row.title, fontsize=8)
        for j, name in enumerate(columns):
            img = project_field(row.fields[name], row.c2w, row.intrinsics, w, h, min_value)
            im = axes[i, j + 1].imshow(np.ma.masked_invalid(img), cmap=cmap, vmin=0.0, vmax=vmax)
            if i == 0:
                axes[i, j + 1].set_title(name)
        if i == 0:
            axes[i, 0].set_title("input image")
    for ax in axes.ravel():
        ax.set_xticks([])
        ax.set_yticks([])
    if im is not None:
        label = "S(x)" if min_value <= 0 else f"S(x), voxels with S > {min_value:g}"
        fig.colorbar(im, ax=axes.ravel().tolist(), shrink=0.6, label=label)
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path
