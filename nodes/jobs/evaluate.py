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

Scene-background inputs (``EvalParams.scene_segmentation``): a live camera sees the object on its table,
not on white. For held-out objects that name their synthetic object (kind, seed, design), each input view is
rendered again on its table at a camera's 4:3 size (``scene_size``), segmented as the field predictor does
(``tactile_field_ros.sensors.segmentation``, the object's box and the view's pose), whitened, resized to the
network's input and predicted from by ours: rows ``ours_scene`` (segmented) and ``ours_scene_raw`` (the scene
as it is), beside ``ours`` (the white-background view), with the masks' IoU against the renderer's silhouettes.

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

from tactile_field_ros.evaluation import metrics_over_taus
from tactile_field_ros.evaluation.report import (
    EVAL_TAUS,
    OCCUPANCY_SIGMA_CANDIDATES,
    MetricAccumulator,
    density_occupancy,
    format_scene_table,
    format_table1,
    geometry_occupancy,
    json_ready,
    ratios,
)
from tactile_field_ros.types import ValidationError
from tactile_field_ros_nodes.share import model_weights_dir

WEIGHTS_DIR = model_weights_dir()
DEFAULT_OURS = WEIGHTS_DIR / "tiny_tactile"
DEFAULT_BASELINE = WEIGHTS_DIR / "tiny_photometric_only"
METHODS = ("ours", "photometric_only", "gt_occupancy")
SCENE_METHODS = ("ours_scene", "ours_scene_raw")
SCENE_SEGMENTATIONS = ("none", "grabcut", "depth", "depth_grabcut")
#: the dataset splits an evaluation may score, and how its figures name them
SPLIT_NAMES = {"validation": "validation", "test": "held-out"}
EVAL_SPLITS = tuple(SPLIT_NAMES)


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
    split: str = "test"  # "validation" while choosing a recipe; "test" (held out) once per shipped model
    qualitative_rows: int = 8
    field_files: bool = True
    scene_segmentation: str = "grabcut"  # scene-background rows (synthetic held-out objects); SCENE_SEGMENTATIONS
    scene_size: tuple[int, int] = (320, 240)  # width, height of the scene renders (the camera's 4:3)
    extra: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        for name in ("views", "workers", "calibration_views"):
            v = getattr(self, name)
            if not isinstance(v, int) or v < 1:
                raise ValidationError(f"{name}: must be a positive integer, got {v!r}")
        if not self.taus:
            raise ValidationError("taus: need at least one threshold")
        if self.split not in EVAL_SPLITS:
            raise ValidationError(f"split: expected one of {EVAL_SPLITS}, got {self.split!r}")
        self.taus = tuple(float(t) for t in self.taus)
        if self.scene_segmentation not in SCENE_SEGMENTATIONS:
            raise ValidationError(f"scene_segmentation: expected one of {SCENE_SEGMENTATIONS}, "
                                  f"got {self.scene_segmentation!r}")
        if len(self.scene_size) != 2 or any(not isinstance(v, int) or not 16 <= v <= 4096 for v in self.scene_size):
            raise ValidationError(f"scene_size: expected (width, height) in [16, 4096], got {self.scene_size!r}")
        self.scene_size = tuple(self.scene_size)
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


def _predict(stem: str, arrays: dict[str, np.ndarray], view: int, shape: tuple[int, int, int], exact: bool,
             image: np.ndarray | None = None) -> np.ndarray:
    """The field predicted from a view (its stored image, or ``image``: (3, H, W) uint8 from the same camera)."""
    from tactile_field_ros.model.predict import SourceCamera, predict_field

    model = _model(stem)
    img = arrays["images"][view] if image is None else image
    h, w = img.shape[1:]
    cam = SourceCamera(arrays["c2w"][view].astype(np.float64), arrays["intrinsics"][view].astype(np.float64), w, h)
    return predict_field(model, img, cam, shape, exact=exact)


def synthetic_object(metadata: dict[str, Any]) -> Any:
    """The synthetic object a dataset entry was rendered from, or None (a real capture, a toy object)."""
    from tactile_field_ros.synth.objects import make_object

    if not all(k in metadata for k in ("kind", "seed", "design", "unit_cube_center_m", "unit_cube_scale_per_m")):
        return None
    return make_object(str(metadata["kind"]), int(metadata["seed"]), str(metadata["design"]))


