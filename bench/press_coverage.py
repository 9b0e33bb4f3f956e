# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What an image can tell of a ground-truth field fused from a sparse press campaign: coverage and an oracle bound.

A field fused from presses (eq. 5) carries a part's level only near where the sensor happened to press;
the rest of the surface keeps the untouched floor. Where the presses went is not in the image, so no
image-only predictor can place those patches. Two figures per object of a ``jobs.synthetic_dataset``
sample set:

* coverage: the share of the object's surface shell (voxels with S > 0 within ``SURFACE_VOXELS`` of the
  boundary) that is touched (S > ``CONTACT_EPS``);
* the *part oracle*: a predictor that knows everything an image could teach, the object's shape and
  each part's true touched level, but not where the presses went. It paints every surface voxel of a
  touched part with that part's mean touched level (the floor elsewhere). Its tau-averaged IoU / Chamfer /
  F1 against the sparse field bound what the network can reach on this ground truth, and its part-level
  Spearman is 1 by construction.

With ``--frames N [N ...]`` the same is measured on the first ``--objects`` validation objects with
cheap-route fields of N GelSight frames each (a denser campaign covers more of the surface).

Usage: nice -n 10 python bench/press_coverage.py --samples data/synthetic [--frames 2000 7000] [--objects 3]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path
from typing import Any

import numpy as np
from scipy.ndimage import binary_erosion

from tactile_field_ros.evaluation import mean_over_taus, metrics_over_taus
from tactile_field_ros.evaluation.report import EVAL_TAUS
from tactile_field_ros.model.dataset import load_object, read_manifest
from tactile_field_ros.model.losses import CONTACT_EPS

#: Object voxels within this many voxels of the boundary form the surface shell (bench/learnability.py's).
SURFACE_VOXELS = 2
#: The untouched level of eq. 5 inside the object (sigma alone).
FLOOR = 0.01


def part_oracle(field: np.ndarray, labels: np.ndarray) -> np.ndarray:
    """Every surface voxel of a touched part at that part's mean touched level; other object voxels at the floor."""
    inside = field > 0
    shell = inside & ~binary_erosion(inside, iterations=SURFACE_VOXELS)
    out = np.where(inside, FLOOR, 0.0).astype(np.float32)
    touched = field > CONTACT_EPS
    for part in np.unique(labels[touched & (labels >= 0)]):
        level = float(field[touched & (labels == part)].mean())
        out[shell & (labels == part)] = level
    return out


def coverage_row(field: np.ndarray, labels: np.ndarray) -> dict[str, Any]:
    """Coverage of the surface shell and the part oracle's tau-averaged metrics against ``field``."""
    inside = field > 0
    shell = inside & ~binary_erosion(inside, iterations=SURFACE_VOXELS)
    touched = field > CONTACT_EPS
    oracle = mean_over_taus(metrics_over_taus(part_oracle(field, labels), field, EVAL_TAUS))
    return {"coverage": float((touched & shell).sum() / max(1, shell.sum())), **{f"oracle_{k}": v
                                                                                  for k, v in oracle.items()}}


def sample_rows(samples: Path, splits: tuple[str, ...]) -> list[dict[str, Any]]:
    """One row per built sample of ``splits``."""
    rows = []
    for split in splits:
        for manifest in sorted((samples / "samples" / split).glob("*/manifest.json")):
            entry = read_manifest(manifest.parent)["objects"][0]
            arrays = load_object(manifest.parent, entry)
            row = coverage_row(arrays["field"].astype(np.float32), arrays["part_labels"])
            rows.append({"id": entry["id"], "split": split, "kind": entry["kind"],
                         "frames": entry["metadata"].get("frames_fused"), **row})
    return rows


def denser_rows(samples: Path, frames: list[int], objects: int) -> list[dict[str, Any]]:
    """Cheap-route fields of the first validation objects at several campaign sizes."""
    from tactile_field_ros.synth.capture import CaptureConfig, plan_capture
    from tactile_field_ros.synth.population import build_member
    from tactile_field_ros_nodes.jobs.cheap_truth import cheap_truth_field
    from tactile_field_ros_nodes.jobs.synthetic_dataset import part_label_grid

    rows = []
    for index in range(objects):
        obj = build_member("validation", index)
        for n in frames:
            t0 = time.monotonic()
            plan = plan_capture(obj, CaptureConfig(seed=int(obj.seed), views=2, gelsight_frames=n, image_width=64,
                                                   image_height=48))
            result = cheap_truth_field(plan, seed=None)
            field = result.field.grid.values.astype(np.float32)
            row = coverage_row(field, part_label_grid(obj, result.field.transform, field))
            rows.append({"id": obj.name, "frames": n, "presses": len(plan.presses),
                         "seconds": round(time.monotonic() - t0, 1), **row})
            print(f"  {obj.name} {n} frames ({len(plan.presses)} presses): coverage {row['coverage']:.2f}, "
                  f"oracle IoU {row['oracle_iou']:.3f} ({rows[-1]['seconds']} s)", flush=True)
    return rows


def main() -> None:
    """Print coverage and the oracle bound per split and kind; optionally against campaign size."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=Path, required=True)
    ap.add_argument("--splits", nargs="+", default=["train", "validation", "test"])
    ap.add_argument("--frames", type=int, nargs="*", default=[], help="also build cheap fields of N frames")
    ap.add_argument("--objects", type=int, default=3, help="validation objects for --frames (default 3)")
    ap.add_argument("--out", type=Path, default=Path("runs/press_coverage.json"))
    args = ap.parse_args()
    rows = sample_rows(args.samples, tuple(args.splits))
    print(f"{'split':10s} {'kind':6s} {'n':>4s} {'coverage':>9s} {'oracle IoU':>11s} {'Chamfer':>8s} {'F1':>6s}")
    for split in args.splits:
        for kind in ("plant", "light", "heavy", "all"):
            sel = [r for r in rows if r["split"] == split and (kind == "all" or r["kind"] == kind)]
            if sel:
                mean = {k: float(np.mean([r[k] for r in sel])) for k in ("coverage", "oracle_iou", "oracle_chamfer",
                                                                          "oracle_f1")}
                print(f"{split:10s} {kind:6s} {len(sel):4d} {mean['coverage']:9.3f} {mean['oracle_iou']:11.3f} "
                      f"{mean['oracle_chamfer']:8.3f} {mean['oracle_f1']:6.3f}")
    dense = denser_rows(args.samples, args.frames, args.objects) if args.frames else []
    args.out.parent.mkdir(parents=True, exist_ok=True)
    args.out.write_text(json.dumps({"samples": rows, "campaign_size": dense}, indent=2))
    print(f"wrote {args.out}")


if __name__ == "__main__":
    main()
