# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Record synthetic capture sessions: one MCAP recording (+ its plan's metadata as JSON) per procedural object.

Objects are built, recorded and let go one at a time, so a run over a billion objects writes its first
recording at once and holds one object's capture in memory, however many follow. Each file appears
complete or not at all (written as a temporary file, then renamed).
"""

from __future__ import annotations

import json
from collections.abc import Callable, Iterable, Iterator
from dataclasses import replace
from pathlib import Path

from tactile_field_ros.synth.capture import CaptureConfig, CapturePlan, capture_events, plan_capture
from tactile_field_ros.synth.objects import SynthObject
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.jobs.outputs import atomic_output, check_output_dir

#: The contact sheet shows the first objects only: a row per object of a thousand-object run is no sheet.
CONTACT_SHEET_ROWS = 24

#: Called per object with (index, object, plan) before recording; returns a per-message progress callback.
ObjectStarted = Callable[[int, SynthObject, CapturePlan], Callable[[int], object] | None]


def record_captures(objects: Iterable[SynthObject], out: str | Path, base: CaptureConfig, *, overwrite: bool = False,
                    contact_sheet: bool = True, on_object: ObjectStarted | None = None) -> Iterator[Path]:
    """Plan and record each object's capture under ``out`` (object ``i`` uses seed ``base.seed + i``).

    Yields each recording's path as soon as it is written. With ``contact_sheet``, the first
    :data:`CONTACT_SHEET_ROWS` objects are drawn into ``out/contact_sheet.png`` at the end.
    """
    out = check_output_dir(out)
    out.mkdir(parents=True, exist_ok=True)
    rows = []
    for index, obj in enumerate(objects):
        path = out / f"{obj.name}.mcap"
        if path.exists() and not overwrite:
            raise FileExistsError(f"{path} exists (pass --overwrite to replace it)")
        plan = plan_capture(obj, replace(base, seed=base.seed + index))
        progress = on_object(index, obj, plan) if on_object is not None else None
        with atomic_output(path) as partial:
            record_stream(capture_events(plan), partial, plan.metadata(), overwrite=True, progress=progress)
        with atomic_output(out / f"{obj.name}.json") as partial:
            partial.write_text(json.dumps(plan.metadata(), indent=2, sort_keys=True))
        yield path
        if contact_sheet and len(rows) < CONTACT_SHEET_ROWS:
            from tactile_field_ros.synth.contact_sheet import sheet_row

            rows.append(sheet_row(plan))
    if rows:
        from tactile_field_ros.synth.contact_sheet import draw_contact_sheet

        with atomic_output(out / "contact_sheet.png") as partial:
            draw_contact_sheet(rows, partial)


def message_count(plan: CapturePlan) -> int:
    """How many messages the plan's recording holds (images + infos, GelSight frames + truth, mocap)."""
    return 2 * len(plan.view_poses) + 2 * plan.gelsight_frame_count + int(plan.mocap.valid.sum())


__all__ = ["CONTACT_SHEET_ROWS", "message_count", "record_captures"]
