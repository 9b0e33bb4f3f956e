# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Two checkpoints scored object by object on the same split, to tell a better recipe from a luckier one.

Recipes are compared on a handful of validation objects (8 in the synthetic population), and a difference
of means over 8 objects can come from one object alone. Scoring both checkpoints on the same objects and
views pairs every figure, so the question becomes how many objects each wins, which a sign test answers
without assuming how the differences are spread. The part-level Spearman is a rank over all parts, not a
per-object figure; its difference gets an interval from resampling the objects (parts move with their
object), seeded so a rerun prints the same interval.

Scoring is ``learnability_scale.py``'s (``score_object``: tau-averaged IoU / Chamfer / F1 per view as
``tactile-field evaluate`` predicts, touched part levels averaged over the views), so the means printed
here are the ones ``training_progress.py`` records for the same views. Test is scored only when asked, and
a recipe is never chosen on it.

Usage: nice -n 10 python bench/paired_checkpoints.py A_STEM B_STEM DATASET [--split validation]
       [--views 0 7] [--threads 1] [--resamples 2000] [--json out.json]
"""

from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import torch
from bench_siblings import load_sibling
from scipy.stats import binomtest

from tactile_field_ros.evaluation.part_levels import PartLevel, level_rank_correlation
from tactile_field_ros.model.checkpoint import load_checkpoint
from tactile_field_ros.model.dataset import load_object, read_manifest
from tactile_field_ros.validation import ValidationError

METRICS = ("iou", "chamfer", "f1")
LOWER_IS_BETTER = frozenset({"chamfer"})
MAX_RESAMPLES = 100_000  # a bootstrap this long already pins a 95 % interval; more only costs time


@dataclass(frozen=True)
class ObjectScores:
    """One checkpoint on one object: its tau-averaged figures over the views and its touched parts' levels."""

    object_id: str
    metrics: dict[str, float]
    parts: list[PartLevel]


@dataclass(frozen=True)
class PairedMetric:
    """One figure compared over paired objects: means, B's wins, and the sign test over the untied objects."""

    metric: str
    mean_a: float
    mean_b: float
    b_wins: int
    a_wins: int
    p_value: float


def score_pair(scale: Any, stems: tuple[Path, Path], dataset: Path, entries: list[dict], views: list[int]
               ) -> tuple[list[ObjectScores], list[ObjectScores]]:
    """Both checkpoints scored on every entry from ``views``, in the entries' order (each object read once)."""
    models = [load_checkpoint(stem)[0] for stem in stems]
    scored: tuple[list[ObjectScores], list[ObjectScores]] = ([], [])
    for entry in entries:
        arrays = load_object(dataset, entry)
        if max(views) >= len(arrays["images"]):
            raise ValidationError(f"--views {max(views)}: {entry['id']} has {len(arrays['images'])} views")
        for model, into in zip(models, scored):
            per_view, parts = scale.score_object(model, arrays, views)
            into.append(ObjectScores(entry["id"], {k: float(np.mean([r[k] for r in per_view])) for k in METRICS},
                                     parts))
    return scored


def compare_metric(metric: str, a: list[ObjectScores], b: list[ObjectScores]) -> PairedMetric:
    """B against A on one figure: an object counts as B's win when B's figure is the better one."""
    diff = np.array([y.metrics[metric] - x.metrics[metric] for x, y in zip(a, b, strict=True)])
    if metric in LOWER_IS_BETTER:
        diff = -diff
    b_wins, a_wins = int((diff > 0).sum()), int((diff < 0).sum())
    untied = b_wins + a_wins
    p_value = binomtest(b_wins, untied, 0.5).pvalue if untied else 1.0
    return PairedMetric(metric, float(np.mean([x.metrics[metric] for x in a])),
                        float(np.mean([y.metrics[metric] for y in b])), b_wins, a_wins, float(p_value))


