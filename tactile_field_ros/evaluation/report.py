# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The paper's Table I from per-view metrics: baselines as fields, averaging, ratios and the text table.

Everything here works on arrays and dicts (no recordings, no checkpoints), so
``nodes/jobs/evaluate.py`` only has to produce fields. Averaging follows the paper: every
(object, view) pair counts once per tau, then the per-tau means are averaged over the tau list
(Table I: "averaged across all threshold values").
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence

import numpy as np

from tactile_field_ros.validation import ValidationError

#: Interaction thresholds of the evaluation: one below the ground truth's untouched level (0.01: the whole
#: object, the geometry-only regime) and an even sweep of the pressure range, as the paper's Figs 3-5.
EVAL_TAUS: tuple[float, ...] = (0.005, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9)
METRIC_KEYS: tuple[str, ...] = ("iou", "chamfer", "f1")
#: The paper's Table I ratios of ours over LRM (0.095/0.052, 0.2450/0.3331, 0.2474/0.0622), rounded down to
#: the margins a result must show: IoU at least 1.8x, Chamfer at most 0.74x, F1 at least 4x.
PAPER_MARGINS: dict[str, tuple[str, float]] = {"iou": (">=", 1.8), "chamfer": ("<=", 0.74), "f1": (">=", 4.0)}
#: Alpha 0.5 across one voxel of a 100^3 grid over [-1, 1]^3: 1 - exp(-sigma * 0.02) = 0.5.
SIGMA_ALPHA_HALF_100 = float(np.log(2.0) / 0.02)
#: Candidate density levels for the binary-occupancy baseline (OpenLRM's marching-cubes level is 3.0).
OCCUPANCY_SIGMA_CANDIDATES: tuple[float, ...] = (1.0, 3.0, 10.0, SIGMA_ALPHA_HALF_100, 100.0)


def density_occupancy(field: np.ndarray, sigma_threshold: float, gamma: float = 100.0) -> np.ndarray:
    """Binary occupancy of a predicted field: 1 where its density gamma * S exceeds the level, else 0.

    This is how a geometry-only LRM is read as a "tactile field" (the paper's LRM row): its surface
    is everywhere the same, whatever the interaction threshold.
    """
    if not (np.isfinite(sigma_threshold) and sigma_threshold > 0):
        raise ValidationError(f"sigma_threshold: must be finite and > 0, got {sigma_threshold!r}")
    values = np.asarray(field, dtype=np.float32)
    return (values * np.float32(gamma) > np.float32(sigma_threshold)).astype(np.float32)


def geometry_occupancy(gt: np.ndarray) -> np.ndarray:
    """The ground truth's geometry as occupancy (1 where S > 0): the upper bound of geometry-only methods."""
    return (np.asarray(gt, dtype=np.float32) > 0).astype(np.float32)


class MetricAccumulator:
    """Per-method running sums of per-tau metrics over (object, view) pairs."""

    def __init__(self, taus: Sequence[float], keys: Sequence[str] = METRIC_KEYS) -> None:
        if not taus:
            raise ValidationError("taus: need at least one threshold")
        self.taus = [float(t) for t in taus]
        self.keys = tuple(keys)
        self._sums: dict[str, np.ndarray] = {}
        self._counts: dict[str, int] = {}

    def add(self, method: str, per_tau: Mapping[float, Mapping[str, float]], weight: int = 1) -> None:
        """Add one pair's metrics (``metrics_over_taus`` output), counted ``weight`` times."""
        missing = [t for t in self.taus if t not in per_tau]
        if missing:
            raise ValidationError(f"per_tau of {method!r}: missing taus {missing}")
        row = np.array([[per_tau[t][k] for k in self.keys] for t in self.taus], dtype=np.float64)
        self._sums[method] = self._sums.get(method, 0.0) + weight * row
        self._counts[method] = self._counts.get(method, 0) + weight

    def count(self, method: str) -> int:
        """Number of pairs added for ``method``."""
        return self._counts.get(method, 0)

    def summary(self) -> dict[str, dict]:
        """Method -> {"per_tau": {tau: {key: mean}}, "mean": {key: tau-average}, "pairs": n}."""
        out = {}
        for method, total in self._sums.items():
            mean = total / self._counts[method]
            out[method] = {
                "per_tau": {t: {k: float(mean[i, j]) for j, k in enumerate(self.keys)}
                            for i, t in enumerate(self.taus)},
                "mean": {k: float(mean[:, j].mean()) for j, k in enumerate(self.keys)},
                "pairs": self._counts[method],
            }
        return out


