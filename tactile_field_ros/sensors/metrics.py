# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Scores of estimated pressure maps against ground truth on the skin grid.

MAE and Pearson correlation over all cells say how close the maps are; most cells of most frames
are untouched, so two contact-specific numbers say whether the contact itself is right: the MAE
over the cells that truly touch, and the intersection-over-union and relative size error of the
contact area (cells with s above ``contact_level``).
"""

from __future__ import annotations

from dataclasses import asdict, dataclass

import numpy as np

#: Normalised pressure above which a cell counts as in contact (800 Pa for P_max = 80 kPa).
CONTACT_LEVEL = 0.01


@dataclass(frozen=True)
class PressureScores:
    """Aggregate scores over a set of frames (see the module docstring)."""

    frames: int
    mae: float
    pearson_r: float
    contact_mae: float
    contact_iou: float
    contact_area_rel_error: float

    def as_dict(self) -> dict:
        """Plain dict (JSON-ready)."""
        return asdict(self)


def pearson(a: np.ndarray, b: np.ndarray) -> float:
    """Pearson correlation of two arrays (NaN when either is constant)."""
    a = np.asarray(a, dtype=np.float64).ravel()
    b = np.asarray(b, dtype=np.float64).ravel()
    da, db = a - a.mean(), b - b.mean()
    denom = np.sqrt(np.dot(da, da) * np.dot(db, db))
    return float(np.dot(da, db) / denom) if denom > 0 else float("nan")


def pressure_scores(pred: np.ndarray, truth: np.ndarray, contact_level: float = CONTACT_LEVEL) -> PressureScores:
    """Scores of ``pred`` against ``truth``, both (N, rows, cols) (or one (rows, cols) map).

    IoU and area error average over frames where the truth or the estimate has contact; the area
    error over frames with true contact only. NaN where no frame qualifies.
    """
    p = np.asarray(pred, dtype=np.float64)
    t = np.asarray(truth, dtype=np.float64)
    if p.shape != t.shape:
        raise ValueError(f"pressure_scores: prediction shape {p.shape} differs from truth shape {t.shape}")
    if p.ndim == 2:
        p, t = p[None], t[None]
    if p.ndim != 3 or p.shape[0] == 0:
        raise ValueError(f"pressure_scores: expected (N, rows, cols) with N >= 1, got {p.shape}")
    pc, tc = p > contact_level, t > contact_level
    inter = (pc & tc).sum(axis=(1, 2))
    union = (pc | tc).sum(axis=(1, 2))
    area_t = tc.sum(axis=(1, 2))
    area_p = pc.sum(axis=(1, 2))
    any_contact = union > 0
    touching = area_t > 0
    iou = float(np.mean(inter[any_contact] / union[any_contact])) if any_contact.any() else float("nan")
    area_err = (float(np.mean(np.abs(area_p[touching] - area_t[touching]) / area_t[touching]))
                if touching.any() else float("nan"))
    contact_mae = float(np.abs(p - t)[tc].mean()) if tc.any() else float("nan")
    return PressureScores(int(p.shape[0]), float(np.abs(p - t).mean()), pearson(p, t), contact_mae, iou, area_err)
