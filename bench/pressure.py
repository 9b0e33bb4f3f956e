# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Benchmark the GelSight pressure estimators on held-out simulated presses.

Calibrates the classical estimator from a simulated ball-press session, loads the shipped U-Net
weights, and scores both on press campaigns over objects that neither calibration nor training
saw (seeds from 5000; training used 0-23): MAE, Pearson r, contact-area IoU / relative area error
and MAE on the contact cells, over all frames and split into frames whose contact edge is in view
("partial") and frames where the whole pad touches ("whole pad": no edge, hence no gradient to see).
An always-zero estimator is the accuracy reference. Timing is single-threaded (cv2 and torch set to
one thread), per 320x240 frame; the classical estimator's reference is the same pipeline at full
resolution (no 2x2 reduction) and the 10 ms goal.
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import cv2
import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tactile_field_ros.sensors.calibration import FitSettings, fit_calibration  # noqa: E402
from tactile_field_ros.sensors.calibration_data import (  # noqa: E402
    BallPressConfig,
    ball_press_frames,
    split_session,
)
from tactile_field_ros.sensors.classical import ClassicalPressureEstimator  # noqa: E402
from tactile_field_ros.sensors.metrics import PressureScores, pressure_scores  # noqa: E402
from tactile_field_ros.sensors.sim_data import simulated_pairs  # noqa: E402
from tactile_field_ros.synth.tactile import P_MAX  # noqa: E402

WEIGHTS = Path(__file__).resolve().parents[1] / "tactile_field_ros/sensors/weights/feats_unet_small.safetensors"
GOAL_MS = 10.0


def ms_per_frame(fn, images: np.ndarray, repeats: int = 2) -> tuple[float, float]:
    """Best-of-``repeats`` mean wall and CPU milliseconds of ``fn`` per image.

    On one thread the CPU time is the work itself; the wall time also holds whatever other processes
    on a shared machine took from this one, so both are printed.
    """
    fn(images[0])
    wall = cpu = np.inf
    for _ in range(repeats):
        t, c = time.perf_counter(), time.process_time()
        for img in images:
            fn(img)
        wall = min(wall, (time.perf_counter() - t) / len(images))
        cpu = min(cpu, (time.process_time() - c) / len(images))
    return wall * 1e3, cpu * 1e3


