# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Capture runs: the time-ordered stream, its metadata, determinism, and physical sanity of its data."""

from __future__ import annotations

import collections
import hashlib
import json

import numpy as np
import pytest

from tactile_field_ros.geometry import Pose, interpolate_pose
from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.synth.capture import TOPICS, CaptureConfig, capture_events, capture_stream, plan_capture
from tactile_field_ros.synth.objects import make_object
from tactile_field_ros.types import CameraIntrinsics, ImageFrame, PoseSample, PressureMap

SMALL = dict(views=3, image_width=48, image_height=36, gelsight_frames=66)


@pytest.fixture(scope="module")
def mug_capture():
    plan = plan_capture(make_object("light", 2, "mug"), CaptureConfig(seed=4, **SMALL))
    return plan, list(capture_events(plan))


def test_stream_is_time_ordered_on_the_design_topics_with_core_types(mug_capture):
    plan, events = mug_capture
    stamps = [t for _, t, _ in events]
    assert stamps == sorted(stamps)
    counts = collections.Counter(topic for topic, _, _ in events)
    assert set(counts) == set(TOPICS.values())
    assert counts["camera/color/image_raw"] == counts["camera/color/camera_info"] == 3
    assert counts["gelsight/image_raw"] == counts["gelsight/pressure_truth"] == 66
    kinds = {"camera/color/image_raw": ImageFrame, "camera/color/camera_info": CameraIntrinsics,
             "gelsight/image_raw": ImageFrame, "gelsight/pressure_truth": PressureMap,
             "mocap/camera/pose": PoseSample, "mocap/gelsight/pose": PoseSample, "mocap/object/pose": PoseSample}
    for topic, t, msg in events:
        assert isinstance(msg, kinds[topic])
        if isinstance(msg, ImageFrame) and topic.startswith("gelsight"):
            assert (msg.width, msg.height, msg.encoding, msg.frame_id) == (320, 240, "rgb8", "gelsight_skin")
        elif isinstance(msg, ImageFrame):
            assert (msg.width, msg.height, msg.frame_id) == (48, 36, "camera_color_optical_frame")
            assert msg.stamp == t
        elif isinstance(msg, PressureMap):
            assert msg.values.shape == (24, 32)
        elif isinstance(msg, PoseSample):
            assert msg.frame_id == "world" and msg.tracking_valid
            # stamped on the mocap clock, logged on arrival
            assert t - msg.stamp == pytest.approx(plan.config.mocap.latency_ns - plan.config.mocap.clock_offset_ns,
                                                  abs=plan.config.mocap.latency_jitter_ns)
    # mocap at 120 Hz over the whole run; lost bodies are not published (as a real relay does)
    duration = (plan.end_ns - plan.config.start_ns) / 1e9
    assert plan.mocap.frame_numbers.size == pytest.approx(120 * duration, abs=2)
    assert counts["mocap/gelsight/pose"] == int(plan.mocap.valid[1].sum()) < plan.mocap.frame_numbers.size


def test_metadata_describes_object_and_capture(mug_capture):
    plan, _ = mug_capture
    meta = json.loads(json.dumps(plan.metadata()))
    assert meta["kind"] == "light" and meta["design"] == "mug" and meta["seed"] == 2
    assert {p["name"] for p in meta["parts"]} == {"body", "rim", "handle"}
    assert meta["P_max_pa"] > 0 and len(meta["bbox_min_m"]) == 3
    assert meta["camera_intrinsics"]["width"] == 48
    assert meta["skin_grid"]["rows"] == 24 and meta["skin_grid"]["cols"] == 32
    assert meta["mocap"]["clock_offset_ns"] == plan.config.mocap.clock_offset_ns
    assert meta["gelsight"]["frames"] == 66


def _digest(stream) -> str:
    h = hashlib.sha256()
    for topic, t, msg in stream:
        h.update(f"{topic}{t}".encode())
        for name in ("data", "values"):
            if hasattr(msg, name):
                h.update(np.ascontiguousarray(getattr(msg, name)).tobytes())
        if isinstance(msg, PoseSample):
            h.update(msg.pose.position.tobytes() + msg.pose.orientation.tobytes() + bytes([msg.tracking_valid]))
    return h.hexdigest()