def spearman_difference(a: list[ObjectScores], b: list[ObjectScores], resamples: int, seed: int = 0
                        ) -> tuple[float, float, float, float]:
    """Both part-level Spearmans and a 95 % bootstrap interval of B minus A, resampling whole objects.

    A resample whose parts cannot be ranked (fewer than 3, or no spread) is left out of the interval.
    """
    rho_a = level_rank_correlation([p for s in a for p in s.parts])
    rho_b = level_rank_correlation([p for s in b for p in s.parts])
    rng = np.random.default_rng(seed)
    diffs = []
    for _ in range(resamples):
        pick = rng.integers(0, len(a), len(a))
        d = (level_rank_correlation([p for i in pick for p in b[i].parts])
             - level_rank_correlation([p for i in pick for p in a[i].parts]))
        if np.isfinite(d):
            diffs.append(d)
    low, high = (np.percentile(diffs, [2.5, 97.5]) if diffs else (float("nan"), float("nan")))
    return rho_a, rho_b, float(low), float(high)


def _parse_args(argv: list[str] | None) -> argparse.Namespace:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("a", type=Path, help="checkpoint stem A (the reference)")
    ap.add_argument("b", type=Path, help="checkpoint stem B (the change)")
    ap.add_argument("dataset", type=Path, help="a dataset folder (manifest.json) holding the split")
    ap.add_argument("--split", default="validation", choices=("train", "validation", "test"))
    ap.add_argument("--views", type=int, nargs="+", default=[0, 7], help="source views scored per object")
    ap.add_argument("--limit", type=int, default=None, help="score only the split's first N objects")
    ap.add_argument("--threads", type=int, default=1, help="torch threads (leave a training its cores)")
    ap.add_argument("--resamples", type=int, default=2000, help="bootstrap resamples for the Spearman interval")
    ap.add_argument("--json", type=Path, default=None, help="also write every per-object figure here")
    args = ap.parse_args(argv)
    if min(args.views) < 0 or args.threads < 1 or (args.limit is not None and args.limit < 1):
        ap.error("--views must be >= 0, --threads and --limit >= 1")
    if not 1 <= args.resamples <= MAX_RESAMPLES:
        ap.error(f"--resamples must be in 1..{MAX_RESAMPLES}")
    return args


def main(argv: list[str] | None = None) -> None:
    """Score A and B on the split, print the per-object table, each figure's wins and p, and the Spearmans."""
    args = _parse_args(argv)
    torch.set_num_threads(args.threads)
    scale = load_sibling("learnability_scale")
    try:
        entries = [o for o in read_manifest(args.dataset)["objects"] if o["split"] == args.split][:args.limit]
        if not entries:
            raise ValidationError(f"{args.dataset}: no {args.split} objects to compare on")
        a, b = score_pair(scale, (args.a, args.b), args.dataset, entries, args.views)
    except (ValidationError, FileNotFoundError) as exc:
        raise SystemExit(f"error: {exc}") from None
    print(f"A = {args.a}\nB = {args.b}\n{len(entries)} {args.split} objects x views {args.views}")
    print(f"{'object':40s} " + " ".join(f"{m + ' A':>10s} {m + ' B':>10s}" for m in METRICS))
    for x, y in zip(a, b, strict=True):
        print(f"{x.object_id:40s} " + " ".join(f"{x.metrics[m]:10.4f} {y.metrics[m]:10.4f}" for m in METRICS))
    compared = [compare_metric(m, a, b) for m in METRICS]
    for c in compared:
        better = "lower" if c.metric in LOWER_IS_BETTER else "higher"
        print(f"{c.metric:8s} A {c.mean_a:.4f}  B {c.mean_b:.4f}  B better ({better}) on {c.b_wins} objects, "
              f"A on {c.a_wins}; sign test p = {c.p_value:.3f}")
    rho_a, rho_b, low, high = spearman_difference(a, b, args.resamples)
    print(f"spearman A {rho_a:.3f}  B {rho_b:.3f}  B - A 95 % interval over objects [{low:+.3f}, {high:+.3f}]"
          f" ({sum(len(s.parts) for s in a)} parts)")
    if args.json is not None:
        args.json.write_text(json.dumps({
            "a": str(args.a), "b": str(args.b), "split": args.split, "views": args.views,
            "objects": [{"id": x.object_id, "a": x.metrics, "b": y.metrics} for x, y in zip(a, b, strict=True)],
            "paired": [vars(c) for c in compared],
            "spearman": {"a": rho_a, "b": rho_b, "b_minus_a_95": [low, high]}}, indent=2))
        print(f"wrote {args.json}")


if __name__ == "__main__":
    main()