def row(name: str, s: PressureScores) -> str:
    return (f"  {name:<22s} frames {s.frames:4d}  MAE {s.mae:.4f}  r {s.pearson_r:6.3f}  contact-MAE "
            f"{s.contact_mae:.4f}  IoU {s.contact_iou:.3f}  area err {s.contact_area_rel_error:.3f}")


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--objects", type=int, default=9, help="held-out objects (default 9, 3 of each kind)")
    ap.add_argument("--frames-per-object", type=int, default=110, help="GelSight frames per object (default 110)")
    ap.add_argument("--weights", type=Path, default=WEIGHTS, help="U-Net weights (.safetensors + .json)")
    ap.add_argument("--timing-frames", type=int, default=100, help="frames timed per estimator (default 100)")
    ap.add_argument("--plot", type=Path, help="write a PNG of truth vs estimates for some frames")
    args = ap.parse_args()
    cv2.setNumThreads(1)

    cal_cfg = BallPressConfig(presses=40, seed=0)
    t = time.perf_counter()
    refs, presses, forces = split_session(ball_press_frames(cal_cfg))
    calib = fit_calibration(refs, presses, cal_cfg.ball_radius_m, P_MAX, forces)
    print(f"calibration: {cal_cfg.presses} ball presses (R = {cal_cfg.ball_radius_m * 1e3:.1f} mm) in "
          f"{time.perf_counter() - t:.2f} s; modulus {calib.winkler_modulus_pa_per_m / 1e6:.1f} MPa/m, force-fit rel "
          f"rms {calib.report['force_fit_rel_rms']:.3f}")
    classical = ClassicalPressureEstimator(calib)
    t = time.perf_counter()
    pairs = simulated_pairs(args.objects, args.frames_per_object, seed=5000)
    print(f"held-out: {len(pairs)} frames from {len(set(pairs.source))} objects ({time.perf_counter() - t:.1f} s): "
          f"{', '.join(sorted(set(pairs.source)))}")
    balls = ball_press_frames(BallPressConfig(presses=40, seed=77, reference_frames=1))[1:]

    estimators: dict[str, object] = {"classical": classical}
    learned = None
    if args.weights.is_file():
        import torch

        from tactile_field_ros.sensors.learned import LearnedPressureEstimator

        torch.set_num_threads(1)
        learned = LearnedPressureEstimator.from_file(args.weights)
        estimators["learned (U-Net)"] = learned
        tr = learned.cfg.training
        print(f"U-Net: {args.weights.name}, channels {list(learned.cfg.channels)}, input 1/{learned.cfg.input_shrink}"
              f", {tr.get('steps_run')} steps on {tr.get('frames')} frames")
    else:
        print(f"U-Net weights {args.weights} not found: learned estimator skipped")

    frac = (pairs.truth > 0.01).mean(axis=(1, 2))
    subsets = {"all": np.ones(len(pairs), bool), "partial contact": (frac > 0) & (frac < 0.9),
               "whole pad (>=90%)": frac >= 0.9, "no contact": frac == 0}
    preds = {}
    for name, est in estimators.items():
        if est is learned:
            preds[name] = np.concatenate([learned.estimate_batch(pairs.images[i:i + 64])
                                          for i in range(0, len(pairs), 64)])
        else:
            preds[name] = np.stack([est.estimate_array(img) for img in pairs.images])
    preds["always zero (reference)"] = np.zeros_like(pairs.truth)
    for subset, mask in subsets.items():
        if not mask.any():
            continue
        print(f"{subset}:")
        for name, p in preds.items():
            print(row(name, pressure_scores(p[mask], pairs.truth[mask])))
    ball_truth = np.stack([f.truth for f in balls])
    ball_imgs = np.stack([f.image for f in balls])
    print("held-out ball presses (40, seed 77):")
    print(row("classical", pressure_scores(np.stack([classical.estimate_array(i) for i in ball_imgs]), ball_truth)))
    if learned is not None:
        print(row("learned (U-Net)", pressure_scores(learned.estimate_batch(ball_imgs), ball_truth)))

    timing = pairs.images[np.linspace(0, len(pairs) - 1, args.timing_frames).astype(int)]
    print("time per 320x240 frame, one thread (wall / CPU):")
    c_ms, c_cpu = ms_per_frame(classical.estimate_array, timing)
    full = ClassicalPressureEstimator(fit_calibration(refs, presses, cal_cfg.ball_radius_m, P_MAX, forces,
                                                      settings=FitSettings(shrink_factor=1, blur_px=2.0)))
    f_ms, f_cpu = ms_per_frame(full.estimate_array, timing)
    print(f"  classical              {c_ms:6.2f} / {c_cpu:5.2f} ms  (goal {GOAL_MS:.0f} ms: wall {GOAL_MS / c_ms:.1f}x "
          f"under)")
    print(f"  classical, full res    {f_ms:6.2f} / {f_cpu:5.2f} ms  (reference; 160x120 grid: "
          f"{f_cpu / c_cpu:.1f}x less CPU)")
    if learned is not None:
        import torch

        l_ms, l_cpu = ms_per_frame(learned.estimate_array, timing)
        torch.set_num_threads(2)
        l2_ms, _ = ms_per_frame(learned.estimate_array, timing)
        print(f"  learned (U-Net)        {l_ms:6.2f} / {l_cpu:5.2f} ms  ({l_cpu / c_cpu:.1f}x the classical's CPU); "
              f"2 threads wall {l2_ms:.2f} ms")
    if args.plot:
        plot(args.plot, pairs, preds)
        print(f"wrote {args.plot}")
    return 0


def plot(path: Path, pairs, preds: dict) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    names = [n for n in preds if "reference" not in n]
    order = np.argsort(-pairs.truth.mean(axis=(1, 2)))
    pick = order[np.linspace(0, min(len(order) - 1, int((pairs.truth.max(axis=(1, 2)) > 0).sum())), 8).astype(int)]
    fig, ax = plt.subplots(2 + len(names), len(pick), figsize=(2.1 * len(pick), 1.8 * (2 + len(names))))
    for j, k in enumerate(pick):
        vmax = max(float(pairs.truth[k].max()), 0.02)
        ax[0, j].imshow(pairs.images[k])
        ax[0, j].set_title(pairs.source[k][:18], fontsize=7)
        ax[1, j].imshow(pairs.truth[k], vmin=0, vmax=vmax)
        ax[1, j].set_title(f"truth, max {pairs.truth[k].max():.2f}", fontsize=7)
        for i, n in enumerate(names):
            ax[2 + i, j].imshow(preds[n][k], vmin=0, vmax=vmax)
            ax[2 + i, j].set_title(f"{n.split()[0]}, max {preds[n][k].max():.2f}", fontsize=7)
    for a in ax.ravel():
        a.axis("off")
    fig.tight_layout()
    path.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(path, dpi=80)


if __name__ == "__main__":
    raise SystemExit(main())
