# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Per-part levels of a checkpoint: what its part-level Spearman is made of, object by object.

Prints each touched part of each object of a split (true mean level, predicted mean level, touched voxels),
then Spearman's rank correlation over the parts by kind and by part size, and the per-object mean levels.
The held-out rankings of light and heavy objects came out inverted in the learning curve
(``bench/learnability_scale.py``); this separates the two ways that can happen: within objects (small parts
read wrong) or between objects (a design the network reads as empty while its truth is high).

Usage: python bench/part_levels.py CHECKPOINT DATASET [--split validation] [--views 0 7] [--objects N]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from learnability_scale import score_object  # noqa: E402  (a sibling bench script, not a package)

from tactile_field_ros.evaluation.part_levels import PartLevel, level_rank_correlation  # noqa: E402
from tactile_field_ros.model.checkpoint import checkpoint_stem, load_checkpoint  # noqa: E402
from tactile_field_ros.model.dataset import SPLITS, load_object, read_manifest  # noqa: E402

SIZE_BINS = (0, 500, 2000)  # touched voxels: a cap or a leaf, a handle or a stem, a body


def main() -> None:
    """Score every object of the split, print the part table and the correlations."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint", help="checkpoint stem or .safetensors")
    ap.add_argument("dataset", type=Path, help="dataset directory with part labels (synth-dataset)")
    ap.add_argument("--split", default="validation", choices=SPLITS)
    ap.add_argument("--views", type=int, nargs="+", default=[0, 7], help="source views averaged per object")
    ap.add_argument("--objects", type=int, default=None,
                    help="only the split's first N objects (a training split of hundreds takes long)")
    args = ap.parse_args()
    if args.objects is not None and args.objects < 1:
        raise SystemExit(f"--objects: expected a positive count, got {args.objects}")
    model, _ = load_checkpoint(checkpoint_stem(args.checkpoint))
    entries = [o for o in read_manifest(args.dataset)["objects"] if o["split"] == args.split]
    if not entries:
        raise SystemExit(f"{args.dataset}: no {args.split} objects")
    entries = entries[:args.objects]
    rows: list[tuple[str, str, PartLevel]] = []
    design_of: dict[str, str] = {}
    print(f"{'object':36s} {'part':>4s} {'true':>6s} {'pred':>6s} {'voxels':>7s}")
    for entry in entries:
        arrays = load_object(args.dataset, entry)
        if "part_labels" not in arrays:
            raise SystemExit(f"{entry['id']}: no part labels (build the dataset with synth-dataset)")
        _, parts = score_object(model, arrays, args.views)
        design_of[entry["id"]] = str(entry.get("metadata", {}).get("design", "?"))
        for p in parts:
            rows.append((entry["id"], entry["kind"], p))
            print(f"{entry['id']:36s} {p.part:4d} {p.true_level:6.2f} {p.predicted_level:6.2f} {p.voxels:7d}")
    print("\nSpearman over parts (parts counted)")
    for label, keep in [("all", lambda r: True)] + [(k, lambda r, k=k: r[1] == k) for k in ("plant", "light", "heavy")]:
        cells = []
        for lo, hi in zip(SIZE_BINS, SIZE_BINS[1:] + (None,)):
            sel = [r[2] for r in rows if keep(r) and r[2].voxels >= lo and (hi is None or r[2].voxels < hi)]
            cells.append(f"{lo}-{hi or 'inf'} voxels: {level_rank_correlation(sel):+.2f} ({len(sel)})"
                         if len(sel) > 2 else f"{lo}-{hi or 'inf'} voxels: - ({len(sel)})")
        every = [r[2] for r in rows if keep(r)]
        print(f"  {label:6s} {level_rank_correlation(every):+.2f} ({len(every)}); " + "; ".join(cells))
    print("\nper object: parts, mean true level, mean predicted level over its touched parts")
    _print_means(rows, lambda r: r[0], list(dict.fromkeys(r[0] for r in rows)))
    print("\nper design: the same (a design read low on training objects is not fitted; read low only on")
    print("held-out ones, it does not transfer)")
    _print_means(rows, lambda r: design_of[r[0]], sorted(set(design_of.values())))


def _print_means(rows: list[tuple[str, str, PartLevel]], group_of, groups: list[str]) -> None:
    """One line per group: its parts, their mean true and mean predicted level."""
    for group in groups:
        ps = [r[2] for r in rows if group_of(r) == group]
        print(f"  {group:36s} {len(ps):4d} {np.mean([p.true_level for p in ps]):.2f} "
              f"{np.mean([p.predicted_level for p in ps]):.2f}")


if __name__ == "__main__":
    main()
