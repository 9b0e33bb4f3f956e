# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Cheap training ground truth (``jobs.cheap_truth``) against the full route (record -> fuse), object by object.

Both routes start from the same :class:`CapturePlan` (same presses, same simulated mocap). Full:
the whole capture recorded to MCAP (``jobs.capture.record_stream``, tactile images rendered) and
fused by ``jobs.fuse.fuse_recording`` with the classical estimator. Cheap: the plan's true 24x32
pressures through the shipped estimator error model, fused by the same tactile_fusion node. The
reference is the full route, measured in the same run on the same plan.

Figures per object and in total (voxels of the two 100^3 fields, normalized cube):

* IoU(tau) = |{S_cheap > tau} & {S_full > tau}| / |{S_cheap > tau} | {S_full > tau}| for tau in
  0.05, 0.1, 0.3 (1.0 when both sets are empty); goal >= 0.8 each. The total pools the voxels of
  all objects (intersections and unions summed), so an object with a large contact counts more.
* touched-level MAE = mean over voxels where S_cheap > CONTACT_EPS or S_full > CONTACT_EPS
  (``model.losses.CONTACT_EPS`` = 0.02: a touched voxel) of |S_cheap - S_full|; goal <= 0.05. The
  total pools those voxels over all objects.
* seconds (route after the shared plan; plan time reported apart) and bytes written per route
  (full: the MCAP recording + field file; cheap: the field file), and the speed ratio full / cheap.

Per-object results are cached under ``data/cheap_ground_truth/bench/`` (``<name>.full.json`` for the
full route, ``<name>.<mode>.json`` per cheap mode; delete a file to redo it); an interrupted run
resumes, and a second ``--mode`` reuses the full route's fields. Recordings are deleted once fused
(their size is kept). ``--mode median`` fuses the error model's conditional medians instead of
seeded draws: no sampling noise of its own.

Run:   nice -n 10 python bench/cheap_ground_truth.py [--objects 12] [--seed 200] [--gelsight-frames 2000]
                                                  [--mode sampled|median] [--workers 2]
