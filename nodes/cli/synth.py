# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field synth``: generate synthetic objects and record a capture of each as MCAP."""

from __future__ import annotations

import argparse
import json
from pathlib import Path

from tqdm import tqdm

from tactile_field_ros.synth.capture import CaptureConfig, plan_capture
from tactile_field_ros.synth.objects import make_objects


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``synth`` subcommand."""
    p = subparsers.add_parser(
        "synth", help="generate synthetic objects and record their capture runs (MCAP + contact sheet)",
        description="Generate procedural objects (plants, light, heavy) and write one MCAP capture per object "
                    "(image sweep, GelSight press campaign, mocap), plus a PNG contact sheet.")
    p.add_argument("--objects", type=int, default=1, help="number of objects (default 1)")
    p.add_argument("--kind", choices=["plant", "light", "heavy", "all"], default="all", help="object kind")
    p.add_argument("--seed", type=int, default=0, help="seed of the first object; object i uses seed+i")
    p.add_argument("--out", type=Path, required=True, help="output directory")
    p.add_argument("--views", type=int, default=70, help="camera views per object (default 70)")
    p.add_argument("--gelsight-frames", type=int, default=7000, help="GelSight frames per object (default 7000)")
    p.add_argument("--width", type=int, default=640, help="image width (default 640)")
    p.add_argument("--height", type=int, default=480, help="image height (default 480)")
    p.add_argument("--overwrite", action="store_true", help="replace existing recordings")
    p.add_argument("--no-sheet", action="store_true", help="skip the PNG contact sheet")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Plan, record and summarise each object's capture; returns the exit status."""
    from nodes.capture import record_stream
    from tactile_field_ros.synth.capture import capture_events

    if args.objects <= 0:
        raise ValueError(f"--objects: must be positive, got {args.objects}")
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    objects = make_objects(args.objects, args.kind, args.seed)
    plans = []
    for index, obj in enumerate(objects):
        cfg = CaptureConfig(seed=args.seed + index, views=args.views, gelsight_frames=args.gelsight_frames,
                            image_width=args.width, image_height=args.height)
        plan = plan_capture(obj, cfg)
        path = out / f"{obj.name}.mcap"
        total = 2 * len(plan.view_poses) + 2 * plan.gelsight_frame_count + int(plan.mocap.valid.sum())
        with tqdm(total=total, desc=f"{obj.name} ({index + 1}/{len(objects)})", unit="msg") as bar:
            record_stream(capture_events(plan), path, plan.metadata(), overwrite=args.overwrite, progress=bar.update)
        (out / f"{obj.name}.json").write_text(json.dumps(plan.metadata(), indent=2, sort_keys=True))
        print(f"wrote {path}")
        plans.append(plan)
    if not args.no_sheet:
        from tactile_field_ros.synth.contact_sheet import write_contact_sheet

        sheet = write_contact_sheet(plans, out / "contact_sheet.png")
        print(f"wrote {sheet}")
    return 0