def ratios(summary: Mapping[str, Mapping], method: str = "ours", baseline: str = "photometric_only"
           ) -> dict[str, dict[str, float | bool | str]]:
    """Ours / baseline for each tau-averaged metric, and whether the paper's margin holds."""
    for name in (method, baseline):
        if name not in summary:
            raise ValidationError(f"summary: no method {name!r}")
    out: dict[str, dict[str, float | bool | str]] = {}
    for key, (op, margin) in PAPER_MARGINS.items():
        a, b = summary[method]["mean"][key], summary[baseline]["mean"][key]
        r = float(a / b) if b > 0 else float("inf")
        out[key] = {"ratio": r, "margin": f"{op} {margin}", "met": bool(r >= margin if op == ">=" else r <= margin)}
    return out


def format_table1(summary: Mapping[str, Mapping], order: Iterable[str] = ("ours", "photometric_only", "gt_occupancy"),
                  baseline: str = "photometric_only") -> str:
    """A Markdown Table I (tau-averaged IoU, Chamfer, F1@0.05) and the ratio row vs ``baseline``."""
    lines = ["| method | IoU ↑ | Chamfer ↓ | F1@0.05 ↑ | pairs |", "|---|---|---|---|---|"]
    for name in order:
        if name in summary:
            m = summary[name]["mean"]
            lines.append(f"| {name} | {m['iou']:.4f} | {m['chamfer']:.4f} | {m['f1']:.4f} | {summary[name]['pairs']} |")
    if "ours" in summary and baseline in summary:
        r = ratios(summary, "ours", baseline)
        cells = [f"{r[k]['ratio']:.2f}x ({r[k]['margin']}: {'met' if r[k]['met'] else 'NOT met'})" for k in METRIC_KEYS]
        lines.append(f"| ours / {baseline} | " + " | ".join(cells) + " | |")
    return "\n".join(lines)


def json_ready(summary: Mapping[str, Mapping]) -> dict[str, dict]:
    """The summary with tau keys as strings (JSON object keys)."""
    return {m: {**s, "per_tau": {f"{t:g}": v for t, v in s["per_tau"].items()}} for m, s in summary.items()}


#: The scene-background rows beside the white-background one: the same network, the same views, another input.
SCENE_ROWS: tuple[tuple[str, str], ...] = (("ours", "white background (segmented render)"),
                                           ("ours_scene", "scene, segmented"),
                                           ("ours_scene_raw", "scene, not segmented"))


def format_scene_table(summary: Mapping[str, Mapping], reference: str = "ours") -> str:
    """A Markdown table of ours from white-background and scene-background inputs, each metric / the white row's.

    A live camera's input reaches the white-background numbers only when segmentation gives the network
    what it was trained on; the unsegmented row shows what is lost without it.
    """
    if reference not in summary:
        raise ValidationError(f"summary: no method {reference!r}")
    ref = summary[reference]["mean"]
    lines = ["| input | IoU ↑ | Chamfer ↓ | F1@0.05 ↑ | pairs |", "|---|---|---|---|---|"]
    for name, label in SCENE_ROWS:
        if name not in summary:
            continue
        m = summary[name]["mean"]
        cells = [f"{m[k]:.4f} ({m[k] / ref[k]:.2f}x)" if ref[k] > 0 else f"{m[k]:.4f}" for k in METRIC_KEYS]
        lines.append(f"| {label} | " + " | ".join(cells) + f" | {summary[name]['pairs']} |")
    return "\n".join(lines)
