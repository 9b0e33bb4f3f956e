# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The demo's inference half: predict fields from single images, score them, and plan through them."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.field_io import load_field, save_field
from tactile_field_ros.fusion import UnitCubeTransform
from tactile_field_ros.types import VoxelGrid
from tactile_field_ros_nodes.field_predictor import DEFAULT_CHECKPOINT
from tactile_field_ros_nodes.jobs.fuse import recording_metadata


def _say(msg: str) -> None:
    print(msg, flush=True)


def _fmt(value: float | None) -> str:
    return "n/a" if value is None else f"{value:.2f}"


def _transform(meta: dict[str, Any]) -> UnitCubeTransform:
    return UnitCubeTransform(np.asarray(meta["unit_cube_center_m"]), float(meta["unit_cube_scale_per_m"]))


def shipped_held_out_summary(checkpoint: Path = DEFAULT_CHECKPOINT) -> str:
    """One line on how the shipped model scores on its held-out objects, from the report shipped beside it.

    The demo's own objects are few and drawn from the training designs; a user judging the model needs the
    held-out figures it was shipped with, and the photometric-only baseline's beside them.
    """
    import json

    report_path = checkpoint.parent / "evaluation" / "metrics.json"
    if not report_path.is_file():
        return f"no held-out report beside the shipped model ({report_path} is missing)"
    report = json.loads(report_path.read_text())
    cells = []
    for method in ("ours", "photometric_only", "gt_occupancy"):
        if method in report:
            m = report[method]["mean"]
            cells.append(f"{method} IoU {m['iou']:.3f} / Chamfer {m['chamfer']:.3f} / F1 {m['f1']:.3f}")
    return (f"shipped model on {len(report['objects'])} held-out objects x {report['views_per_object']} views "
            f"(tau-averaged): " + "; ".join(cells))


def prediction_stage(recordings: list[Path], field_files: list[Path], out: Path, s: Any) -> dict[str, Any]:
    """Predict each object's field from one segmented view with the shipped model; metrics over tau."""
    from tactile_field_ros.evaluation import mean_over_taus, metrics_over_taus
    from tactile_field_ros.evaluation.plots import plot_field, plot_metrics_vs_tau
    from tactile_field_ros.model.checkpoint import load_checkpoint
    from tactile_field_ros.model.predict import SourceCamera, predict_field
    from tactile_field_ros_nodes.jobs.dataset_builder import rendered_views

    out.mkdir(parents=True, exist_ok=True)
    model, _ = load_checkpoint(DEFAULT_CHECKPOINT)
    _say(f"      {shipped_held_out_summary()}")
    size = int(model.config.image_size)
    results: dict[str, Any] = {}
    for rec, ffile in zip(recordings, field_files):
        gt, meta = load_field(ffile)
        rmeta = recording_metadata(rec)
        # One segmented evaluation-sphere render (the paper scores NeRF renders of the object).
        images, c2w, ks = rendered_views(rmeta, _transform(meta), 1, size, seed=s.seed)
        image = images[0].transpose(1, 2, 0)
        camera = SourceCamera(c2w[0], ks[0], size, size)
        values = predict_field(model, image, camera, gt.shape)
        pred = VoxelGrid.unit_cube(values, gt.frame_id, gt.stamp)
        save_field(out / f"{rec.stem}.npz", pred, {"method": "ours", "kind": meta.get("kind"), "source": str(rec)})
        # Scatter the smallest scored superlevel set, not every voxel above the network's near-zero floor,
        # and the truth beside it on the same threshold, so the figure shows what the metrics score.
        shown = min(s.taus)
        plot_field(pred, out / f"{rec.stem}.png", title=f"predicted S(x) > {shown}: {rec.stem}", min_value=shown)
        plot_field(gt, out / f"{rec.stem}_truth.png", title=f"ground truth S(x) > {shown}: {rec.stem}",
                   min_value=shown)
        per_tau = metrics_over_taus(pred.values, gt.values, s.taus)
        results[rec.stem] = {"per_tau": per_tau, "mean": mean_over_taus(per_tau), "kind": meta.get("kind")}
        m = results[rec.stem]["mean"]
        _say(f"      {rec.stem}: IoU {m['iou']:.3f}, Chamfer {m['chamfer']:.3f}, F1@0.05 {m['f1']:.3f} "
             f"(mean over {len(s.taus)} taus)")
    plot_metrics_vs_tau({name: r["per_tau"] for name, r in results.items()}, out / "metrics_vs_tau.png",
                        title="demo objects: predicted vs ground truth")
    _say(f"[4/5] predicted {len(results)} fields from single images with the shipped model ({out})")
    return results


def planning_stage(field_files: list[Path], prediction_dir: Path, out: Path, s: Any) -> dict[str, Any]:
    """RRT* through each predicted field (the paper's circle trials), success judged on the ground truth."""
    from tactile_field_ros.planning import planning_trials, summarize_trials
    from tactile_field_ros.planning.figures import plot_paths

    out.mkdir(parents=True, exist_ok=True)
    results: dict[str, Any] = {}
    for ffile in field_files:
        gt, meta = load_field(ffile)
        pred, _ = load_field(prediction_dir / ffile.name)
        kind = meta.get("kind", "heavy")
        entry, paths = {}, {}
        for tau in s.planning_taus:
            trials = planning_trials(pred, gt, tau, kind, n_trials=2, seed=s.seed, time_limit=s.plan_time_s,
                                     keep_points=True)
            entry[str(tau)] = summarize_trials(trials)
            paths.update({f"tau={tau} trial {t.trial} ({'ok' if t.success else 'hits GT'})": t.points
                          for t in trials if t.planned})
        plot_paths(pred, paths, out / f"paths_{ffile.stem}.png", z=-0.8 if kind == "plant" else 0.0,
                   tau=s.planning_taus[0], title=f"RRT* through the predicted field: {ffile.stem}")
        results[ffile.stem] = entry
        cells = ", ".join(f"tau={t}: length {_fmt(e['len'])}, success {_fmt(e['suc'])}" for t, e in entry.items())
        _say(f"      {ffile.stem} ({kind}): {cells}")
    _say(f"[5/5] planned through the predicted fields ({out})")
    return results