def test_same_seed_same_stream_other_seed_differs():
    small = dict(views=2, image_width=24, image_height=18, gelsight_frames=22)
    a = _digest(capture_stream(make_object("heavy", 1, "stone"), CaptureConfig(seed=9, **small)))
    b = _digest(capture_stream(make_object("heavy", 1, "stone"), CaptureConfig(seed=9, **small)))
    c = _digest(capture_stream(make_object("heavy", 1, "stone"), CaptureConfig(seed=10, **small)))
    assert a == b != c


def _pose_at(samples: list[PoseSample], host_ns: int, offset_ns: int) -> Pose:
    """Interpolate mocap samples (stamped on the mocap clock) at a host-clock time."""
    stamps = np.array([s.stamp - offset_ns for s in samples])
    i = int(np.searchsorted(stamps, host_ns))
    a, b = samples[max(i - 1, 0)], samples[min(i, len(samples) - 1)]
    ta, tb = stamps[max(i - 1, 0)], stamps[min(i, len(samples) - 1)]
    return a.pose if tb == ta else interpolate_pose(a.pose, b.pose, (host_ns - ta) / (tb - ta))


def test_contact_points_lie_on_the_object_surface_within_pose_noise(mug_capture):
    plan, events = mug_capture
    offset = plan.config.mocap.clock_offset_ns
    gel = [m for topic, _, m in events if topic == "mocap/gelsight/pose"]
    objp = [m for topic, _, m in events if topic == "mocap/object/pose"]
    skin = mini.skin_grid_points()
    depths = []
    for topic, _, msg in events:
        if topic != "gelsight/pressure_truth" or not np.any(msg.values > 0):
            continue
        pressed = skin[msg.values.ravel() > 0.05]
        sensor_w = _pose_at(gel, msg.stamp, offset)
        object_w = _pose_at(objp, msg.stamp, offset)
        pts = object_w.inverse().transform_points(sensor_w.transform_points(pressed))
        depths.append(plan.obj.sdf(pts))
    d = np.concatenate(depths)
    assert d.size > 100
    # skin points under pressure sit on or just inside the surface: at most the press depth, and never
    # further outside than the mocap noise (0.2 mm, 0.1 deg over the ~1 cm pad) allows
    assert d.max() < 1e-3
    assert d.min() > -(plan.config.press.max_depth_m + 1e-3)
    assert np.median(d) < 0


def test_recording_through_the_local_host_is_byte_identical(tmp_path):
    capture = pytest.importorskip("tactile_field_ros_nodes.jobs.capture")
    small = dict(views=2, image_width=24, image_height=18, gelsight_frames=22)
    digests = []
    for run in ("a", "b"):
        plan = plan_capture(make_object("plant", 3, "cactus"), CaptureConfig(seed=2, **small))
        out = tmp_path / run / "capture.mcap"
        capture.record_stream(capture_events(plan), out, plan.metadata())
        digests.append(hashlib.sha256(out.read_bytes()).hexdigest())
    assert digests[0] == digests[1]
    from mcap.reader import make_reader

    with open(tmp_path / "a" / "capture.mcap", "rb") as f:
        reader = make_reader(f)
        topics = collections.Counter(ch.topic for _, ch, _ in reader.iter_messages())
        f.seek(0)
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    assert topics["/gelsight/image_raw"] + topics.get("gelsight/image_raw", 0) == 22
    assert any("kind" in m for m in meta.values())


def test_parallel_workers_give_the_same_stream():
    small = dict(views=3, image_width=24, image_height=18, gelsight_frames=44)
    one = _digest(capture_stream(make_object("light", 6, "basket"), CaptureConfig(seed=5, workers=1, **small)))
    two = _digest(capture_stream(make_object("light", 6, "basket"), CaptureConfig(seed=5, workers=2, **small)))
    assert one == two
