# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The learnability ladder, rung 1: whether the tiny network can fit one object seen from one view at all.

Before tuning for held-out objects, the network must be able to memorize one: ``tiny`` is trained from
scratch with the full loss on a single (object, view) sample (a heavy object, view 0) and scored against that
same object's ground truth (train = test), at checkpoints along the way. Figures: the tau-averaged IoU /
Chamfer / F1 over ``EVAL_TAUS`` (``metrics_over_taus`` on ``predict_field``'s object-frame grid, as
``tactile-field evaluate`` computes them) and the mean predicted level on the touched voxels (S > the wMSE's
contact threshold) beside the ground truth's, and on the untouched surface, inside and outside (the regions
of ``bench/contact_levels.py``). Goal: IoU >= 0.7 and touched-level error <= 0.05 within the steps that 10
minutes of 2 unloaded cores give (``PROBE_STEPS``).

Variants test what might cap the fit, each one change against ``base`` (the shipped recipe from scratch):
``planes64`` (64^2 triplanes from the same 16^2 tokens: ``triplane_upsample: 4``), ``iou_taus_to_0.9`` (the
soft IoU over ``EVAL_TAUS`` instead of thresholds that stop at 0.65), ``voxels_x4`` (4x the voxel samples
per step), ``combined`` (all three), ``combined_32`` (the last two on 32^2 planes: does combined need the 64^2
ones?) and ``steps_x2`` (twice the budget: is it the optimization that is short?). Four more build on
``combined``: ``object_frame`` (triplanes in the object frame, ``network_frame: object``, so the evaluation
grid is the network grid and nothing is resampled), ``combined_wmse_x4`` (the wMSE weighted 4x: is the
touched level short because the soft IoU outweighs the term that sets it?), ``object_frame_wmse_x4`` (both)
and ``object_frame_decoder64`` (the object frame with a decoder twice as wide). ``--seed`` reruns any of
them with another training seed (into another ``--out``).

Everything is built with the package's own commands and cached under ``data/learnability/`` (idempotent: a
stage whose output exists is skipped); training goes through ``train()`` and resumes from its last checkpoint,
and scores are cached per checkpoint, so an interrupted run continues where it stopped. Writes
OUT/ablation.json, OUT/learning_curve.png (IoU against steps per variant) and one folder per variant.
Budget runs in steps, not minutes: on a shared machine minutes say nothing; the step rate of each run is
printed beside the load average.

Usage: nice -n 10 python bench/learnability.py [--steps 1359] [--every 200] [--variants base planes64 ...]
       [--out runs/learnability] [--data data/learnability] [--time-steps 30]
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import time
from pathlib import Path
from typing import Any

import numpy as np
from scipy.ndimage import binary_erosion

from tactile_field_ros.evaluation import mean_over_taus, metrics_over_taus
from tactile_field_ros.evaluation.report import EVAL_TAUS
from tactile_field_ros.model.checkpoint import load_checkpoint
from tactile_field_ros.model.dataset import load_object, read_manifest
from tactile_field_ros.model.losses import CONTACT_EPS
from tactile_field_ros.model.predict import SourceCamera, predict_field
from tactile_field_ros.model.training import load_train_config, train

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "tactile_field_ros/model/configs"
#: The reference probe: tiny from scratch, full loss, one (object, view) sample a step, 10 min of 2 unloaded cores.
PROBE_STEPS = 1359
GOAL_IOU = 0.7
GOAL_LEVEL_ERROR = 0.05
#: The rung's object: a heavy one (rigid parts, high touched levels), its first view as the only input.
OBJECT_KIND, OBJECT_SEED, SOURCE_VIEW = "heavy", 0, 0
#: The shipped capture recipe (scripts/train_tiny.sh), on one object: a modest press campaign.
CAPTURE = {"views": 40, "gelsight_frames": 2000, "width": 128, "height": 96, "rendered_views": 120}
#: Object voxels within this many voxels of the boundary are the surface (bench/contact_levels.py's regions).
SURFACE_VOXELS = 2


