# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field synth``: generate synthetic objects and record a capture of each as MCAP.

Thin: the recording loop is :func:`tactile_field_ros_nodes.jobs.synth_captures.record_captures` (one object at a
time, so ``--objects 1000000000`` writes its first recording at once).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from tactile_field_ros.synth.capture import MAX_GELSIGHT_FRAMES, MAX_IMAGE_SIDE, MAX_VIEWS, CaptureConfig
from tactile_field_ros_nodes.jobs.synth_captures import CONTACT_SHEET_ROWS


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``synth`` subcommand."""
    p = subparsers.add_parser(
        "synth", help="generate synthetic objects and record their capture runs (MCAP + contact sheet)",
        description="Generate procedural objects (plants, light, heavy) one at a time and write one MCAP capture per "
                    "object (image sweep, GelSight press campaign, mocap) as soon as it is recorded, plus a PNG "
                    f"contact sheet of the first {CONTACT_SHEET_ROWS}. Each file appears complete or not at all.")
    p.add_argument("--objects", type=int, default=1, help="number of objects (default 1)")
    p.add_argument("--kind", choices=["plant", "light", "heavy", "all"], default="all", help="object kind")
    p.add_argument("--seed", type=int, default=0, help="seed of the first object; object i uses seed+i")
    p.add_argument("--out", type=Path, required=True, help="output directory")
    p.add_argument("--views", type=int, default=70, help=f"camera views per object (default 70, at most {MAX_VIEWS})")
    p.add_argument("--gelsight-frames", type=int, default=7000,
                   help=f"GelSight frames per object (default 7000, at most {MAX_GELSIGHT_FRAMES})")
    p.add_argument("--width", type=int, default=640, help=f"image width (default 640, at most {MAX_IMAGE_SIDE})")
    p.add_argument("--height", type=int, default=480, help=f"image height (default 480, at most {MAX_IMAGE_SIDE})")
    p.add_argument("--overwrite", action="store_true", help="replace existing recordings")
    p.add_argument("--no-sheet", action="store_true", help="skip the PNG contact sheet")
    p.add_argument("--quiet", action="store_true", help="no progress bars")
    p.set_defaults(func=run)


def _config(args: argparse.Namespace) -> CaptureConfig:
    """The capture settings of object 0, validated before any object is built or any file is touched."""
    if args.objects <= 0:
        raise ValueError(f"--objects: must be positive, got {args.objects}")
    return CaptureConfig(seed=args.seed, views=args.views, gelsight_frames=args.gelsight_frames,
                         image_width=args.width, image_height=args.height)


def run(args: argparse.Namespace) -> int:
    """Plan, record and summarise each object's capture, one object at a time; returns the exit status."""
    from tqdm import tqdm

    from tactile_field_ros.synth.objects import iter_objects
    from tactile_field_ros_nodes.jobs.synth_captures import message_count, record_captures

    base = _config(args)
    bars: list[tqdm] = []

    def started(index: int, obj: Any, plan: Any) -> Any:
        for bar in bars:
            bar.close()
        bars[:] = [tqdm(total=message_count(plan), desc=f"{obj.name} ({index + 1}/{args.objects})", unit="msg",
                        disable=args.quiet)]
        return bars[0].update

    try:
        for path in record_captures(iter_objects(args.objects, args.kind, args.seed), args.out, base,
                                    overwrite=args.overwrite, contact_sheet=not args.no_sheet, on_object=started):
            bars[0].close()
            print(f"wrote {path}", flush=True)
    finally:
        for bar in bars:
            bar.close()
    if not args.no_sheet:
        print(f"wrote {Path(args.out) / 'contact_sheet.png'}")
    return 0
