# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Table II end to end: read field files per object, run the trials, write JSON, text and figures.

Directory layout: ``FIELDS_DIR/<object_id>/gt.npz`` (ground truth) and ``<method>.npz`` for each
method (``ours``, ``photometric_only``, ``gt_occupancy``), written by :func:`field_io.save_field`;
each file's metadata carries ``kind`` in {plant, light, heavy}. Trials of all objects of one kind are
pooled into one Table II cell per (method, kind, tau).
"""

from __future__ import annotations

import json
from collections.abc import Sequence
from pathlib import Path

from tqdm import tqdm

from tactile_field_ros.field_io import load_field
from tactile_field_ros.planning.figures import plot_paths
from tactile_field_ros.planning.paired import paired_success
from tactile_field_ros.planning.trials import TRIAL_HEIGHTS, TrialResult, planning_trials, summarize_trials
from tactile_field_ros.validation import ValidationError

__all__ = ["DEFAULT_METHODS", "DEFAULT_TAUS", "PAIRED_REFERENCE", "discover_objects", "format_paired",
           "format_table2", "run_plan_eval"]

DEFAULT_METHODS = ("ours", "photometric_only", "gt_occupancy")
PAIRED_REFERENCE = "photometric_only"  # the paper's baseline: every other method's success is compared with it
DEFAULT_TAUS = (0.09, 0.3)
KIND_ORDER = ("plant", "light", "heavy")


def discover_objects(fields_dir: str | Path, methods: Sequence[str]) -> dict[str, dict]:
    """Map object_id → {"kind", "gt": path, "methods": {method: path}} for every object with a gt.npz."""
    root = Path(fields_dir)
    if not root.is_dir():
        raise FileNotFoundError(f"fields directory not found: {root}")
    objects = {}
    for sub in sorted(p for p in root.iterdir() if p.is_dir()):
        gt = sub / "gt.npz"
        if not gt.is_file():
            continue
        _, meta = load_field(gt)
        kind = meta.get("kind")
        if kind not in TRIAL_HEIGHTS:
            raise ValidationError(f"{gt}: metadata 'kind' must be one of {sorted(TRIAL_HEIGHTS)}, got {kind!r}")
        found = {m: sub / f"{m}.npz" for m in methods if (sub / f"{m}.npz").is_file()}
        objects[sub.name] = {"kind": kind, "gt": gt, "methods": found}
    if not objects:
        raise FileNotFoundError(f"{root}: no <object_id>/gt.npz found")
    return objects


def run_plan_eval(
    fields_dir: str | Path,
    out_dir: str | Path,
    taus: Sequence[float] = DEFAULT_TAUS,
    methods: Sequence[str] = DEFAULT_METHODS,
    n_trials: int = 20,
    seed: int = 0,
    time_limit: float = 1.0,
    figures: bool = True,
    progress: bool = True,
) -> dict:
    """Run every (object, method, tau) trial set; write ``table2.json`` and PNGs; return the result."""
    objects = discover_objects(fields_dir, methods)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    pooled: dict[tuple[str, str, float], list[TrialResult]] = {}
    by_object: dict[tuple[str, str, float], list[TrialResult]] = {}
    per_object: dict[str, dict] = {}
    jobs = [(oid, m, tau) for oid, o in objects.items() for m in o["methods"] for tau in taus]
    bar = tqdm(jobs, desc="plan-eval", disable=not progress)
    loaded: dict[Path, object] = {}

    def field(path: Path):
        if path not in loaded:
            loaded[path] = load_field(path)[0]
        return loaded[path]

    fig_paths: dict[str, dict[str, object]] = {}
    for oid, method, tau in bar:
        obj = objects[oid]
        res = planning_trials(
            field(obj["methods"][method]), field(obj["gt"]), tau, obj["kind"], n_trials, seed, time_limit,
            keep_points=figures,
        )
        pooled.setdefault((method, obj["kind"], tau), []).extend(res)
        by_object[oid, method, tau] = res
        per_object.setdefault(oid, {"kind": obj["kind"]})[f"{method}@{tau:g}"] = {
            **summarize_trials(res), "trial_success": [r.success for r in res]}
        first = next((r for r in res if r.planned), None)
        if figures and first is not None:
            fig_paths.setdefault(oid, {})[f"{method} τ={tau:g} ({'ok' if first.success else 'hit'})"] = first.points
    cells: dict[str, dict[str, dict[str, dict]]] = {}
    for (method, kind, tau), res in pooled.items():
        cells.setdefault(method, {}).setdefault(kind, {})[f"{tau:g}"] = summarize_trials(res)
    result = {
        "taus": [float(t) for t in taus],
        "methods": [m for m in methods if m in cells],
        "kinds": [k for k in KIND_ORDER if any(k in cells[m] for m in cells)],
        "cells": cells,
        "paired": _paired_cells(objects, by_object, taus),
        "per_object": per_object,
        "settings": {"n_trials": n_trials, "seed": seed, "time_limit": time_limit, "pairing": "antipodal"},
    }
    (out / "table2.json").write_text(json.dumps(result, indent=2))
    result["figures"] = []
    for oid, paths in fig_paths.items():
        kind = objects[oid]["kind"]
        png = plot_paths(
            field(objects[oid]["gt"]), paths, out / f"paths_{oid}.png", z=TRIAL_HEIGHTS[kind], tau=min(taus),
            title=f"{oid} ({kind}): first trial, ground-truth field",
        )
        result["figures"].append(str(png))
    return result


def _paired_cells(objects: dict[str, dict], by_object: dict[tuple[str, str, float], list[TrialResult]],
                  taus: Sequence[float]) -> dict[str, dict[str, dict[str, dict]]]:
    """Paired counts against :data:`PAIRED_REFERENCE` as method -> kind -> tau, over objects with both."""
    pairs: dict[tuple[str, str, float], tuple[list[TrialResult], list[TrialResult]]] = {}
    for (oid, method, tau), trials in by_object.items():  # objects in order, methods as asked
        reference = by_object.get((oid, PAIRED_REFERENCE, tau))
        if method != PAIRED_REFERENCE and reference is not None:
            mine, theirs = pairs.setdefault((method, objects[oid]["kind"], tau), ([], []))
            mine += trials
            theirs += reference
    cells: dict[str, dict[str, dict[str, dict]]] = {}
    for method in dict.fromkeys(m for m, _, _ in pairs):
        for kind in KIND_ORDER:
            for tau in taus:
                if (method, kind, tau) in pairs:
                    counts = paired_success(*pairs[method, kind, tau]).as_dict()
                    cells.setdefault(method, {}).setdefault(kind, {})[f"{tau:g}"] = counts
    return cells


def format_paired(result: dict) -> str:
    """One line per paired cell: who alone succeeded how often, and the exact p-value of that split."""
    lines = []
    for method, kinds in result.get("paired", {}).items():
        for kind in KIND_ORDER:
            for tau, c in kinds.get(kind, {}).items():
                lines.append(
                    f"{method} vs {PAIRED_REFERENCE}, {kind} τ={tau}: {c['both'] + c['only_method']} vs "
                    f"{c['both'] + c['only_reference']} of {c['trials']} paired trials succeed; only {method} "
                    f"{c['only_method']}, only {PAIRED_REFERENCE} {c['only_reference']}; exact p = {c['p_value']:.2g}")
    return "\n".join(lines)


def format_table2(result: dict) -> str:
    """Table II as aligned text: rows methods; columns kind × tau × (len, suc)."""
    kinds, taus = result["kinds"], result["taus"]
    cols = [(k, t) for k in kinds for t in taus]
    head1 = f"{'':<18}" + "".join(f"{k + ' τ=' + format(t, 'g'):^15}" for k, t in cols)
    head2 = f"{'method':<18}" + "".join(f"{'len':>7}{'suc':>7} " for _ in cols)
    lines = [head1, head2, "-" * len(head2)]
    for m in result["methods"]:
        row = f"{m:<18}"
        for k, t in cols:
            cell = result["cells"].get(m, {}).get(k, {}).get(f"{t:g}")
            if cell is None:
                row += f"{'-':>7}{'-':>7} "
            else:
                ln = "-" if cell["len"] is None else f"{cell['len']:.2f}"
                row += f"{ln:>7}{cell['suc']:>7.2f} "
        lines.append(row)
    return "\n".join(lines)