def _command(args: list[str], log: Path) -> None:
    """Run one ``tactile-field`` subcommand (niced), its output in ``log``; a failure stops the bench."""
    with log.open("w") as f:
        done = subprocess.run(["nice", "-n", "10", "tactile-field", *args], stdout=f, stderr=subprocess.STDOUT)
    if done.returncode:
        raise SystemExit(f"tactile-field {args[0]} failed (exit {done.returncode}); see {log}")


def build_data(data: Path) -> Path:
    """Recording -> GelSight calibration -> one-object dataset (all in the training split); the dataset dir."""
    rec_dir, dataset = data / "recordings", data / "dataset"
    cal = data / "gelsight_calibration.safetensors"
    rec_dir.mkdir(parents=True, exist_ok=True)
    recordings = sorted(rec_dir.glob(f"{OBJECT_KIND}-*.mcap"))
    if not recordings:
        _command(["synth", "--objects", "1", "--kind", OBJECT_KIND, "--seed", str(OBJECT_SEED), "--out", str(rec_dir),
                  "--views", str(CAPTURE["views"]), "--gelsight-frames", str(CAPTURE["gelsight_frames"]),
                  "--width", str(CAPTURE["width"]), "--height", str(CAPTURE["height"]), "--no-sheet", "--quiet"],
                 data / "synth.log")
        recordings = sorted(rec_dir.glob(f"{OBJECT_KIND}-*.mcap"))
    if len(recordings) != 1:
        raise SystemExit(f"{rec_dir}: expected one {OBJECT_KIND} recording, found {len(recordings)}")
    if not cal.is_file():
        _command(["calibrate-gelsight", "--synthetic-ball", str(data / "calibration_ball.mcap"), "--out", str(cal),
                  "--overwrite"], data / "calibrate.log")
    if not (dataset / "manifest.json").is_file():
        _command(["build-dataset", str(recordings[0]), "--out", str(dataset), "--views", str(CAPTURE["rendered_views"]),
                  "--calibration", str(cal), "--test-objects", "0", "--quiet"], data / "build.log")
    return dataset


def base_config(dataset: Path, out_dir: Path, steps: int, every: int) -> dict[str, Any]:
    """The shipped recipe from scratch on the one sample, a cosine over ``steps``.

    Ours' loss and voxel sampling (tiny_tactile.yaml) with the from-scratch network, rates and warm-up of
    tiny_photometric_only.yaml (ours itself fine-tunes that run; here nothing is pretrained).
    """
    ours = load_train_config(CONFIGS / "tiny_tactile.yaml")
    scratch = load_train_config(CONFIGS / "tiny_photometric_only.yaml")
    keep = ("mode", "lr", "lr_min", "betas", "loss", "side_views", "patch_size", "render_res_min", "render_res_max",
            "bg_color", "voxel_samples", "object_fraction", "contact_fraction", "amp", "seed")
    cfg = {k: getattr(ours, k) for k in keep}
    cfg.update(model=scratch.model, lr_multipliers=scratch.lr_multipliers, warmup_steps=scratch.warmup_steps,
               freeze=[], init=None)
    cfg.update(dataset=str(dataset), out_dir=str(out_dir), views=[SOURCE_VIEW], batch_size=1, epochs=steps,
               lr_schedule="steps", max_minutes=None, checkpoint_every=every, keep_checkpoints=True, resume=True,
               device="cpu", num_threads=1, progress=False, log_every=10, name="final")
    return cfg


def variants(base: dict[str, Any]) -> dict[str, dict[str, Any]]:
    """Each variant as the overrides of ``base`` it makes (one change each, then all of them)."""
    planes64 = {"model": {**base["model"], "triplane_upsample": 4}}
    taus = {"loss": {**base["loss"], "taus": list(EVAL_TAUS)}}
    voxels = {"voxel_samples": 4 * int(base["voxel_samples"])}
    combined = {**planes64, **taus, **voxels}
    object_frame = {**combined, "model": {**combined["model"], "network_frame": "object"}}
    wmse_x4 = {"loss": {**combined["loss"], "lambda1": 4 * float(base["loss"]["lambda1"])}}
    return {"base": {}, "planes64": planes64, "iou_taus_to_0.9": taus, "voxels_x4": voxels,
            "combined": combined, "combined_32": {**taus, **voxels},
            "steps_x2": {"epochs": 2 * int(base["epochs"])},
            "combined_wmse_x4": {**combined, **wmse_x4},
            "object_frame": object_frame, "object_frame_wmse_x4": {**object_frame, **wmse_x4},
            "object_frame_decoder64": {**object_frame, "model": {**object_frame["model"], "decoder_hidden": 64}}}


