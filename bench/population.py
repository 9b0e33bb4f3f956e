# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What the train / validation / test populations look like and what they cost to build.

Per split and kind: build time (ms per object, including the bbox ray casts that stand it on the
table), parts per object, bbox extents, distinct designs/templates, part stiffness range, and the
distribution of the TRUE part levels (``part_tactile_levels``, slow, so on a subset) as percentiles
and a 5-bin histogram over [0, 1]. The reference, measured in the same run, is the hand-made
objects of ``iter_objects`` (the world before the populations): "x ref" is the build time ratio.
Last, one composed object per kind goes through ``plan_capture`` (small config) to show that its
presses register contact.

Run: python bench/population.py [--per-split 300] [--levels 30] [--reference 30] [--seed 0]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from tactile_field_ros.synth.capture import CaptureConfig, plan_capture
from tactile_field_ros.synth.ground_truth import part_tactile_levels
from tactile_field_ros.synth.objects import KINDS, iter_objects
from tactile_field_ros.synth.objects.composed import MAX_PARTS, WORKSPACE_MAX, WORKSPACE_MIN
from tactile_field_ros.synth.objects.variation import in_reserved_band
from tactile_field_ros.synth.population import SPLITS, build_member, population

BINS = np.linspace(0.0, 1.0, 6)


def timed_build(objects) -> tuple[list, list[float]]:
    """Objects and the seconds each took to build, bbox included (what a capture needs first)."""
    out, seconds = [], []
    it = iter(objects)
    while True:
        t = time.perf_counter()
        try:
            obj = next(it)
        except StopIteration:
            return out, seconds
        obj.bbox  # noqa: B018 - part of what building an object costs
        seconds.append(time.perf_counter() - t)
        out.append(obj)


def level_summary(levels: np.ndarray) -> str:
    """Percentiles 5/25/50/75/95 and the histogram over 5 bins of [0, 1]."""
    if levels.size == 0:
        return "-"
    pct = np.percentile(levels, [5, 25, 50, 75, 95])
    hist = np.histogram(np.clip(levels, 0.0, 1.0), BINS)[0]
    return f"p5..p95 {' '.join(f'{p:.2f}' for p in pct)} | hist {'/'.join(str(int(h)) for h in hist)}"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--per-split", type=int, default=300, help="objects built per split")
    ap.add_argument("--levels", type=int, default=30, help="objects per split whose true part levels are measured")
    ap.add_argument("--reference", type=int, default=30, help="hand-made objects built for the time reference")
    ap.add_argument("--seed", type=int, default=0)
    args = ap.parse_args()
    print("machine: shared, 2 cores, loaded by others: times are indicative only")
    ref_objs, ref_s = timed_build(iter_objects(args.reference, "all", args.seed))
    ref_ms = 1e3 * float(np.mean(ref_s))
    print(f"reference: {len(ref_objs)} hand-made objects (iter_objects), {ref_ms:.0f} ms/object, "
          f"parts {np.mean([len(o.parts) for o in ref_objs]):.1f}/object")
    print(f"{'split':<10} {'kind':<6} {'n':>4} {'ms/obj':>7} {'x ref':>6} {'parts min/mean/max':>19} "
          f"{'recipes':>7} {'tmpl%':>6} {'bbox extent x,y,z min..max (m)':<40} {'k range Pa/m':<17} {'in band':>7} "
          f"{'out of ws':>9} {'>max parts':>10}")
    for split in SPLITS:
        objs, secs = timed_build(population(split, args.per_split, args.seed))
        for kind in KINDS:
            sel = [i for i, o in enumerate(objs) if o.kind == kind]
            if not sel:
                continue
            ks = [objs[i] for i in sel]
            ms = 1e3 * float(np.mean([secs[i] for i in sel]))
            n_parts = np.array([len(o.parts) for o in ks])
            ext = np.array([o.bbox[1] - o.bbox[0] for o in ks])
            stiff = np.array([p.material.stiffness for o in ks for p in o.parts])
            extent = " ".join(f"{a:.2f}..{b:.2f}" for a, b in zip(ext.min(axis=0), ext.max(axis=0)))
            templates = np.mean([o.recipe == "template" for o in ks])
            band = np.mean([in_reserved_band(k) for k in stiff])
            outside = sum(bool(np.any(o.bbox[0] < np.array(WORKSPACE_MIN) - 1e-4)
                               or np.any(o.bbox[1] > np.array(WORKSPACE_MAX) + 1e-4)) for o in ks)
            too_many = sum(len(o.parts) > MAX_PARTS for o in ks)  # only hand-made designs may have more
            recipes = len({o.design for o in ks})
            print(f"{split:<10} {kind:<6} {len(ks):>4} {ms:>7.0f} {ms / ref_ms:>6.2f} "
                  f"{n_parts.min():>7d}/{n_parts.mean():>4.1f}/{n_parts.max():>3d}    {recipes:>7d} "
                  f"{templates:>6.0%} {extent:<40} {stiff.min():.1e}..{stiff.max():.1e} {band:>7.1%} "
                  f"{outside:>9d} {too_many:>10d}")
    print(f"\ntrue part levels (part_tactile_levels) of the first {args.levels} objects per split:")
    for split in SPLITS:
        t = time.perf_counter()
        by_kind: dict[str, list[float]] = {k: [] for k in KINDS}
        for obj in population(split, args.levels, args.seed):
            by_kind[obj.kind] += [float(v) for v in part_tactile_levels(obj)]
        per_object = (time.perf_counter() - t) / max(args.levels, 1)
        for kind in KINDS:
            lv = np.array(by_kind[kind])
            print(f"{split:<10} {kind:<6} parts {lv.size:>4} {level_summary(lv)}")
        print(f"{split:<10} levels cost {per_object:.1f} s/object (build included)")
    print("\ncapture check (views=2, gelsight_frames=100, 64x48): presses and how many touch")
    cfg = CaptureConfig(views=2, gelsight_frames=100, image_width=64, image_height=48)
    for index in range(3):
        obj = build_member("test", index, args.seed)
        t = time.perf_counter()
        plan = plan_capture(obj, cfg)
        seconds = time.perf_counter() - t
        touching = sum(bool(p.forces.max() > 0) for p in plan.presses)
        peak = max(float(p.forces.max()) for p in plan.presses)
        print(f"{obj.name:<40} presses {len(plan.presses)} touching {touching} peak force {peak:.2f} N "
              f"(cap {obj.force_cap_n:.2f} N)  plan {seconds:.1f} s")


if __name__ == "__main__":
    main()
