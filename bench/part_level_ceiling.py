# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""How well a reader of what an image shows could rank held-out parts by level: the part-level ceiling.

The part-level target (Spearman between predicted and true mean level per touched part, on held-out
objects) asks an image to tell a part's level. In the synthetic population a part's level depends on
what an image shows (the object's kind, each part's material and its shape) and on what it does not:
each material's stiffness is redrawn log-uniformly within a factor of ``STIFFNESS_JITTER`` of its class
(test objects partly inside a reserved band), a free-standing object's mass and friction (its force cap)
are redrawn, the colours are jittered, and the press campaign decides which voxels carry a level at all.

This bench fits *oracle readers* on the training objects' true part levels and scores their Spearman on
the validation and test parts, as ``bench/part_levels.py`` scores a network:

* ``kind``: the kind's mean level (reads only plant / light / heavy);
* ``material``: the mean level of the part's (kind, material name). The name is the material of a hand-made
  design (ceramic, leaf, soil) and the part's role in a composed template (lid, cap, leg), whose stiffness
  class is itself drawn from a set; so this reader knows kind, material and role, and nothing hidden;
* ``material+stiffness``: the nearest training parts of the same kind in (log stiffness, log force cap):
  also knows the hidden draws; what is then left is geometry and press coverage.

No reader sees press locations, so none is a strict bound on a network, which can also read a part's
shape; ``material`` is the ceiling of a network that identifies materials and kinds without error and
reads nothing else. Nothing is trained; the ground truth is the dataset's fused fields and part labels.

Usage: python bench/part_level_ceiling.py DATASET [DATASET ...] [--neighbours 5]
"""

from __future__ import annotations

import argparse
from collections import defaultdict
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from tactile_field_ros.evaluation.part_levels import PartLevel, level_rank_correlation, touched_part_levels
from tactile_field_ros.model.dataset import load_object, read_manifest
from tactile_field_ros.model.losses import CONTACT_EPS
from tactile_field_ros.synth.population import MemberRecipe, build_from_recipe

HELD_OUT = ("validation", "test")


@dataclass(frozen=True)
class PartRow:
    """One touched part: what an image could show of it, what it could not, and its true level."""

    split: str
    object_id: str
    kind: str
    material: str
    log_stiffness: float
    log_force_cap: float  # mounted plants: the press force is never capped (a large constant)
    level: float


def part_rows(root: Path) -> list[PartRow]:
    """Every touched part of every object of a population dataset (its metadata names the recipe)."""
    rows = []
    for entry in read_manifest(root)["objects"]:
        meta = entry.get("metadata", {})
        if not entry.get("part_labels") or "recipe" not in meta:
            continue  # a captured or hand-made object: no population recipe to rebuild its materials from
        obj = build_from_recipe(MemberRecipe(str(meta["split"]), str(meta["kind"]), str(meta["recipe"]),
                                             str(meta["design"]), int(meta["seed"])))
        arrays = load_object(root, entry)
        field = arrays["field"].astype(np.float32)
        cap = 1e3 if obj.mounted else float(obj.force_cap_n)
        for p in touched_part_levels(field, field, arrays["part_labels"], CONTACT_EPS):
            part = obj.parts[p.part]
            rows.append(PartRow(entry["split"], entry["id"], obj.kind, part.material.name,
                                float(np.log(part.material.stiffness)), float(np.log(cap)), p.true_level))
    return rows


def kind_reader(train: list[PartRow]) -> dict[str, float]:
    """Mean training level per kind."""
    by: dict[str, list[float]] = defaultdict(list)
    for r in train:
        by[r.kind].append(r.level)
    return {k: float(np.mean(v)) for k, v in by.items()}


def predict_material(train: list[PartRow], rows: list[PartRow]) -> np.ndarray:
    """Mean training level of the part's (kind, material); the kind's mean for a material never trained on."""
    by: dict[tuple[str, str], list[float]] = defaultdict(list)
    for r in train:
        by[(r.kind, r.material)].append(r.level)
    kinds = kind_reader(train)
    return np.array([np.mean(by[(r.kind, r.material)]) if (r.kind, r.material) in by else kinds[r.kind]
                     for r in rows])


def predict_hidden(train: list[PartRow], rows: list[PartRow], neighbours: int) -> np.ndarray:
    """Mean level of the ``neighbours`` nearest training parts of the same kind in (log stiffness, log cap)."""
    out = []
    for r in rows:
        pool = [t for t in train if t.kind == r.kind]
        d = np.array([np.hypot(t.log_stiffness - r.log_stiffness, t.log_force_cap - r.log_force_cap) for t in pool])
        nearest = np.argsort(d)[:neighbours]
        out.append(float(np.mean([pool[i].level for i in nearest])))
    return np.array(out)


def rho(true: np.ndarray, pred: np.ndarray) -> float:
    """Spearman's rho as ``bench/part_levels.py`` scores a network (NaN with fewer than 3 parts or no spread)."""
    return level_rank_correlation([PartLevel(i, float(t), float(p), 0) for i, (t, p) in enumerate(zip(true, pred))])


def main() -> None:
    """Fit the readers on the training parts and print their held-out Spearman, overall and by kind."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("datasets", type=Path, nargs="+", help="synth-dataset outputs (their dataset/ folders)")
    ap.add_argument("--neighbours", type=int, default=5, help="training parts averaged by the hidden-draw reader")
    args = ap.parse_args()
    if args.neighbours < 1:
        raise SystemExit(f"part_level_ceiling: --neighbours must be >= 1, got {args.neighbours}")
    rows = [r for d in args.datasets for r in part_rows(d)]
    train = [r for r in rows if r.split == "train"]
    if not train:
        raise SystemExit("part_level_ceiling: no training objects with part labels in the datasets given")
    kinds = kind_reader(train)
    untrained = sorted({r.kind for r in rows} - set(kinds))
    if untrained:
        raise SystemExit(f"part_level_ceiling: no training parts of kind {', '.join(untrained)} to read them by")
    print(f"{len(train)} training parts from {len({r.object_id for r in train})} objects")
    print(f"{'split':<11} {'parts':>5}  {'reader':<20} {'all':>6}  " + "  ".join(f"{k:>6}" for k in sorted(kinds)))
    for split in HELD_OUT:
        held = [r for r in rows if r.split == split]
        if not held:
            continue
        true = np.array([r.level for r in held])
        preds = {"kind": np.array([kinds[r.kind] for r in held]), "material": predict_material(train, held),
                 "material+stiffness": predict_hidden(train, held, args.neighbours)}
        for name, pred in preds.items():
            by_kind = []
            for k in sorted(kinds):
                m = np.array([r.kind == k for r in held])
                by_kind.append(f"{rho(true[m], pred[m]):6.2f}")
            print(f"{split:<11} {len(held):>5}  {name:<20} {rho(true, pred):6.2f}  " + "  ".join(by_kind))


if __name__ == "__main__":
    main()