def region_masks(gt: np.ndarray) -> dict[str, np.ndarray]:
    """Touched voxels, the untouched surface, the untouched inside and the outside of the ground truth."""
    obj, touched = gt > 0, gt > CONTACT_EPS
    inner = binary_erosion(obj, iterations=SURFACE_VOXELS)
    return {"touched": touched, "surface": obj & ~inner & ~touched, "inside": inner & ~touched, "outside": ~obj}


def score(stem: Path, arrays: dict[str, np.ndarray], view: int, exact: bool = False) -> dict[str, Any]:
    """Tau-averaged metrics and region levels of a checkpoint's prediction from ``view`` against its truth.

    ``exact=False`` is ``tactile-field evaluate``'s default (the network-frame grid trilinearly resampled to the
    object frame); ``exact=True`` is its ``--exact`` (every object-frame voxel centre queried).
    """
    model, meta = load_checkpoint(stem)
    gt = arrays["field"].astype(np.float32)
    h, w = arrays["images"][view].shape[1:]
    cam = SourceCamera(arrays["c2w"][view].astype(np.float64), arrays["intrinsics"][view].astype(np.float64), w, h)
    pred = predict_field(model, arrays["images"][view], cam, gt.shape, exact=exact)
    per_tau = metrics_over_taus(pred, gt, EVAL_TAUS)
    masks = region_masks(gt)
    levels = {name: {"pred": float(pred[m].mean()), "gt": float(gt[m].mean())} for name, m in masks.items()}
    touched = masks["touched"]
    return {"step": int(meta["train_state"]["step"]), **mean_over_taus(per_tau),
            "iou_per_tau": {str(t): m["iou"] for t, m in per_tau.items()}, "levels": levels,
            "touched_level_error": abs(levels["touched"]["pred"] - levels["touched"]["gt"]),
            "touched_mae": float(np.abs(pred[touched] - gt[touched]).mean())}


def run_variant(name: str, cfg: dict[str, Any], arrays: dict[str, np.ndarray]) -> dict[str, Any]:
    """Train (resuming), then score every kept checkpoint not scored yet; returns the variant's record."""
    out = Path(cfg["out_dir"])
    out.mkdir(parents=True, exist_ok=True)
    record_path = out / "scores.json"
    record = json.loads(record_path.read_text()) if record_path.is_file() else {"scores": {}, "timing": []}
    last = out / "checkpoints" / "last.json"
    before = json.loads(last.read_text())["train_state"]["step"] if last.is_file() else 0
    if before < cfg["epochs"]:
        t0 = time.monotonic()
        train(cfg)
        after = json.loads(last.read_text())["train_state"]["step"]
        seconds = time.monotonic() - t0
        record["timing"].append({"steps": after - before, "seconds": round(seconds, 1),
                                 "s_per_step": round(seconds / max(1, after - before), 3),
                                 "load_avg_1min": round(os.getloadavg()[0], 2)})
        print(f"  {name}: steps {before}-{after} in {seconds:.0f} s ({seconds / max(1, after - before):.2f} s/step, "
              f"load average {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores)", flush=True)
    for ckpt in sorted((out / "checkpoints").glob("step_*.json")):
        stem = ckpt.with_suffix("")
        if stem.name not in record["scores"]:
            record["scores"][stem.name] = score(stem, arrays, SOURCE_VIEW)
            record_path.write_text(json.dumps(record, indent=2))
    last_stem = out / "checkpoints" / f"step_{int(cfg['epochs']):07d}"
    if record.get("exact_last", {}).get("step") != int(cfg["epochs"]) and last_stem.with_suffix(".json").is_file():
        record["exact_last"] = score(last_stem, arrays, SOURCE_VIEW, exact=True)
    record["config"] = {k: cfg[k] for k in ("model", "loss", "voxel_samples", "epochs")}
    record_path.write_text(json.dumps(record, indent=2))
    return record


