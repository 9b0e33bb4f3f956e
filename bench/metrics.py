# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Benchmark IoU / Chamfer / F1 for 8 values of tau on two 100^3 fields (goal: <= 1 s in all).

The reference computed in the same run is an independent method: surfaces by scipy binary erosion
and nearest-surface distances by an exact Euclidean distance transform over the whole grid. The two
must agree to rounding; the script prints both timings, the ratio and the largest difference.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np
from scipy import ndimage

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tactile_field_ros.evaluation import metrics_over_taus  # noqa: E402
from tactile_field_ros.fusion import voxel_centres  # noqa: E402

TAUS = [0.0, 0.005, 0.05, 0.1, 0.2, 0.3, 0.5, 0.7]


def test_fields(n: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """A GT-like field (eps inside an ellipsoid, smooth pressures in a shell) and a shifted, noisy guess."""
    rng = np.random.default_rng(seed)
    c = voxel_centres((n, n, n))
    r = np.sqrt(((c / [0.8, 0.6, 0.5]) ** 2).sum(axis=1))
    smooth = 0.5 + 0.5 * np.sin(4 * c[:, 0]) * np.cos(3 * c[:, 1])
    gt = np.where(r <= 1.0, 0.01, 0.0) + np.where((r > 0.85) & (r <= 1.0), smooth, 0.0)
    c2 = c - [0.04, 0.0, 0.02]
    r2 = np.sqrt(((c2 / [0.78, 0.62, 0.5]) ** 2).sum(axis=1))
    pred = np.where(r2 <= 1.0, 0.02 + 0.6 * smooth * (r2 > 0.8) + 0.05 * rng.random(c.shape[0]), 0.0)
    return gt.astype(np.float32).reshape(n, n, n), pred.astype(np.float32).reshape(n, n, n)


def reference_metrics(pred: np.ndarray, gt: np.ndarray, tau: float, thr: float = 0.05) -> dict[str, float]:
    """Eqs. 10-15 by erosion + Euclidean distance transform (distances in cube units)."""
    h = 2.0 / pred.shape[0]
    mp, mg = pred > tau, gt > tau
    sp = mp & ~ndimage.binary_erosion(mp, border_value=0)
    sg = mg & ~ndimage.binary_erosion(mg, border_value=0)
    inter, union = np.count_nonzero(mp & mg), np.count_nonzero(mp | mg)
    out = {"iou": inter / union if union else 1.0}
    if sp.any() and sg.any():
        to_g = ndimage.distance_transform_edt(~sg) * h
        to_p = ndimage.distance_transform_edt(~sp) * h
        d_pg, d_gp = to_g[sp], to_p[sg]
        out["chamfer"] = float(d_pg.mean() + d_gp.mean())
        p, r = float(np.mean(d_pg <= thr)), float(np.mean(d_gp <= thr))
        out["f1"] = 2 * p * r / (p + r) if p + r else 0.0
    else:
        out["chamfer"] = 0.0 if not (sp.any() or sg.any()) else 1.0
        out["f1"] = 1.0 if not (sp.any() or sg.any()) else 0.0
    return out


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--grid", type=int, default=100)
    parser.add_argument("--repeat", type=int, default=3, help="best of this many timed runs")
    args = parser.parse_args()
    gt, pred = test_fields(args.grid)
    times = []
    for _ in range(args.repeat):
        t0 = time.perf_counter()
        ours = metrics_over_taus(pred, gt, TAUS)
        times.append(time.perf_counter() - t0)
    t_ours = min(times)
    t0 = time.perf_counter()
    ref = {t: reference_metrics(pred, gt, t) for t in TAUS}
    t_ref = time.perf_counter() - t0
    worst = max(abs(ours[t][k] - ref[t][k]) for t in TAUS for k in ("iou", "chamfer", "f1"))
    for t in TAUS:
        m = ours[t]
        print(f"tau={t:<6} IoU={m['iou']:.4f} CD={m['chamfer']:.4f} F1={m['f1']:.4f} "
              f"|M_pred|={int(m['pred_voxels']):>7,} |M_gt|={int(m['gt_voxels']):>7,}")
    print(f"all metrics, {len(TAUS)} taus, {args.grid}^3: {t_ours:.3f} s (best of {args.repeat}); "
          f"reference (erosion + EDT): {t_ref:.3f} s; ratio {t_ref / t_ours:.1f}x; max |diff| {worst:.2e}")
    ok = t_ours <= 1.0 and worst < 1e-9
    print("goal (<= 1 s, same values):", "met" if ok else "NOT met")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
