# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A look at a learnability-scale run while it trains: its last checkpoint scored on train and validation.

A 2.5-hour run is worth watching: whether the training split starts to fit (rung 2) and whether validation
follows decides the next run long before this one ends. Each call scores the run's current
``checkpoints/last`` as ``learnability_scale.py`` scores a finished model (the same ``score_split``) on the
first ``--train-objects`` training objects and every validation object, appends the record to the run's
``progress.jsonl`` (one per checkpoint step: a step already scored is printed, not scored again) and
redraws ``progress.png`` (IoU and part-level Spearman against the step, with the goals). With ``--kept`` it
also scores every kept epoch checkpoint (``checkpoints/step_*``) not yet on record, so the step where
validation peaked can be found after the run (``--steps`` picks some of them). ``--reference CHECKPOINT``
scores a fixed model (the shipped one, say) once on validation, kept in ``progress_references.json``, and
draws it as a level line: the curve is read against what the run must beat. Test is never scored here.

Run it beside the training at equal niceness and one thread; it takes about a minute on the tiny model.

Usage: nice -n 10 python bench/training_progress.py runs/rung2_fit_7k_30obj_objframe_36k [--size 30]
       [--train-objects 6] [--score-views 0 7] [--kept [--steps 5760 11520]]
       [--reference tactile_field_ros/model/weights/tiny_tactile]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import time
from pathlib import Path
from typing import Any

import torch
from bench_siblings import load_sibling

from tactile_field_ros.model.checkpoint import read_checkpoint_meta
from tactile_field_ros.types import ValidationError

SPLITS = ("train", "validation")
METRICS = ("iou", "chamfer", "f1", "spearman")
OPTIONAL_METRICS = ("kind_accuracy",)  # a model with a kind head: the share of views whose kind it reads right


def read_progress(path: Path) -> list[dict[str, Any]]:
    """The records of ``progress.jsonl``; a line cut off by a killed writer is skipped with a warning."""
    records = []
    if not path.is_file():
        return records
    for number, line in enumerate(path.read_text().splitlines(), 1):
        try:
            record = json.loads(line)
        except json.JSONDecodeError:
            print(f"warning: {path}:{number}: not a JSON record, skipped", file=sys.stderr)
            continue
        if isinstance(record, dict) and isinstance(record.get("step"), int):
            records.append(record)
    return records


def score_checkpoint(scale: Any, stem: Path, step: int, dataset: Path, train_objects: int,
                     views: list[int]) -> dict[str, Any]:
    """The record of checkpoint ``stem``, written at ``step`` (per split IoU / Chamfer / F1 / Spearman)."""
    started = time.monotonic()
    record: dict[str, Any] = {"step": step}
    for split, limit in zip(SPLITS, (train_objects, None)):
        scores = scale.score_split(stem, dataset, split, views, limit)
        if scores["step"] != step:  # the training wrote a newer checkpoint between the two reads
            raise ValidationError(f"{stem}: moved from step {step} to {scores['step']} while scored; run again")
        record[split] = {k: round(float(scores[k]), 4) for k in METRICS + OPTIONAL_METRICS if k in scores} | {
            "objects": scores["objects"]}
    record["seconds"] = round(time.monotonic() - started, 1)
    return record


def checkpoint_step(stem: Path) -> int:
    """The optimizer step a checkpoint was written at."""
    return int(read_checkpoint_meta(stem)["train_state"]["step"])


def append(log: Path, record: dict[str, Any]) -> None:
    """One record on a line of its own, also after a line a killed writer cut off."""
    cut_off = False
    if log.is_file() and log.stat().st_size > 0:
        with log.open("rb") as f:
            f.seek(-1, os.SEEK_END)
            cut_off = f.read(1) != b"\n"
    with log.open("a") as f:
        f.write(("\n" if cut_off else "") + json.dumps(record) + "\n")


def score_references(scale: Any, stems: list[Path], dataset: Path, views: list[int],
                     cache: Path) -> dict[str, dict[str, float]]:
    """Validation scores of fixed checkpoints, each scored once: {stem: {iou, chamfer, f1, spearman}}."""
    scored = json.loads(cache.read_text()) if cache.is_file() else {}
    for stem in stems:
        if str(stem) not in scored:
            scores = scale.score_split(stem, dataset, "validation", views, None)
            scored[str(stem)] = {k: round(float(scores[k]), 4) for k in METRICS} | {"objects": scores["objects"]}
            cache.write_text(json.dumps(scored, indent=2))
    return {str(stem): scored[str(stem)] for stem in stems}


