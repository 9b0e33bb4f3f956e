# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Benchmark report of scripts/train_tiny.sh: Table I of ours vs the photometric-only baseline (same run).

Prints the tau-averaged IoU / Chamfer / F1@0.05 of ``ours``, ``photometric_only`` and ``gt_occupancy`` on the
held-out objects, the ratios against the paper's margins (IoU >= 1.8x, Chamfer <= 0.74x, F1 >= 4x), each
model's training budget (wall time, steps, epochs, final losses) and the checkpoint sizes; with
``--markdown PATH`` also writes the evaluation report (EVALUATION.md). Reads what the script left:
RUNS/<name>/metrics.jsonl + train_config.json, RUNS/evaluation/metrics.json, the dataset manifest.
Usage: python bench/train_tiny.py [--runs runs] [--dataset data/dataset] [--markdown PATH]
"""

from __future__ import annotations

import argparse
import hashlib
import json
from pathlib import Path

PAPER = {"ours": (0.095, 0.2450, 0.2474), "LRM": (0.052, 0.3331, 0.0622)}
NAMES = ("tiny_photometric_only", "tiny_tactile")


def training_summary(run: Path) -> dict:
    """Wall time, steps, epochs and the mean of the last 100 logged losses of one run."""
    rows = [json.loads(line) for line in (run / "metrics.jsonl").read_text().splitlines() if line.strip()]
    cfg = json.loads((run / "train_config.json").read_text())
    tail = rows[-100:]
    keys = [k for k in tail[-1] if k not in ("step", "epoch", "lr", "time_s")]
    return {"steps": rows[-1]["step"], "epochs_seen": rows[-1]["epoch"] + 1, "minutes": rows[-1]["time_s"] / 60,
            "final_lr": rows[-1]["lr"], "last100": {k: sum(r[k] for r in tail) / len(tail) for k in keys},
            "first100": {k: sum(r[k] for r in rows[:100]) / min(100, len(rows)) for k in keys}, "config": cfg,
            "run": run}


def same_weights(init: str, base_run: Path) -> bool:
    """True when ``init`` (a checkpoint stem, as logged) holds the baseline run's final weights byte for byte.

    A run trained elsewhere and moved into RUNS logs its old path; the bytes still tell what it started from.
    """
    src = Path(init + ".safetensors") if init and not init.endswith(".safetensors") else Path(init)
    dst = base_run / f"{base_run.name}.safetensors"
    if not (init and src.is_file() and dst.is_file()):
        return False
    return hashlib.sha256(src.read_bytes()).digest() == hashlib.sha256(dst.read_bytes()).digest()


def chain_note(train: dict[str, dict]) -> str:
    """One line on ours' whole budget when it fine-tunes the photometric-only run (its minutes add up)."""
    ours, base = train["tiny_tactile"], train["tiny_photometric_only"]
    init = str(ours["config"].get("init") or "")
    if not init.rstrip("/").endswith("tiny_photometric_only") and not same_weights(init, base["run"]):
        return f"ours starts from {init or 'scratch'}; minutes are each run's own."
    return (f"Ours' {ours['minutes']:.1f} min are its fine-tune of the finished photometric-only run: "
            f"{base['minutes'] + ours['minutes']:.1f} min of wall time for ours in all "
            f"({base['config'].get('num_threads')} + {ours['config'].get('num_threads')} threads).")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--runs", type=Path, default=Path("runs"))
    ap.add_argument("--dataset", type=Path, default=Path("data/dataset"))
    ap.add_argument("--markdown", type=Path, help="write the evaluation report here")
    args = ap.parse_args()
    report = json.loads((args.runs / "evaluation" / "metrics.json").read_text())
    manifest = json.loads((args.dataset / "manifest.json").read_text())
    train = {n: training_summary(args.runs / n) for n in NAMES}
    sizes = {n: (args.runs / n / f"{n}.safetensors").stat().st_size / 2**20 for n in NAMES}

    lines = ["| method | IoU ↑ | Chamfer ↓ | F1@0.05 ↑ |", "|---|---|---|---|"]
    for m in ("ours", "photometric_only", "gt_occupancy"):
        v = report[m]["mean"]
        lines.append(f"| {m} | {v['iou']:.4f} | {v['chamfer']:.4f} | {v['f1']:.4f} |")
    for m, (i, c, f) in PAPER.items():
        lines.append(f"| paper: {m} | {i:.3f} | {c:.4f} | {f:.4f} |")
    r = report["ratios_vs_photometric_only"]
    paper_r = (PAPER["ours"][0] / PAPER["LRM"][0], PAPER["ours"][1] / PAPER["LRM"][1],
               PAPER["ours"][2] / PAPER["LRM"][2])
    ratio_lines = ["| ratio ours / photometric_only | IoU | Chamfer | F1@0.05 |", "|---|---|---|---|",
                   "| measured | " + " | ".join(f"{r[k]['ratio']:.2f}x" for k in ("iou", "chamfer", "f1")) + " |",
                   "| paper margin | " + " | ".join(r[k]["margin"] for k in ("iou", "chamfer", "f1")) + " |",
                   "| met | " + " | ".join("yes" if r[k]["met"] else "**no**" for k in ("iou", "chamfer", "f1")) + " |",
                   "| paper ours / LRM | " + " | ".join(f"{x:.2f}x" for x in paper_r) + " |"]
    per_tau = ["| tau | " + " | ".join(f"{m} IoU / CD / F1" for m in ("ours", "photometric_only", "gt_occupancy"))
               + " |", "|---|---|---|---|"]
    for t in report["taus"]:
        key = f"{t:g}"
        cells = [f"{report[m]['per_tau'][key]['iou']:.3f} / {report[m]['per_tau'][key]['chamfer']:.3f} / "
                 f"{report[m]['per_tau'][key]['f1']:.3f}" for m in ("ours", "photometric_only", "gt_occupancy")]
        per_tau.append(f"| {key} | " + " | ".join(cells) + " |")
    counts = {s: sum(1 for o in manifest["objects"] if o["split"] == s) for s in ("train", "test")}
    kinds = {s: sorted({o["kind"] for o in manifest["objects"] if o["split"] == s}) for s in ("train", "test")}
    tr_lines = ["| model | wall min | steps | epochs | lr end | loss first 100 -> last 100 | size MB |",
                "|---|---|---|---|---|---|---|"]
    for n in NAMES:
        t = train[n]
        loss = ", ".join(f"{k} {t['first100'][k]:.4f} -> {t['last100'][k]:.4f}" for k in t["last100"] if k != "loss")
        tr_lines.append(f"| {n} | {t['minutes']:.1f} | {t['steps']} | {t['epochs_seen']} | {t['final_lr']:.1e} | "
                        f"{loss} | {sizes[n]:.2f} |")
    timing = report["timing_s"]
    text = "\n".join([
        "## Table I (tau-averaged, held-out objects)", "", *lines, "", *ratio_lines, "",
        f"{len(report['objects'])} held-out objects x {report['views_per_object']} views; taus {report['taus']}; "
        f"baseline occupancy level sigma = {report['occupancy']['sigma_threshold']:g} "
        f"(chosen on training objects: {report['occupancy']['candidates_mean_iou']}).", "",
        "## Per tau", "", *per_tau, "",
        "## Training (same dataset; ours fine-tunes the photometric-only run, see its config's init)", "",
        *tr_lines, "", chain_note(train), "",
        f"Dataset: {len(manifest['objects'])} objects ({counts['train']} train {kinds['train']}, {counts['test']} "
        f"held out {kinds['test']}), {manifest['views']} views of {manifest['image_size']}, grid "
        f"{manifest['grid_shape']}; skipped recordings: {manifest['extra'].get('skipped', [])}.", "",
        f"Evaluation: {timing['total']:.0f} s wall with {timing['workers']} workers (prediction "
        f"{timing['predict_cpu']:.0f} s, metrics {timing['metrics_cpu']:.0f} s of worker time; occupancy level "
        f"{timing['occupancy_level']:.0f} s).",
    ])
    print(text)
    if args.markdown:
        head = args.markdown.read_text().split("<!-- generated -->")[0] if args.markdown.is_file() else ""
        args.markdown.write_text(head + "<!-- generated -->\n" + text + "\n")
        print(f"wrote {args.markdown}")


if __name__ == "__main__":
    main()