def scene_inputs(obj: Any, metadata: dict[str, Any], c2w_unit: np.ndarray, k: np.ndarray, image_hw: tuple[int, int],
                 scene_size: tuple[int, int], segmentation: str, seed: list[int]
                 ) -> tuple[np.ndarray, np.ndarray, float]:
    """One dataset view rendered on its table and segmented: (segmented, raw) (3, H, W) uint8 inputs, mask IoU.

    The view's camera (unit-cube pose, intrinsics at the network's size) is put back in metres and
    rendered at ``scene_size`` with the object where its capture placed it on the table
    (``object_pose_world``, so the lighting is the stored view's; standing at the world origin when the
    entry does not say); the mask is scored against the renderer's silhouette.
    """
    import cv2

    from tactile_field_ros.fusion.grid import UnitCubeTransform
    from tactile_field_ros.geometry import Pose
    from tactile_field_ros.sensors import segmentation as seg
    from tactile_field_ros.synth.scene_depth import render_scene_frame
    from tactile_field_ros.types import CameraIntrinsics

    h, w = image_hw
    transform = UnitCubeTransform(np.asarray(metadata["unit_cube_center_m"], float),
                                  float(metadata["unit_cube_scale_per_m"]))
    c2o = np.array(c2w_unit, dtype=np.float64)
    c2o[:3, 3] = transform.to_metric(c2o[:3, 3][None])[0]
    intr = CameraIntrinsics(0, "camera_color_optical_frame", w, h, np.asarray(k, float)).scaled(*scene_size)
    place = metadata.get("object_pose_world")
    object_in_world = Pose.identity() if place is None else Pose(np.asarray(place["position"], float),
                                                                 np.asarray(place["orientation_xyzw"], float))
    frame = render_scene_frame(obj, intr, object_in_world @ Pose.from_matrix(c2o), object_in_world, seed=seed)
    box = seg.ObjectBox(*obj.bbox)
    if segmentation == "grabcut":
        mask = seg.grabcut_mask(frame.rgb, box, frame.camera_in_object, frame.k)
    elif segmentation == "depth":
        mask = seg.depth_mask(frame.depth_mm, box, frame.camera_in_object, frame.k)
    else:
        mask = seg.depth_grabcut_mask(frame.rgb, frame.depth_mm, box, frame.camera_in_object, frame.k)
    if mask is None:  # the box is not wholly in front of the camera: nothing to segment with
        mask = np.zeros(frame.silhouette.shape, bool)

    def to_input(rgb: np.ndarray) -> np.ndarray:
        return cv2.resize(rgb, (w, h), interpolation=cv2.INTER_AREA).transpose(2, 0, 1).copy()

    return to_input(seg.whiten(frame.rgb, mask)), to_input(frame.rgb), seg.mask_iou(mask, frame.silhouette)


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
                           "predict_s": 0.0, "metrics_s": 0.0, "scene_s": 0.0, "mask_iou": []}
    obj = synthetic_object(entry.get("metadata", {})) if state["scene"] != "none" else None
    if obj is not None:
        out["per_view"].update({m: [] for m in SCENE_METHODS})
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
        if obj is not None:
            t0 = time.perf_counter()
            segmented, raw, mask_iou = scene_inputs(obj, entry["metadata"], arrays["c2w"][v], arrays["intrinsics"][v],
                                                    arrays["images"].shape[2:], state["scene_size"], state["scene"],
                                                    [int(entry["metadata"]["seed"]), v])
            out["mask_iou"].append(mask_iou)
            out["scene_s"] += time.perf_counter() - t0
            for method, image in (("ours_scene", segmented), ("ours_scene_raw", raw)):
                t0 = time.perf_counter()
                pred = _predict(state["ours"], arrays, v, shape, state["exact"], image=image)
                t1 = time.perf_counter()
                out["per_view"][method].append(metrics_over_taus(pred, gt, taus))
                out["metrics_s"] += time.perf_counter() - t1
                out["predict_s"] += t1 - t0
    t1 = time.perf_counter()
    out["gt_occupancy"] = metrics_over_taus(geometry_occupancy(gt), gt, taus)
    out["metrics_s"] += time.perf_counter() - t1
    out["view0"] = {"index": views[0], "image": arrays["images"][views[0]].transpose(1, 2, 0),
                    "c2w": arrays["c2w"][views[0]], "intrinsics": arrays["intrinsics"][views[0]], "gt": gt}
    return out


def scene_report(summary: dict[str, Any], params: EvalParams, mask_ious: list[float], scene_objects: int,
                 objects: int, seconds: float) -> dict[str, Any]:
    """What the scene-background rows measured, or why there are none."""
    if params.scene_segmentation == "none":
        return {"skipped": "scene_segmentation: none"}
    if scene_objects == 0:
        return {"skipped": "no held-out object names its synthetic object (kind, seed, design) to render a scene of"}
    ious = np.asarray(mask_ious)
    return {"segmentation": params.scene_segmentation, "scene_size": list(params.scene_size),
            "objects": scene_objects, "of_objects": objects, "table": format_scene_table(summary),
            "mask_iou": {"mean": float(ious.mean()), "min": float(ious.min()), "frames": int(ious.size)},
            "render_and_segment_ms_per_view": round(1000.0 * seconds / max(ious.size, 1), 1)}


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
    entries = [o for o in manifest["objects"] if o["split"] == params.split]
    if params.objects is not None:
        entries = entries[:params.objects]
    if not entries:
        raise ValidationError(f"dataset {dataset}: no {params.split} objects")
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
             "taus": params.taus, "exact": params.exact, "threads": 1 if params.workers > 1 else 0,
             "scene": params.scene_segmentation, "scene_size": params.scene_size}
    acc = MetricAccumulator(params.taus)
    per_object: dict[str, Any] = {}
    rows: list[QualitativeRow] = []
    predict_s = metrics_s = scene_s = 0.0
    mask_ious: list[float] = []
    scene_objects = 0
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
        scene_s += res["scene_s"]
        mask_ious += res["mask_iou"]
        scene_objects += bool(res["mask_iou"])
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
                                       title=f"{len(entries)} {SPLIT_NAMES[params.split]} objects x {n_views} views"))]
    if rows:
        # voxels above the lowest tau only: a network's softplus density is never exactly 0, and at
        # min_value 0 the figure showed the shell of its faint haze filling the box instead of the field
        figures.append(str(plot_qualitative(rows, out / "qualitative.png", min_value=min(params.taus))))
    report: dict[str, Any] = {
        **json_ready(summary),
        "taus": list(params.taus),
        "table1": format_table1(summary),
        "split": params.split,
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
    report["scene_inputs"] = scene_report(summary, params, mask_ious, scene_objects, len(entries), scene_s)
    report["timing_s"]["scene_render_segment_cpu"] = round(scene_s, 2)
    (out / "metrics.json").write_text(json.dumps(report, indent=2))
    return report
