# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field synth``: generate synthetic objects and record a capture of each as MCAP.

Objects are built, recorded and let go one at a time, so ``--objects 1000000000`` writes its first
recording at once and holds one object's capture in memory, however many follow.
"""

from __future__ import annotations

import argparse
import json
from dataclasses import replace
from pathlib import Path

from tqdm import tqdm

from tactile_field_ros.jobs.outputs import atomic_output, check_output_dir
from tactile_field_ros.synth.capture import (
    MAX_GELSIGHT_FRAMES,
    MAX_IMAGE_SIDE,
    MAX_VIEWS,
    CaptureConfig,
    plan_capture,
)
from tactile_field_ros.synth.objects import iter_objects

#: The contact sheet shows the first objects only: a row per object of a thousand-object run is no sheet.
CONTACT_SHEET_ROWS = 24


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
    from tactile_field_ros.jobs.capture import record_stream
    from tactile_field_ros.synth.capture import capture_events

    base = _config(args)
    out = check_output_dir(args.out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for index, obj in enumerate(iter_objects(args.objects, args.kind, args.seed)):
        path = out / f"{obj.name}.mcap"
        if path.exists() and not args.overwrite:
            raise FileExistsError(f"{path} exists (pass --overwrite to replace it)")
        plan = plan_capture(obj, replace(base, seed=args.seed + index))
        total = 2 * len(plan.view_poses) + 2 * plan.gelsight_frame_count + int(plan.mocap.valid.sum())
        with tqdm(total=total, desc=f"{obj.name} ({index + 1}/{args.objects})", unit="msg",
                  disable=args.quiet) as bar, atomic_output(path) as partial:
            record_stream(capture_events(plan), partial, plan.metadata(), overwrite=True, progress=bar.update)
        with atomic_output(out / f"{obj.name}.json") as partial:
            partial.write_text(json.dumps(plan.metadata(), indent=2, sort_keys=True))
        print(f"wrote {path}", flush=True)
        if not args.no_sheet and len(rows) < CONTACT_SHEET_ROWS:
            from tactile_field_ros.synth.contact_sheet import sheet_row

            rows.append(sheet_row(plan))
    if rows:
        from tactile_field_ros.synth.contact_sheet import draw_contact_sheet

        with atomic_output(out / "contact_sheet.png") as partial:
            draw_contact_sheet(rows, partial)
        print(f"wrote {out / 'contact_sheet.png'}")
    return 0
