# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A PNG contact sheet of generated objects: a render of each, and one GelSight frame with its pressure map.

People look at this rather than read it, so it shows what the world made: the object as the camera
saw it, the tactile image of its hardest press and the ground-truth pressure on the skin grid.
"""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from tactile_field_ros.synth.capture import CapturePlan  # noqa: E402
from tactile_field_ros.synth.gelsight_sim import TactileImager, skin_pressure  # noqa: E402
from tactile_field_ros.synth.render import render_view  # noqa: E402

#: One row of the sheet: render, tactile image, pressure map and caption.
SheetRow = tuple[np.ndarray, np.ndarray, np.ndarray, str]


def sheet_row(plan: CapturePlan, width: int = 320, height: int = 240) -> SheetRow:
    """Render, tactile image and pressure map of the capture's strongest press, plus a caption."""
    intr = plan.intrinsics.scaled(width, height) if (plan.intrinsics.width, plan.intrinsics.height) != (
        width, height) else plan.intrinsics
    view = plan.view_poses[len(plan.view_poses) // 3]
    rgb = render_view(plan.obj, intr, view, plan.object_home, plan.config.render).rgb
    best, best_k, best_s = 0, 0, -1.0
    for i, press in enumerate(plan.presses):  # the most telling press: high peak on a partial patch
        k = int(np.argmax(press.forces))
        s = skin_pressure(press.fine_pressure(k))
        score = float(s.max()) * (1.0 - float(np.mean(s > 0)) + 0.05)
        if score > best_s:
            best, best_k, best_s = i, k, score
    fine = plan.presses[best].fine_pressure(best_k)
    tactile = TactileImager(plan.config.gelsight).image(fine / plan.config.gelsight.gel_stiffness, None)
    part = plan.obj.parts[plan.presses[best].part].name
    caption = f"{plan.obj.name}\n{plan.obj.description}\npress on '{part}'"
    return rgb, tactile, skin_pressure(fine, plan.config.gelsight.p_max), caption


def write_contact_sheet(plans: Sequence[CapturePlan], path: str | Path) -> Path:
    """Write one row per capture (render | tactile image | pressure 24x32) to a PNG at ``path``."""
    return draw_contact_sheet([sheet_row(plan) for plan in plans], path)


def draw_contact_sheet(rows: Sequence[SheetRow], path: str | Path) -> Path:
    """Write rows made by :func:`sheet_row` to a PNG at ``path``.

    Separate from the captures so a caller streaming many objects keeps a row each, not a whole plan.
    """
    if not rows:
        raise ValueError("write_contact_sheet: no captures to show")
    fig, axes = plt.subplots(len(rows), 3, figsize=(11, 3.0 * len(rows)), squeeze=False)
    for r, (rgb, tactile, pressure, caption) in enumerate(rows):
        axes[r, 0].imshow(rgb)
        axes[r, 0].set_title(caption, fontsize=8)
        axes[r, 1].imshow(tactile)
        axes[r, 1].set_title("GelSight image (320x240)", fontsize=8)
        im = axes[r, 2].imshow(pressure, vmin=0.0, vmax=1.0, cmap="jet")
        axes[r, 2].set_title(f"pressure truth 24x32, max {pressure.max():.2f}", fontsize=8)
        fig.colorbar(im, ax=axes[r, 2], fraction=0.035)
        for ax in axes[r]:
            ax.set_xticks([])
            ax.set_yticks([])
    fig.tight_layout()
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=80)
    plt.close(fig)
    return out