Model: nice -n 10 python bench/cheap_ground_truth.py --measure-error-model   (re-measures the shipped JSON on
       objects 300..308, disjoint from the bench's 200..211)
"""

from __future__ import annotations

import argparse
import json
import os
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import replace
from pathlib import Path

import numpy as np

from tactile_field_ros.model.losses import CONTACT_EPS
from tactile_field_ros.sensors.estimator_error import DEFAULT_MODEL_PATH, load_error_model
from tactile_field_ros.synth.capture import CaptureConfig, capture_events, plan_capture
from tactile_field_ros.synth.objects import iter_objects
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.jobs.cheap_truth import cheap_truth_field, measure_error_model

TAUS = (0.05, 0.1, 0.3)
IOU_GOAL = 0.8
MAE_GOAL = 0.05
ROOT = Path(__file__).resolve().parent.parent
DEFAULT_DIR = ROOT / "data" / "cheap_ground_truth"
CALIBRATION_RECIPE = "record_synthetic_ball_session(path) (40 presses, seed 0) -> calibrate_from_recording"


def capture_config(frames: int) -> CaptureConfig:
    """The shipped dataset's capture recipe (scripts/train_tiny.sh): 40 views of 128x96, ``frames`` GelSight frames."""
    return CaptureConfig(views=40, image_width=128, image_height=96, gelsight_frames=frames)


def calibration_file(folder: Path) -> Path:
    """The classical estimator's calibration from a simulated ball session (made once, as train_tiny.sh makes it)."""
    from tactile_field_ros_nodes.jobs.calibrate_gelsight import calibrate_from_recording, record_synthetic_ball_session

    out = folder / "gelsight_calibration.safetensors"
    if not out.exists():
        rec = folder / "calibration_ball.mcap"
        if not rec.exists():
            record_synthetic_ball_session(rec)
        calibrate_from_recording(rec, out)
    return out


def compare_fields(cheap: np.ndarray, full: np.ndarray) -> dict:
    """Intersection/union counts per tau and the touched-level absolute error sum (see the module docstring)."""
    out: dict = {}
    for tau in TAUS:
        a, b = cheap > tau, full > tau
        out[f"inter_{tau}"] = int(np.count_nonzero(a & b))
        out[f"union_{tau}"] = int(np.count_nonzero(a | b))
    touched = (cheap > CONTACT_EPS) | (full > CONTACT_EPS)
    out["touched_voxels"] = int(touched.sum())
    out["abs_err_sum"] = float(np.abs(cheap[touched].astype(np.float64) - full[touched]).sum())
    return out


def iou(inter: int, union: int) -> float:
    """IoU of two sets from their counts (two empty sets agree: 1)."""
    return 1.0 if union == 0 else inter / union


FULL_KEYS = ("full_s", "full_record_s", "full_bytes", "full_frames_fused")


def full_route(job: dict, plan) -> tuple[dict, np.ndarray]:
    """The full route's figures and field for one object: cached (``<name>.full.json`` + its field file) or run."""
    from tactile_field_ros.field_io import load_field
    from tactile_field_ros_nodes.jobs.capture import record_stream
    from tactile_field_ros_nodes.jobs.fuse import fuse_recording, save_fused_field

    folder, name = Path(job["folder"]), plan.obj.name
    cache, field_path = folder / "bench" / f"{name}.full.json", folder / "fields" / f"{name}_full.npz"
    if cache.exists() and field_path.exists():
        return json.loads(cache.read_text()), np.asarray(load_field(field_path)[0].values)
    rec = folder / "recordings" / f"{name}.mcap"
    rec.unlink(missing_ok=True)
    t0 = time.perf_counter()
    record_stream(capture_events(plan), rec, plan.metadata(), overwrite=True)
    t_record = time.perf_counter() - t0
    try:
        full = fuse_recording(rec, calibration=job["calibration"], grid_size=job["grid"], progress=False)
    except ValidationError as exc:  # e.g. a light ball rolled off every press: no truth to compare against
        rec.unlink()
        return {"skipped": str(exc).replace(str(rec), name)}, None
    full_path = save_fused_field(full, folder / "fields" / f"{name}_full", picture=False)
    record = {"full_s": time.perf_counter() - t0, "full_record_s": t_record,
              "full_bytes": rec.stat().st_size + full_path.stat().st_size,
              "full_frames_fused": full.fusion.frames_fused}
    rec.unlink()
    cache.parent.mkdir(parents=True, exist_ok=True)
    cache.write_text(json.dumps(record, indent=1))
    return record, full.field.grid.values


def run_object(job: dict) -> dict:
    """Both routes on one object's plan; the per-object record (also written to the cache)."""
    from tactile_field_ros_nodes.jobs.fuse import save_fused_field

    obj, mode = job["obj"], job["mode"]
    folder = Path(job["folder"])
    cfg = replace(capture_config(job["frames"]), seed=job["seed"])
    t0 = time.perf_counter()
    plan = plan_capture(obj, cfg)
    t_plan = time.perf_counter() - t0
    full_record, full_values = full_route(job, plan)

    t0 = time.perf_counter()
    seed = job["seed"] if mode == "sampled" else None
    cheap, cheap_error = None, ""
    try:
        cheap = cheap_truth_field(plan, model=load_error_model(job["model"]), seed=seed, grid_size=job["grid"])
    except ValidationError as exc:
        cheap_error = f"cheap route: {exc}"
    if full_values is None or cheap is None:
        record = {"name": obj.name, "kind": obj.kind, "seed": job["seed"], "mode": mode,
                  "skipped": full_record.get("skipped") or cheap_error,
                  "cheap_frames_fused": cheap.fusion.frames_fused if cheap is not None else 0}
        _write_cache(folder, obj.name, mode, record)
        return record
    suffix = "_cheap" if mode == "sampled" else f"_cheap_{mode}"
    cheap_path = save_fused_field(cheap, folder / "fields" / f"{obj.name}{suffix}", picture=False)
    t_cheap = time.perf_counter() - t0

    record = {"name": obj.name, "kind": obj.kind, "seed": job["seed"], "mode": mode, "presses": len(plan.presses),
              "frames": plan.gelsight_frame_count, "plan_s": t_plan, **full_record, "cheap_s": t_cheap,
              "cheap_bytes": cheap_path.stat().st_size, "cheap_frames_fused": cheap.fusion.frames_fused,
              **compare_fields(cheap.field.grid.values, full_values)}
    _write_cache(folder, obj.name, mode, record)
    return record


def _write_cache(folder: Path, name: str, mode: str, record: dict) -> None:
    cache = folder / "bench" / f"{name}.{mode}.json"
    cache.parent.mkdir(parents=True, exist_ok=True)
    cache.write_text(json.dumps(record, indent=1))


def print_row(r: dict) -> None:
    """One object's line of the table (a skipped object: why, and what the cheap route fused)."""
    if "skipped" in r:
        print(f"{r['name']:28s} SKIPPED, not in the totals: {r['skipped']} (cheap route fused "
              f"{r['cheap_frames_fused']} frames)", flush=True)
        return
    ious = " ".join(f"{iou(r[f'inter_{t}'], r[f'union_{t}']):6.3f}" for t in TAUS)
    mae = r["abs_err_sum"] / r["touched_voxels"] if r["touched_voxels"] else 0.0
    print(f"{r['name']:28s} {ious}  {mae:6.4f}  {r['plan_s']:5.1f} {r['full_s']:6.1f} {r['cheap_s']:6.1f} "
          f"{r['full_s'] / r['cheap_s']:6.1f}x  {r['full_bytes'] / 1e6:8.1f} {r['cheap_bytes'] / 1e6:6.2f}  "
          f"{r['full_frames_fused']:5d} {r['cheap_frames_fused']:5d}", flush=True)


def print_total(rows: list[dict]) -> None:
    """Pooled figures and met / not met per goal, over the objects both routes fused."""
    skipped = [r["name"] for r in rows if "skipped" in r]
    rows = [r for r in rows if "skipped" not in r]
    if skipped:
        print(f"{len(skipped)} object(s) skipped, not in the totals: {', '.join(skipped)}")
    ious = {t: iou(sum(r[f"inter_{t}"] for r in rows), sum(r[f"union_{t}"] for r in rows)) for t in TAUS}
    mae = sum(r["abs_err_sum"] for r in rows) / max(sum(r["touched_voxels"] for r in rows), 1)
    full_s, cheap_s = sum(r["full_s"] for r in rows), sum(r["cheap_s"] for r in rows)
    plan_s = sum(r["plan_s"] for r in rows)
    n = len(rows)
    print(f"{'TOTAL (' + str(n) + ' objects)':28s} " + " ".join(f"{ious[t]:6.3f}" for t in TAUS)
          + f"  {mae:6.4f}  {plan_s / n:5.1f} {full_s / n:6.1f} {cheap_s / n:6.1f} {full_s / cheap_s:6.1f}x  "
          f"{sum(r['full_bytes'] for r in rows) / n / 1e6:8.1f} {sum(r['cheap_bytes'] for r in rows) / n / 1e6:6.2f}"
          "  (per object: mean)")
    print(f"speed ratio incl. the shared plan: {(plan_s + full_s) / (plan_s + cheap_s):.1f}x; "
          f"bytes ratio: {sum(r['full_bytes'] for r in rows) / sum(r['cheap_bytes'] for r in rows):.0f}x")
    for t in TAUS:
        per_obj = min(iou(r[f"inter_{t}"], r[f"union_{t}"]) for r in rows)
        print(f"goal IoU(tau={t}) >= {IOU_GOAL}: pooled {ious[t]:.3f} -> {'MET' if ious[t] >= IOU_GOAL else 'NOT MET'}"
              f" (worst object {per_obj:.3f})")
    worst = max(r["abs_err_sum"] / max(r["touched_voxels"], 1) for r in rows)
    print(f"goal touched-level MAE <= {MAE_GOAL}: pooled {mae:.4f} -> {'MET' if mae <= MAE_GOAL else 'NOT MET'}"
          f" (worst object {worst:.4f})")


def measure(args: argparse.Namespace) -> None:
    """Re-measure the shipped error model on objects disjoint from the bench's."""
    calibration = calibration_file(args.dir)
    objs = list(iter_objects(args.model_objects, "all", args.model_seed))
    bench_seeds = set(range(args.seed, args.seed + args.objects))
    if bench_seeds & {o.seed for o in objs}:
        raise SystemExit("--model-seed: the error-model objects overlap the bench's objects")
    t0 = time.perf_counter()
    cfg = replace(capture_config(args.gelsight_frames), views=1, image_width=64, image_height=48)  # views unused
    model = measure_error_model(objs, calibration, cfg, [o.seed for o in objs], CALIBRATION_RECIPE)
    out = model.save(args.model_out)
    print(f"measured on {len(objs)} objects ({model.summary['presses']} presses, {model.summary['frames']} frames) "
          f"in {time.perf_counter() - t0:.0f} s -> {out}")
    print(json.dumps({k: model.summary[k] for k in ("missed_contact_rate_live_frames",
                                                    "residual_lag1_correlation", "mean_response_monotone")}))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", type=int, default=12)
    ap.add_argument("--seed", type=int, default=200, help="object i is iter_objects(..., 'all', seed)[i]")
    ap.add_argument("--gelsight-frames", type=int, default=2000)
    ap.add_argument("--grid", type=int, default=100)
    ap.add_argument("--workers", type=int, default=1, help="objects in parallel (processes)")
    ap.add_argument("--dir", type=Path, default=DEFAULT_DIR)
    ap.add_argument("--model", type=Path, default=DEFAULT_MODEL_PATH, help="error model the cheap route samples")
    ap.add_argument("--mode", choices=("sampled", "median"), default="sampled",
                    help="cheap route: seeded draws of the error model, or its conditional medians (seed=None)")
    ap.add_argument("--measure-error-model", action="store_true", help="re-measure the error model, then stop")
    ap.add_argument("--model-objects", type=int, default=9)
    ap.add_argument("--model-seed", type=int, default=300)
    ap.add_argument("--model-out", type=Path, default=DEFAULT_MODEL_PATH)
    args = ap.parse_args()
    args.dir.mkdir(parents=True, exist_ok=True)
    if args.measure_error_model:
        measure(args)
        return
    calibration = calibration_file(args.dir)
    jobs, rows = [], []
    for obj in iter_objects(args.objects, "all", args.seed):
        cache = args.dir / "bench" / f"{obj.name}.{args.mode}.json"
        if cache.exists():
            rows.append(json.loads(cache.read_text()))
            continue
        jobs.append({"obj": obj, "seed": obj.seed, "mode": args.mode, "folder": str(args.dir),
                     "frames": args.gelsight_frames, "grid": args.grid, "calibration": str(calibration),
                     "model": str(args.model)})
    print(f"{len(rows)} cached, {len(jobs)} to run ({args.gelsight_frames} GelSight frames, {args.grid}^3, "
          f"model {args.model.name}, cheap route {args.mode}, {os.cpu_count()} cores)")
    print(f"{'object':28s} " + " ".join(f"IoU{t:<3}" for t in TAUS) + "  MAE_t   plan  full_s cheap_s speed  "
          "full_MB cheap_MB fused_full/cheap")
    for r in rows:
        print_row(r)
    if args.workers > 1:
        with ProcessPoolExecutor(args.workers) as pool:
            for r in pool.map(run_object, jobs):
                rows.append(r)
                print_row(r)
    else:
        for job in jobs:
            r = run_object(job)
            rows.append(r)
            print_row(r)
    print_total(rows)


if __name__ == "__main__":
    main()
