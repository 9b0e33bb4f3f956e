# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Benchmark the field predictor's object segmentation: milliseconds per frame and IoU against the silhouettes.

Held-out synthetic objects of every kind on their table, from views spread over the evaluation sphere,
rendered at a live camera's size with colour and depth noise (``synth.scene_depth``). For each method and
GrabCut working size it prints the time per frame, the mean / min IoU against the renderer's silhouette at
the camera's resolution and at the network's input (64x64, where the predictor uses the mask), and the time
as a ratio of the reference measured in the same run: GrabCut on the full-resolution crop (no downscale).
``--blur`` softens the renders (a real lens and demosaicing are less crisp than sphere-traced pixels).

    .venv/bin/python bench/segmentation.py --sizes 320x240 640x480
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tactile_field_ros.geometry import Pose  # noqa: E402
from tactile_field_ros.sensors import segmentation as seg  # noqa: E402
from tactile_field_ros.synth.camera_sweep import evaluation_views  # noqa: E402
from tactile_field_ros.synth.objects import make_object  # noqa: E402
from tactile_field_ros.synth.render import d435_intrinsics  # noqa: E402
from tactile_field_ros.synth.scene_depth import SceneFrame, render_scene_frame  # noqa: E402

MODEL_INPUT = 64
FULL = 100000  # a working size no crop reaches: GrabCut at the crop's own resolution


def frames_at(width: int, height: int, seeds: list[int], views: list[int], blur: float
              ) -> list[tuple[seg.ObjectBox, SceneFrame]]:
    """Scene frames of held-out objects of every kind."""
    import cv2

    intr = d435_intrinsics(width, height)
    out = []
    for kind in ("plant", "light", "heavy"):
        for seed in seeds:
            obj = make_object(kind, seed)
            sphere = evaluation_views(obj, Pose.identity(), intr, 120)
            for v in views:
                f = render_scene_frame(obj, intr, sphere[v], seed=[seed, v])
                if blur > 0:
                    f = SceneFrame(cv2.GaussianBlur(f.rgb, (0, 0), blur), f.depth_mm, f.silhouette,
                                   f.camera_in_object, f.k)
                out.append((seg.ObjectBox(*obj.bbox), f))
    return out


def at_input(mask: np.ndarray) -> np.ndarray:
    """A mask as the network sees it: area-resized to its input, then thresholded."""
    import cv2

    small = cv2.resize(mask.astype(np.float32), (MODEL_INPUT, MODEL_INPUT), interpolation=cv2.INTER_AREA)
    return small >= 0.5


def run(frames: list[tuple[seg.ObjectBox, SceneFrame]], method: str, work_px: int, iterations: int
        ) -> tuple[float, np.ndarray, np.ndarray]:
    """Mean ms per frame and the IoUs (camera resolution, network input) of one configuration."""
    ms, full, small = [], [], []
    for box, f in frames:
        t0 = time.perf_counter()
        if method == "grabcut":
            mask = seg.grabcut_mask(f.rgb, box, f.camera_in_object, f.k, work_px=work_px, iterations=iterations)
        elif method == "depth+grabcut":
            mask = seg.depth_grabcut_mask(f.rgb, f.depth_mm, box, f.camera_in_object, f.k, work_px=work_px,
                                          iterations=iterations)
        else:
            mask = seg.depth_mask(f.depth_mm, box, f.camera_in_object, f.k)
        ms.append(1000.0 * (time.perf_counter() - t0))
        full.append(seg.mask_iou(mask, f.silhouette))
        small.append(seg.mask_iou(at_input(mask), at_input(f.silhouette)))
    return float(np.mean(ms)), np.asarray(full), np.asarray(small)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--sizes", nargs="+", default=["320x240", "640x480"], help="camera sizes WxH")
    ap.add_argument("--work", type=int, nargs="+", default=[64, 128, 256, 384, FULL],
                    help="GrabCut working sizes (longer crop side, px)")
    ap.add_argument("--iterations", type=int, default=seg.DEFAULT_ITERATIONS)
    ap.add_argument("--seeds", type=int, nargs="+", default=[301, 302])
    ap.add_argument("--views", type=int, nargs="+", default=[8, 47, 96])
    ap.add_argument("--blur", type=float, default=0.0, help="Gaussian blur sigma (px) of the colour image")
    args = ap.parse_args()
    for size in args.sizes:
        width, height = (int(x) for x in size.lower().split("x"))
        t0 = time.perf_counter()
        frames = frames_at(width, height, args.seeds, args.views, args.blur)
        render_ms = 1000.0 * (time.perf_counter() - t0) / len(frames)
        ref_ms, _, _ = run(frames, "grabcut", FULL, args.iterations)
        print(f"\n{width}x{height}: {len(frames)} frames (3 kinds x {len(args.seeds)} objects x {len(args.views)} "
              f"views), blur {args.blur}; rendering took {render_ms:.0f} ms/frame; reference (GrabCut on the "
              f"full-resolution crop, {args.iterations} iterations) {ref_ms:.1f} ms/frame")
        print(f"| method | work px | ms/frame | x reference | IoU mean | IoU min | IoU@{MODEL_INPUT} mean | "
              f"IoU@{MODEL_INPUT} min |")
        print("|---|---|---|---|---|---|---|---|")
        configs = [("grabcut", w) for w in args.work] + [("depth+grabcut", w) for w in args.work] + [("depth", 0)]
        for method, work in configs:
            ms, full, small = run(frames, method, work, args.iterations)
            label = "-" if method == "depth" else ("full" if work == FULL else str(work))
            print(f"| {method} | {label} | {ms:.1f} | {ms / ref_ms:.2f} | {full.mean():.4f} | {full.min():.4f} | "
                  f"{small.mean():.4f} | {small.min():.4f} |")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