def plot(scale: Any, records: list[dict[str, Any]], path: Path,
         references: dict[str, dict[str, float]] | None = None) -> None:
    """IoU and Spearman against the step, train and validation, drawn as the learning curve is."""
    steps = [r["step"] for r in records]
    series = [(split, style, steps, [r[split]["iou"] for r in records], [r[split]["spearman"] for r in records])
              for split, style in zip(SPLITS, ("o-", "s-"))]
    levels = {f"{Path(stem).name} (validation)": (r["iou"], r["spearman"]) for stem, r in (references or {}).items()}
    scale.plot_iou_and_spearman(series, "optimizer step", path, references=levels)


def main() -> None:
    """Score the last checkpoint unless its step is on record; print the progress table; redraw the plot."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("run", type=Path, help="the --out of learnability_scale.py")
    ap.add_argument("--size", type=int, default=30, help="which model_<size> of the run (training objects)")
    ap.add_argument("--train-objects", type=int, default=6, help="training objects scored (the first ones)")
    ap.add_argument("--score-views", type=int, nargs="+", default=[0, 7], help="source views scored per object")
    ap.add_argument("--threads", type=int, default=1, help="torch threads (leave the training its cores)")
    ap.add_argument("--kept", action="store_true",
                    help="also score every kept epoch checkpoint (checkpoints/step_*) not yet on record")
    ap.add_argument("--steps", type=int, nargs="+", default=None, metavar="STEP",
                    help="with --kept: score only the kept checkpoints written at these steps (a run that also "
                         "checkpoints every few minutes keeps dozens)")
    ap.add_argument("--reference", type=Path, nargs="*", default=[], metavar="CHECKPOINT",
                    help="fixed checkpoints (e.g. the shipped tiny_tactile) scored once on validation and drawn")
    args = ap.parse_args()
    if args.train_objects < 1 or args.threads < 1 or min(args.score_views) < 0:
        raise SystemExit("--train-objects and --threads must be positive and --score-views indices >= 0")
    torch.set_num_threads(args.threads)
    scale = load_sibling("learnability_scale")
    model_dir = args.run / f"model_{args.size}"
    if not (model_dir / "checkpoints" / "last.json").is_file():
        raise SystemExit(f"{model_dir}: no checkpoints/last.json yet (is this a learnability_scale.py --out, "
                         f"and has its first epoch finished?)")
    trained = model_dir / "train_config.json"
    if trained.is_file() and json.loads(trained.read_text()).get("mode") == "photometric_only":
        raise SystemExit(f"{model_dir}: a photometric-only run; its density is an occupancy, scored by "
                         "tactile-field evaluate --baseline, not as a tactile field here")
    log = model_dir / "progress.jsonl"
    records = read_progress(log)
    stems = [model_dir / "checkpoints" / "last"]
    if args.steps is not None and not args.kept:
        raise SystemExit("--steps picks among the kept checkpoints: give --kept too")
    if args.kept:  # the kept epochs' weights, oldest first (their names sort by step)
        kept = sorted(p.with_suffix("") for p in (model_dir / "checkpoints").glob("step_*.json"))
        if args.steps is not None:
            asked = set(args.steps)
            steps = {p: checkpoint_step(p) for p in kept}
            kept = [p for p in kept if steps[p] in asked]
            missing = sorted(asked - set(steps.values()))
            if missing:
                raise SystemExit(f"{model_dir}: no kept checkpoint at steps {missing}")
        stems = kept + stems
    on_record = {r["step"] for r in records}
    for stem in stems:
        step = checkpoint_step(stem)
        if step in on_record:
            continue
        try:
            record = score_checkpoint(scale, stem, step, args.run / f"dataset_{args.size}", args.train_objects,
                                      args.score_views)
        except ValidationError as exc:
            raise SystemExit(str(exc)) from None
        append(log, record)
        records.append(record)
        on_record.add(step)
    records.sort(key=lambda r: r["step"])
    try:
        references = score_references(scale, args.reference, args.run / f"dataset_{args.size}", args.score_views,
                                      model_dir / "progress_references.json")
    except (ValidationError, FileNotFoundError) as exc:
        raise SystemExit(f"--reference: {exc}") from None
    columns = {"iou": "IoU", "f1": "F1", "spearman": "Spearman"}
    if any("kind_accuracy" in r[s] for r in records for s in SPLITS):  # a model with a kind head
        columns["kind_accuracy"] = "kind"
    print(f"{'step':>7s} " + " ".join(f"{s + ' ' + m:>17s}" for s in SPLITS for m in columns.values()))
    for r in records:
        print(f"{r['step']:7d} " + " ".join(f"{r[s].get(m, float('nan')):17.3f}" for s in SPLITS for m in columns))
    for stem, r in references.items():
        cells = [""] * len(columns) + [f"{r[m]:.3f}" if m in r else "" for m in columns]  # under validation
        print(f"{'ref':>7s} " + " ".join(f"{c:>17s}" for c in cells) + f"   {Path(stem).name}")
    plot(scale, records, model_dir / "progress.png", references)
    print(f"wrote {log} and {model_dir / 'progress.png'}")


if __name__ == "__main__":
    main()
