# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Speed of a full one-object synthetic capture: 70 renders at 640x480 and 7,000 GelSight frames.

Target: <= 120 s on 2 cores for the whole capture. Printed per object kind: planning
(press physics), renders, GelSight frames, the whole stream, and optionally writing it to MCAP
through the local host. The reference, measured in the same run, is producing the same number of
noisy images with numpy alone (one Gaussian draw per pixel, the least any simulator with sensor
noise must do); "x ref" says how far above that floor the world is.

Run: python bench/synth.py [--workers 2] [--frames 7000] [--views 70] [--record] [--kinds plant,light,heavy]
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
from pathlib import Path

import numpy as np

from tactile_field_ros.synth.capture import CaptureConfig, capture_events, plan_capture
from tactile_field_ros.synth.objects import make_object

TARGET_S = 120.0
DESIGNS = {"plant": "rosette", "light": "mug", "heavy": "toolbox"}


def reference_seconds(views: int, frames: int, width: int, height: int) -> float:
    """Time to draw Gaussian noise for every pixel of every image and quantize it to uint8."""
    rng = np.random.default_rng(0)
    t = time.perf_counter()
    for shape, count in (((height, width, 3), views), ((240, 320, 3), frames)):
        for _ in range(count):
            noisy = 128.0 + rng.standard_normal(shape, dtype=np.float32) * 3.0
            np.clip(np.rint(noisy), 0, 255).astype(np.uint8)
    return time.perf_counter() - t


def cpu_seconds() -> float:
    """CPU time of this process and of its finished children (the worker pools), user + system."""
    me = resource.getrusage(resource.RUSAGE_SELF)
    kids = resource.getrusage(resource.RUSAGE_CHILDREN)
    return me.ru_utime + me.ru_stime + kids.ru_utime + kids.ru_stime


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--views", type=int, default=70)
    ap.add_argument("--frames", type=int, default=7000)
    ap.add_argument("--width", type=int, default=640)
    ap.add_argument("--height", type=int, default=480)
    ap.add_argument("--kinds", default="plant,light,heavy")
    ap.add_argument("--record", action="store_true", help="also write the stream to MCAP (jobs.capture)")
    args = ap.parse_args()
    ref = reference_seconds(args.views, args.frames, args.width, args.height)
    print(f"reference (numpy noise for {args.views} x {args.width}x{args.height} + {args.frames} x 320x240 images): "
          f"{ref:.1f} s")
    print(f"{'object':<22} {'plan s':>7} {'stream s':>9} {'render ms':>10} {'gel ms/frame':>13} "
          f"{'record s':>9} {'total s':>8} {'cpu s':>7} {'x ref':>6} {'x target':>9}")
    for kind in args.kinds.split(","):
        obj = make_object(kind, 0, DESIGNS[kind])
        obj.bbox  # noqa: B018 - build-time work, not capture time
        cfg = CaptureConfig(seed=0, views=args.views, gelsight_frames=args.frames, image_width=args.width,
                            image_height=args.height, workers=args.workers)
        c0 = cpu_seconds()
        t0 = time.perf_counter()
        plan = plan_capture(obj, cfg)
        t_plan = time.perf_counter() - t0
        first_gel = last_cam = None
        n_msgs = 0
        t1 = time.perf_counter()
        if args.record:
            from tactile_field_ros_nodes.jobs.capture import record_stream

            with tempfile.TemporaryDirectory() as tmp:
                record_stream(capture_events(plan), Path(tmp) / "bench.mcap", plan.metadata())
            t_stream = time.perf_counter() - t1
            t_record = t_stream
        else:
            for topic, _, _ in capture_events(plan):
                n_msgs += 1
                if topic == cfg.topics["image"]:
                    last_cam = time.perf_counter()
                elif first_gel is None and topic == cfg.topics["gelsight_image"]:
                    first_gel = time.perf_counter()
            t_stream = time.perf_counter() - t1
            t_record = float("nan")
        total = t_plan + t_stream
        cpu = cpu_seconds() - c0
        render_ms = (last_cam - t1) / args.views * 1e3 if last_cam else float("nan")
        gel_ms = (t1 + t_stream - (first_gel or t1)) / plan.gelsight_frame_count * 1e3 if first_gel else float("nan")
        print(f"{obj.name:<22} {t_plan:7.1f} {t_stream:9.1f} {render_ms:10.0f} {gel_ms:13.2f} {t_record:9.1f} "
              f"{total:8.1f} {cpu:7.1f} {total / ref:6.1f} {total / TARGET_S:9.2f}")
    print(f"target: one full capture <= {TARGET_S:.0f} s on 2 cores (x target <= 1.00 meets it); "
          f"workers={args.workers}; load average now {os.getloadavg()[0]:.1f} on {os.cpu_count()} cores "
          f"(cpu s / 2 is the wall time two idle cores would need)")


if __name__ == "__main__":
    main()