def step_costs(base: dict[str, Any], table: dict[str, dict[str, Any]], steps: int) -> dict[str, float]:
    """Seconds per step of each variant over ``steps`` steps, run back to back with base before and after.

    The learning runs' own rates were taken hours apart under another load; these short runs share one.
    Warm-up (the first logged 10 steps) is left out.
    """
    import tempfile

    def seconds_per_step(overrides: dict[str, Any], root: Path) -> float:
        cfg = {**base, **overrides, "out_dir": str(root), "epochs": steps + 10, "keep_checkpoints": False,
               "resume": False, "checkpoint_every": 10 * (steps + 10), "log_every": 10}
        train(cfg)
        rows = [json.loads(line) for line in (root / "metrics.jsonl").read_text().splitlines()]
        return (rows[-1]["time_s"] - rows[0]["time_s"]) / (rows[-1]["step"] - rows[0]["step"])

    costs: dict[str, float] = {}
    with tempfile.TemporaryDirectory() as tmp:
        names = ["base", *[n for n in table if n != "base"], "base"]
        for i, name in enumerate(names):
            cost = seconds_per_step(table[name], Path(tmp) / str(i))
            costs[name] = (costs[name] + cost) / 2 if name in costs else cost
    return costs


def curve(record: dict[str, Any]) -> list[dict[str, Any]]:
    """The variant's scores in step order."""
    return sorted(record["scores"].values(), key=lambda s: s["step"])


def format_row(name: str, s: dict[str, Any], s_per_step: float | None) -> str:
    lv = s["levels"]
    rate = f"{s_per_step:6.2f}" if s_per_step else "     -"
    return (f"{name:16s} {s['step']:6d} {s['iou']:6.3f} {s['chamfer']:7.3f} {s['f1']:6.3f} "
            f"{lv['touched']['pred']:6.3f} / {lv['touched']['gt']:5.3f} {s['touched_level_error']:6.3f} "
            f"{lv['surface']['pred']:6.3f} / {lv['surface']['gt']:5.3f} {lv['inside']['pred']:6.3f} / "
            f"{lv['inside']['gt']:5.3f} {lv['outside']['pred']:7.4f} {rate}")


HEADER = (f"{'variant':16s} {'steps':>6s} {'IoU':>6s} {'Chamfer':>7s} {'F1':>6s} {'touched pred / gt':>16s} "
          f"{'|err|':>6s} {'untouched surf':>14s} {'inside':>14s} {'outside':>7s} {'s/step':>6s}")


def mean_rate(record: dict[str, Any]) -> float | None:
    t = record["timing"]
    steps = sum(x["steps"] for x in t)
    return sum(x["seconds"] for x in t) / steps if steps else None


