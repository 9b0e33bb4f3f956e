# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The end-to-end demo on the synthetic world: every stage of the paper, small enough for a laptop.

Stages, each writing under ``out``:
1. ``messages.mcap``: one of every message type the package speaks, recorded and replayed through
   a planner in the local host (the ROS plumbing, checked end to end);
2. ``captures/``: synthetic capture recordings (posed images, GelSight presses, mocap) of one plant,
   one light and one heavy object, plus a GelSight calibration session with a ball;
3. ``fields/``: ground-truth tactile fields fused from the recordings (paper eq. 5) with PNGs;
4. ``prediction/``: tactile fields predicted from one image per object by the shipped network,
   scored against the ground truth over tau (IoU, Chamfer, F1 as in the paper);
5. ``planning/``: RRT* through the predicted fields at tau = 0.09 and 0.3, checked on the ground truth.
``summary.json`` collects the numbers.
"""

from __future__ import annotations

import json
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.types import (
    CameraIntrinsics,
    ImageFrame,
    PlannedPath,
    PoseSample,
    PressureMap,
    TactileCloud,
    VoxelGrid,
)
from tactile_field_ros_msg_adapters import typestore
from tactile_field_ros_msg_adapters.convert.markers import MARKER_ARRAY_TYPE, superlevel_markers
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.local_host import LocalHost, RawMessage
from tactile_field_ros_nodes.planner import PlannerNode, PlannerParams
from tactile_field_ros_nodes.replay import replay_source

KINDS = ("plant", "light", "heavy")


@dataclass(frozen=True)
class DemoSettings:
    """Sizes of the demo run (the defaults take a few minutes on two cores)."""

    seed: int = 0
    views: int = 8
    image_size: tuple[int, int] = (320, 240)
    gelsight_frames: int = 1200
    grid: int = 64
    taus: tuple[float, ...] = (0.02, 0.05, 0.09, 0.15, 0.2, 0.3, 0.4, 0.5)
    planning_taus: tuple[float, ...] = (0.09, 0.3)
    plan_time_s: float = 1.0


def _say(msg: str) -> None:
    print(msg, flush=True)


def message_tour(out: Path) -> dict[str, Any]:
    """Record one message of every type to MCAP, replay it through a planner, and check what came back."""
    stamp = 1_767_225_600_000_000_000
    grid = np.zeros((16, 16, 16), np.float32)
    grid[5:11, 5:11, 5:11] = 0.8
    field = VoxelGrid.unit_cube(grid, "object", stamp)
    identity = Pose.identity()
    stream = [
        ("camera/color/image_raw", stamp, ImageFrame(stamp, "camera_color_optical_frame", "rgb8",
                                                     np.full((48, 64, 3), 127, np.uint8))),
        ("camera/color/camera_info", stamp, CameraIntrinsics.from_fov(64, 48, 60.0, stamp=stamp)),
        ("gelsight/pressure", stamp + 1, PressureMap(stamp + 1, "gelsight_skin", np.full((24, 32), 0.2))),
        ("gelsight/contact_points", stamp + 1, TactileCloud(stamp + 1, "gelsight_skin", np.zeros((3, 3)),
                                                            np.array([0.1, 0.2, 0.3]))),
        ("mocap/gelsight/pose", stamp + 2, PoseSample(stamp + 2, "world", "gelsight_skin", identity)),
        ("/tf", stamp + 2, [PoseSample(stamp + 2, "world", "gelsight_skin", identity)]),
        ("tactile/predicted_field", stamp + 3, field),
        ("tactile/superlevel", stamp + 3, RawMessage(MARKER_ARRAY_TYPE, typestore.serialize(
            superlevel_markers(field, 0.09, stamp + 3), MARKER_ARRAY_TYPE))),
        ("planner/path", stamp + 4, PlannedPath.from_points(np.array([[0.0, 0, 0], [1, 0, 0]]), stamp + 4)),
    ]
    path = out / "messages.mcap"
    record_stream(stream, path, {"demo": "message tour"}, overwrite=True)
    rec = open_recording(path)
    topics = {t.name: (t.type, t.count) for t in rec.topics()}
    planner = PlannerNode(PlannerParams(tau=0.09, start=[-1.5, 0, 0], goal=[1.5, 0, 0], time_limit=0.5))
    host = LocalHost([planner])
    host.add_source(replay_source(rec, topics=["tactile/predicted_field"]))
    with host:
        host.run()
    ok = planner.last_path is not None and bool(np.all(field.sample_nearest(planner.last_path.points) <= 0.09))
    _say(f"[1/5] recorded {sum(c for _, c in topics.values())} messages of {len(topics)} types to {path.name}; "
         f"replayed the field into the planner: path of {planner.last_path.length():.2f} around the block "
         f"({'collision-free' if ok else 'NOT collision-free'})")
    return {"topics": {k: {"type": v[0], "count": v[1]} for k, v in topics.items()}, "planner_path_ok": ok}


def captures(out: Path, s: DemoSettings) -> tuple[list[Path], Path]:
    """Synthetic capture recordings of one object of each kind, and a calibration session."""
    from tactile_field_ros.synth.capture import CaptureConfig, capture_events, plan_capture
    from tactile_field_ros.synth.objects import make_objects

    out.mkdir(parents=True, exist_ok=True)
    paths = []
    for index, kind in enumerate(KINDS):
        obj = make_objects(1, kind, s.seed + index)[0]
        cfg = CaptureConfig(seed=s.seed + index, views=s.views, gelsight_frames=s.gelsight_frames,
                            image_width=s.image_size[0], image_height=s.image_size[1])
        plan = plan_capture(obj, cfg)
        path = out / f"{obj.name}.mcap"
        record_stream(capture_events(plan), path, plan.metadata(), overwrite=True)
        paths.append(path)
    from tactile_field_ros_nodes.jobs.calibrate_gelsight import calibrate_from_recording, record_synthetic_ball_session

    calib = out / "gelsight_calibration.safetensors"
    ball, _ = record_synthetic_ball_session(out / "calibration_ball.mcap")
    report = calibrate_from_recording(ball, calib)
    (out / "calibration_report.json").write_text(json.dumps(
        {k: v for k, v in report.items() if not isinstance(v, list)}, indent=2, sort_keys=True))
    _say(f"[2/5] recorded {len(paths)} synthetic captures ({', '.join(p.stem for p in paths)}) and calibrated the "
         f"GelSight from ball presses")
    return paths, calib


def fields(recordings: list[Path], calibration: Path, out: Path, s: DemoSettings) -> list[Path]:
    """Fuse each capture into its ground-truth field."""
    from tactile_field_ros_nodes.jobs.fuse import fuse_recording, save_fused_field

    out.mkdir(parents=True, exist_ok=True)
    written = []
    for rec in recordings:
        result = fuse_recording(rec, calibration=str(calibration), grid_size=s.grid, progress=False)
        written.append(save_fused_field(result, out / f"{rec.stem}.npz"))
        v = result.field.grid.values
        _say(f"      {rec.stem}: {result.fusion.frames_fused} frames fused, S max {v.max():.2f}, "
             f"{int((v > 0).sum())} voxels inside")
    _say(f"[3/5] fused {len(written)} ground-truth fields into {out}")
    return written


def run_demo(out: str | Path, settings: DemoSettings | None = None) -> dict[str, Any]:
    """Run every stage under ``out`` and return (and write) the summary."""
    s = settings or DemoSettings()
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    summary: dict[str, Any] = {"settings": {k: v for k, v in s.__dict__.items()}}
    summary["messages"] = message_tour(out)
    recs, calib = captures(out / "captures", s)
    field_files = fields(recs, calib, out / "fields", s)
    summary["fields"] = [str(p) for p in field_files]
    from tactile_field_ros_nodes.jobs.demo_inference import planning_stage, prediction_stage

    summary["prediction"] = prediction_stage(recs, field_files, out / "prediction", s)
    summary["planning"] = planning_stage(field_files, out / "prediction", out / "planning", s)
    summary["seconds"] = round(time.perf_counter() - t0, 1)
    (out / "summary.json").write_text(json.dumps(summary, indent=2, default=str))
    _say(f"done in {summary['seconds']} s; summary in {out / 'summary.json'}")
    return summary


__all__ = ["DemoSettings", "captures", "fields", "message_tour", "run_demo"]
