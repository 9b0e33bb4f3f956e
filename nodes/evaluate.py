# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field evaluate``: the paper's Table I, Figs 3-6 on a dataset's held-out objects.

Methods (paper §IV-A / Table I):

* ``ours``: the tactile-trained network's predicted field from each input view;
* ``photometric_only``: the same network trained with the photometric loss only, its density read as
  binary occupancy (the paper's "LRM" row). The density level is chosen on *training* objects, among
  ``report.OCCUPANCY_SIGMA_CANDIDATES``, as the one whose occupancy best matches the training objects'
  geometry (mean IoU with S > 0): the baseline's best geometry, never tuned on held-out objects;
* ``gt_occupancy``: the ground-truth geometry (S > 0) as occupancy, an upper bound of geometry-only
  methods (view-independent: one pair per object, weighted by the view count).

Work is split over worker processes by object (each loads both checkpoints once, one torch thread).
Besides ``metrics.json`` and the figures, one view per held-out object is written as field files under
``DIR/fields/<object_id>/{gt,ours,photometric_only,gt_occupancy}.npz`` for ``tactile-field plan-eval``.
"""

from __future__ import annotations

import json
import os
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from nodes.share import model_weights_dir
from tactile_field_ros.evaluation import metrics_over_taus
from tactile_field_ros.evaluation.report import (
    EVAL_TAUS,
    OCCUPANCY_SIGMA_CANDIDATES,
    MetricAccumulator,
    density_occupancy,
    format_table1,
    geometry_occupancy,
    json_ready,
    ratios,
)
from tactile_field_ros.types import ValidationError

WEIGHTS_DIR = model_weights_dir()
DEFAULT_OURS = WEIGHTS_DIR / "tiny_tactile"
DEFAULT_BASELINE = WEIGHTS_DIR / "tiny_photometric_only"
METHODS = ("ours", "photometric_only", "gt_occupancy")


@dataclass
class EvalParams:
    """What to evaluate and how much of it."""

    baseline: str | None = str(DEFAULT_BASELINE)  # photometric-only checkpoint; None: skip that row
    views: int = 120  # input views per held-out object (the paper's 120), evenly spread; capped by the dataset's
    taus: tuple[float, ...] = EVAL_TAUS
    occupancy_sigma: float | None = None  # None: choose on training objects
    calibration_views: int = 4  # per training object, for the occupancy level
    exact: bool = False  # exact object-frame queries (4x slower) vs the resampled network grid
    workers: int = 2
    objects: int | None = None  # evaluate only the first N held-out objects (smoke runs)
    qualitative_rows: int = 8
    field_files: bool = True
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in ("views", "workers", "calibration_views"):
            v = getattr(self, name)
            if not isinstance(v, int) or v < 1:
                raise ValidationError(f"{name}: must be a positive integer, got {v!r}")
        if not self.taus:
            raise ValidationError("taus: need at least one threshold")
        self.taus = tuple(float(t) for t in self.taus)
        if self.occupancy_sigma is not None and not self.occupancy_sigma > 0:
            raise ValidationError(f"occupancy_sigma: must be > 0, got {self.occupancy_sigma!r}")


_MODELS: dict[str, Any] = {}


def _model(stem: str) -> Any:
    """Checkpoint loaded once per process (workers evaluate many views)."""
    from tactile_field_ros.model.checkpoint import load_checkpoint

    if stem not in _MODELS:
        model, _ = load_checkpoint(stem)
        model.eval()
        _MODELS[stem] = model
    return _MODELS[stem]


def _predict(stem: str, arrays: dict[str, np.ndarray], view: int, shape: tuple[int, int, int], exact: bool
             ) -> np.ndarray:
    from tactile_field_ros.model.predict import SourceCamera, predict_field

    model = _model(stem)
    img = arrays["images"][view]
    h, w = img.shape[1:]
    cam = SourceCamera(arrays["c2w"][view].astype(np.float64), arrays["intrinsics"][view].astype(np.float64), w, h)
    return predict_field(model, img, cam, shape, exact=exact)


def _evaluate_object(state: dict[str, Any], item: tuple[int, list[int]]) -> dict[str, Any]:
    """Metrics of every view of one held-out object for ours and the baseline (runs in a worker)."""
    import torch

    from tactile_field_ros.model.dataset import load_object

    if state["threads"]:
        torch.set_num_threads(state["threads"])
    index, views = item
    entry = state["entries"][index]
    arrays = load_object(state["root"], entry)
    gt = arrays["field"].astype(np.float32)
    shape = gt.shape
    taus = state["taus"]
    out: dict[str, Any] = {"id": entry["id"], "kind": entry["kind"], "per_view": {"ours": [], "photometric_only": []},
                           "predict_s": 0.0, "metrics_s": 0.0}
    for v in views:
        for method, stem in (("ours", state["ours"]), ("photometric_only", state["baseline"])):
            if stem is None:
                continue
            t0 = time.perf_counter()
            pred = _predict(stem, arrays, v, shape, state["exact"])
            if method == "photometric_only":
                pred = density_occupancy(pred, state["sigma"], _model(stem).config.gamma)
            t1 = time.perf_counter()
            out["per_view"][method].append(metrics_over_taus(pred, gt, taus))
            out["metrics_s"] += time.perf_counter() - t1
            out["predict_s"] += t1 - t0
            if v == views[0]:
                out.setdefault("first_view", {})[method] = pred.astype(np.float32)
    t1 = time.perf_counter()
    out["gt_occupancy"] = metrics_over_taus(geometry_occupancy(gt), gt, taus)
    out["metrics_s"] += time.perf_counter() - t1
    out["view0"] = {"index": views[0], "image": arrays["images"][views[0]].transpose(1, 2, 0),
                    "c2w": arrays["c2w"][views[0]], "intrinsics": arrays["intrinsics"][views[0]], "gt": gt}
    return out


def choose_occupancy_sigma(stem: str, root: str | os.PathLike[str], views_per_object: int = 4,
                           candidates: tuple[float, ...] = OCCUPANCY_SIGMA_CANDIDATES, exact: bool = False
                           ) -> tuple[float, dict[str, float]]:
    """The density level whose occupancy best matches the *training* objects' geometry (mean IoU, S > 0)."""
    from tactile_field_ros.evaluation import iou
    from tactile_field_ros.model.dataset import load_object, read_manifest

    manifest = read_manifest(root)
    entries = [o for o in manifest["objects"] if o["split"] == "train"]
    if not entries:
        raise ValidationError(f"dataset {root}: no training objects to choose the occupancy level on")
    model = _model(stem)
    scores = {c: [] for c in candidates}
    for entry in entries:
        arrays = load_object(root, entry)
        gt = arrays["field"].astype(np.float32) > 0
        n = arrays["images"].shape[0]
        for v in np.linspace(0, n - 1, min(views_per_object, n)).round().astype(int):
            pred = _predict(stem, arrays, int(v), gt.shape, exact)
            for c in candidates:
                scores[c].append(iou(density_occupancy(pred, c, model.config.gamma) > 0, gt))
    means = {f"{c:g}": float(np.mean(s)) for c, s in scores.items()}
    best = max(candidates, key=lambda c: np.mean(scores[c]))
    return float(best), means


def evaluate(checkpoint: str | os.PathLike[str], dataset: str | os.PathLike[str], out_dir: str | os.PathLike[str],
             params: EvalParams | None = None, *, progress: bool = True) -> dict[str, Any]:
    """Evaluate ours, the photometric-only baseline and gt occupancy; writes metrics.json + figures."""
    from tqdm import tqdm

    from tactile_field_ros.evaluation.plots import plot_metrics_vs_tau
    from tactile_field_ros.evaluation.qualitative import QualitativeRow, plot_qualitative
    from tactile_field_ros.field_io import save_field
    from tactile_field_ros.model.checkpoint import checkpoint_stem
    from tactile_field_ros.model.dataset import read_manifest
    from tactile_field_ros.synth.parallel import ordered_map
    from tactile_field_ros.types import VoxelGrid

    params = params or EvalParams()
    t_start = time.perf_counter()
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    ours = str(checkpoint_stem(str(checkpoint)))
    baseline = str(checkpoint_stem(params.baseline)) if params.baseline else None
    for name, stem in (("checkpoint", ours), ("baseline", baseline)):
        if stem is not None and not Path(stem + ".safetensors").is_file():
            raise ValidationError(f"{name}: no checkpoint at {stem}.safetensors")
    manifest = read_manifest(dataset)
    entries = [o for o in manifest["objects"] if o["split"] == "test"]
    if params.objects is not None:
        entries = entries[:params.objects]
    if not entries:
        raise ValidationError(f"dataset {dataset}: no held-out (test) objects")
    n_views = min(params.views, int(manifest["views"]))
    # evenly spread over the stored views (the evaluation sphere is ordered by elevation)
    views = sorted({int(v) for v in np.linspace(0, int(manifest["views"]) - 1, n_views).round()})
    n_views = len(views)

    sigma, sigma_scores = params.occupancy_sigma, {}
    t0 = time.perf_counter()
    if baseline is not None and sigma is None:
        sigma, sigma_scores = choose_occupancy_sigma(baseline, dataset, params.calibration_views, exact=params.exact)
    t_calib = time.perf_counter() - t0

    state = {"root": str(dataset), "entries": entries, "ours": ours, "baseline": baseline, "sigma": sigma,
             "taus": params.taus, "exact": params.exact, "threads": 1 if params.workers > 1 else 0}
    acc = MetricAccumulator(params.taus)
    per_object: dict[str, Any] = {}
    rows: list[QualitativeRow] = []
    predict_s = metrics_s = 0.0
    items = [(i, views) for i in range(len(entries))]
    for res in tqdm(ordered_map(_evaluate_object, items, state, min(params.workers, len(items))), total=len(items),
                    desc="evaluate", unit="obj", disable=not progress):
        obj_acc = MetricAccumulator(params.taus)
        for method, rows_m in res["per_view"].items():
            for per_tau in rows_m:
                acc.add(method, per_tau)
                obj_acc.add(method, per_tau)
        acc.add("gt_occupancy", res["gt_occupancy"], weight=len(views))
        obj_acc.add("gt_occupancy", res["gt_occupancy"])
        per_object[res["id"]] = {"kind": res["kind"], **{m: s["mean"] for m, s in obj_acc.summary().items()}}
        predict_s += res["predict_s"]
        metrics_s += res["metrics_s"]
        v0 = res["view0"]
        gt = v0["gt"]
        fields = {"ground truth": gt, **{m: f for m, f in res.get("first_view", {}).items()}}
        if len(rows) < params.qualitative_rows:
            rows.append(QualitativeRow(f"{res['id']}\nview {v0['index']}", v0["image"], v0["c2w"], v0["intrinsics"],
                                       fields))
        if params.field_files:
            meta = {"kind": res["kind"], "object_id": res["id"], "view": v0["index"], "dataset": str(dataset)}
            fdir = out / "fields" / res["id"]
            save_field(fdir / "gt.npz", VoxelGrid.unit_cube(gt), {**meta, "method": "gt"})
            save_field(fdir / "gt_occupancy.npz", VoxelGrid.unit_cube(geometry_occupancy(gt)),
                       {**meta, "method": "gt_occupancy"})
            for m, f in res.get("first_view", {}).items():
                save_field(fdir / f"{m}.npz", VoxelGrid.unit_cube(f), {**meta, "method": m})

    summary = acc.summary()
    figures = [str(plot_metrics_vs_tau({m: summary[m]["per_tau"] for m in METHODS if m in summary},
                                       out / "metrics_vs_tau.png",
                                       title=f"{len(entries)} held-out objects x {n_views} views"))]
    if rows:
        # voxels above the lowest tau only: a network's softplus density is never exactly 0, and at
        # min_value 0 the figure showed the shell of its faint haze filling the box instead of the field
        figures.append(str(plot_qualitative(rows, out / "qualitative.png", min_value=min(params.taus))))
    report: dict[str, Any] = {
        **json_ready(summary),
        "taus": list(params.taus),
        "table1": format_table1(summary),
        "objects": [e["id"] for e in entries],
        "views_per_object": n_views,
        "per_object": per_object,
        "checkpoints": {"ours": ours, "photometric_only": baseline},
        "occupancy": {"sigma_threshold": sigma, "chosen_on": "training objects (mean IoU of occupancy vs S > 0)",
                      "candidates_mean_iou": sigma_scores},
        "params": {k: v for k, v in asdict(params).items() if k != "extra"} | params.extra,
        "timing_s": {"total": round(time.perf_counter() - t_start, 2), "occupancy_level": round(t_calib, 2),
                     "predict_cpu": round(predict_s, 2), "metrics_cpu": round(metrics_s, 2),
                     "workers": params.workers},
        "figures": figures,
    }
    if "ours" in summary and "photometric_only" in summary:
        report["ratios_vs_photometric_only"] = ratios(summary)
    (out / "metrics.json").write_text(json.dumps(report, indent=2))
    return report