def plot(records: dict[str, dict[str, Any]], path: Path, steps: int) -> None:
    """IoU (tau-averaged) against steps, one line per variant, the goal and the probe's budget marked."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(7, 4.5))
    for name, record in records.items():
        pts = curve(record)
        ax.plot([p["step"] for p in pts], [p["iou"] for p in pts], marker="o", label=name)
    ax.axhline(GOAL_IOU, color="k", ls="--", lw=1, label=f"goal IoU {GOAL_IOU}")
    ax.axvline(steps, color="grey", ls=":", lw=1, label=f"{steps} steps")
    ax.set_xlabel("optimizer steps (one sample each)")
    ax.set_ylabel(f"IoU, mean over {len(EVAL_TAUS)} taus")
    ax.set_title("rung 1: one heavy object, view 0, train = test")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main() -> None:
    """Build the data, run the variants one after the other, print and write the ablation."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--steps", type=int, default=PROBE_STEPS, help=f"optimizer steps per variant ({PROBE_STEPS})")
    ap.add_argument("--every", type=int, default=200, help="steps between scored checkpoints (200)")
    ap.add_argument("--variants", nargs="+", default=None, help="variants to run (default: all, in order)")
    ap.add_argument("--out", type=Path, default=REPO / "runs/learnability")
    ap.add_argument("--data", type=Path, default=REPO / "data/learnability")
    ap.add_argument("--seed", type=int, default=None,
                    help="training seed of every variant (default: the shipped config's); use a separate --out")
    ap.add_argument("--time-steps", type=int, default=0,
                    help="also time N steps of every variant back to back (step cost against base, same load)")
    args = ap.parse_args()
    if args.steps < 1 or args.every < 1:
        raise SystemExit("--steps and --every must be positive")
    dataset = build_data(args.data)
    entry = read_manifest(dataset)["objects"][0]
    arrays = load_object(dataset, entry)
    base = base_config(dataset, args.out / "base", args.steps, args.every)
    if args.seed is not None:
        base["seed"] = args.seed
    table = variants(base)
    chosen = args.variants or list(table)
    unknown = sorted(set(chosen) - set(table))
    if unknown:
        raise SystemExit(f"--variants: unknown {unknown}, known {sorted(table)}")
    print(f"rung 1: {entry['id']} view {SOURCE_VIEW}, tiny from scratch, full loss, seed {base['seed']}, one sample "
          f"a step, {args.steps} steps (the probe's 10 min of 2 unloaded cores: {PROBE_STEPS}); one torch thread",
          flush=True)
    records = {}
    for name in chosen:
        cfg = {**base, **table[name], "out_dir": str(args.out / name)}
        records[name] = run_variant(name, cfg, arrays)
    print(f"\nlevels are means over the region, predicted / ground truth; |err| = touched level error "
          f"(goal <= {GOAL_LEVEL_ERROR}); goal IoU >= {GOAL_IOU}")
    print(HEADER)
    for name, record in records.items():
        for s in curve(record):
            print(format_row(name if s is curve(record)[-1] else "", s, mean_rate(record) if s is curve(record)[-1]
                             else None))
    print("\nthe last checkpoints with exact object-frame queries (tactile-field evaluate --exact):")
    print(HEADER)
    for name, record in records.items():
        if "exact_last" in record:
            print(format_row(name, record["exact_last"], None))
    print("\nper-tau IoU at the last checkpoint:")
    print(f"{'variant':16s} " + " ".join(f"{t:>5g}" for t in EVAL_TAUS))
    for name, record in records.items():
        last = curve(record)[-1]
        print(f"{name:16s} " + " ".join(f"{last['iou_per_tau'][str(t)]:5.2f}" for t in EVAL_TAUS))
    print("\ngoal (at the last checkpoint):")
    for name, record in records.items():
        last = curve(record)[-1]
        ok_iou, ok_level = last["iou"] >= GOAL_IOU, last["touched_level_error"] <= GOAL_LEVEL_ERROR
        print(f"  {name:16s} IoU {last['iou']:.3f} {'met' if ok_iou else 'NOT met'}; touched level error "
              f"{last['touched_level_error']:.3f} {'met' if ok_level else 'NOT met'} ({last['step']} steps)")
    rates = {n: mean_rate(r) for n, r in records.items()}
    print("\nthe learning runs' s/step come from different loads (see each timing's load average); "
          "--time-steps compares them under one")
    costs = step_costs(base, {n: table[n] for n in ["base", *chosen]}, args.time_steps) if args.time_steps else {}
    if costs:
        print(f"step cost, {args.time_steps} steps each back to back (load average {os.getloadavg()[0]:.1f} on "
              f"{os.cpu_count()} cores): " + ", ".join(f"{n} {c:.3f} s ({c / costs['base']:.2f}x base)"
                                                      for n, c in costs.items()))
    args.out.mkdir(parents=True, exist_ok=True)
    summary = {"object": entry["id"], "view": SOURCE_VIEW, "steps": args.steps, "probe_steps": PROBE_STEPS,
               "taus": list(EVAL_TAUS), "goal": {"iou": GOAL_IOU, "touched_level_error": GOAL_LEVEL_ERROR},
               "variants": {n: {"overrides": table[n], "curve": curve(r), "exact_last": r.get("exact_last"),
                                "timing": r["timing"], "s_per_step": rates[n]} for n, r in records.items()},
               "step_cost_same_load_s": costs}
    (args.out / "ablation.json").write_text(json.dumps(summary, indent=2))
    plot(records, args.out / "learning_curve.png", args.steps)
    print(f"\nwrote {args.out / 'ablation.json'} and {args.out / 'learning_curve.png'}")


if __name__ == "__main__":
    main()
