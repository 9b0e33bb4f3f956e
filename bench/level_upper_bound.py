# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""How far could a field on the baseline's own geometry go? Upper bounds that tell geometry from level reading.

For the synthetic held-out objects of an ``evaluate`` run (its first-view fields, DIR/fields/<object>/*.npz),
scores, against the fused ground truth and beside the photometric-only occupancy itself:

* ``base geometry + part levels``: the baseline's occupancy, each voxel carrying the tactile level of the part
  nearest to it, the level taken from the ground truth's own touched voxels of that part (a quantile) — the
  best a network could do that localizes no better than the baseline but reads every part's stiffness;
* ``base geometry + object level``: the same with one level per object;
* ``gt geometry + part levels``: the true object voxels with those levels (a perfect geometry reader).

If the first meets the paper's margins (evaluation.report.PAPER_MARGINS) the limit is reading levels from the
image, not geometry. Needs the synthetic objects (the dataset's metadata names design and seed).
Prints a table; nothing is trained.
Usage: python bench/level_upper_bound.py EVAL_DIR [--dataset data/dataset] [--quantile 90]
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np
from scipy.ndimage import distance_transform_edt

from tactile_field_ros.evaluation.metrics import mean_over_taus, metrics_over_taus
from tactile_field_ros.evaluation.report import EVAL_TAUS
from tactile_field_ros.model.dataset import read_manifest
from tactile_field_ros.model.losses import CONTACT_EPS
from tactile_field_ros.model.voxel_sampling import grid_points
from tactile_field_ros.synth.objects import make_object

KEYS = ("iou", "chamfer", "f1")


def nearest_part(gt: np.ndarray, meta: dict) -> np.ndarray:
    """Index of the synthetic part nearest to each voxel's nearest true-object voxel (grid-shaped)."""
    obj = make_object(meta["kind"], meta["seed"], meta["design"])
    _, idx = distance_transform_edt(gt <= 0, return_indices=True)
    near = np.ravel_multi_index(tuple(idx), gt.shape).reshape(-1)
    pts = grid_points(gt.shape).astype(np.float64)[near]
    metres = pts / meta["unit_cube_scale_per_m"] + np.asarray(meta["unit_cube_center_m"])
    return obj.part_distances(metres).argmin(1).reshape(gt.shape)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("eval_dir", type=Path)
    ap.add_argument("--dataset", type=Path, default=Path("data/dataset"))
    ap.add_argument("--quantile", type=float, default=90.0, help="level = this quantile of a part's touched S")
    args = ap.parse_args()
    entries = {e["id"]: e for e in read_manifest(args.dataset)["objects"]}
    rows: dict[str, list[dict[str, float]]] = {}
    for d in sorted((args.eval_dir / "fields").iterdir()):
        gt = np.load(d / "gt.npz")["values"]
        base = np.load(d / "photometric_only.npz")["values"] > 0.5
        ours = np.load(d / "ours.npz")["values"]
        part = nearest_part(gt, entries[d.name]["metadata"])
        touched = gt > CONTACT_EPS
        levels = np.full(part.max() + 1, 0.006, np.float32)  # untouched parts: just above tau = 0.005
        for p in range(levels.size):
            values = gt[touched & (part == p)]
            if values.size:
                levels[p] = np.percentile(values, args.quantile)
        obj_level = np.percentile(gt[touched], args.quantile) if touched.any() else 0.006
        fields = {
            "ours (network)": ours,
            "photometric_only occupancy": base.astype(np.float32) * 2.0,
            "base geometry + part levels": np.where(base, levels[part], 0.0),
            "base geometry + object level": np.where(base, obj_level, 0.0),
            "gt geometry + part levels": np.where(gt > 0, levels[part], 0.0),
        }
        for name, f in fields.items():
            rows.setdefault(name, []).append(mean_over_taus(metrics_over_taus(f.astype(np.float32), gt, EVAL_TAUS)))
        print(f"scored {d.name}", flush=True)
    ref = {k: float(np.mean([r[k] for r in rows["photometric_only occupancy"]])) for k in KEYS}
    print(f"\n| field (first view of {len(rows['ours (network)'])} held-out objects) | IoU | Chamfer | F1 | "
          f"ratios vs photometric_only |\n|---|---|---|---|---|")
    for name, rs in rows.items():
        m = {k: float(np.mean([r[k] for r in rs])) for k in KEYS}
        print(f"| {name} | {m['iou']:.4f} | {m['chamfer']:.4f} | {m['f1']:.4f} | "
              + " / ".join(f"{m[k] / ref[k]:.2f}x" for k in KEYS) + " |")
    print(json.dumps({"quantile": args.quantile, "taus": list(EVAL_TAUS)}))


if __name__ == "__main__":
    main()
