# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""One capture, two hosts, one field: ``tactile-field replay`` and ``ros2 bag play`` into rclpy nodes.

The local host replays the recording through gelsight + tactile_fusion in one process; the rclpy
graph is the installed executables started with ``ros2 run``, each its own process, fed by the real
``ros2 bag play`` over DDS loopback. Both read the same parameter file, which has tactile_fusion
publish the field once the capture's last contact frame is fused: a graph that lost a frame never
publishes it, so "no field" and "a different field" both fail here. ``ros2 bag record -s mcap -a``
runs beside the rclpy graph; what it writes must read back whole and replay into the local host.
"""

from __future__ import annotations

import contextlib
import io
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml
from ros2_support import RosProcess, run_bounded
from rosbag2_support import START_TIMEOUT_S, replay_files, small_capture, take_latched, wait_subscribed

from tactile_field_ros.types import VoxelGrid
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_nodes.cli import main as cli

GRID = 24
FIELD_TYPE = "sensor_msgs/msg/PointCloud2"
#: Fully qualified names, as rosbag2 and the rclpy graph see them (the port names resolved in "/").
FIELD_TOPIC, POINTS_TOPIC = "/tactile/field", "/tactile/points"
#: The wall time the recording needs to play (8.3 s at rate 1) plus start-up on a loaded machine.
PLAY_TIMEOUT_S = 120.0
#: After a subscription shows in the graph, time for every publisher to match it too (DDS discovery is
#: per participant pair).
DISCOVERY_MARGIN_S = 1.0


@dataclass
class Capture:
    """A capture recording, the parameter file both hosts run it with, and what the local host made."""

    recording: Path
    params: Path
    frames: int
    local_field: VoxelGrid


def _params(path: Path, calibration: Path, density: Path, every_n_frames: int) -> Path:
    """The replay graph's parameter file (params/replay.yaml's nodes) with this capture's files."""
    doc = {
        "gelsight": {"ros__parameters": {"source": "topic", "estimator": "classical",
                                         "calibration_file": str(calibration)}},
        "tactile_fusion": {"ros__parameters": {"grid_size": GRID, "density_file": str(density),
                                               "clock_offset_ns": 12_500_000,
                                               "field_every_n_frames": every_n_frames}},
    }
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


def _recorded(path: Path, topic: str) -> list[bytes]:
    """The CDR payloads recorded on ``topic`` (a fully qualified name)."""
    return [bytes(data) for _, _, _, data in open_recording(path).messages(topics=[topic])]


def _local_replay(recording: Path, params: Path, out: Path, *nodes: str) -> Path:
    """``tactile-field replay`` (of ``nodes`` only, when given), recording everything to ``out``."""
    only = ["--nodes", ",".join(nodes)] if nodes else []
    with contextlib.redirect_stdout(io.StringIO()):
        assert cli(["replay", str(recording), "--params", str(params), "--record", str(out), "--force",
                    "--quiet", *only]) == 0
    return out


@pytest.fixture(scope="module")
def capture(tmp_path_factory) -> Capture:
    out = tmp_path_factory.mktemp("cross_host")
    recording = small_capture(out, kind="plant", seed=3, gelsight_frames=60)
    calibration, density = replay_files(out, recording, GRID)
    # how many contact frames the capture holds: what the local host fuses with no field until the end
    first = _local_replay(recording, _params(out / "count.yaml", calibration, density, 0), out / "count.mcap")
    frames = len(_recorded(first, POINTS_TOPIC))
    assert frames >= 20, f"the capture should press often enough to fuse a field, fused {frames}"
    params = _params(out / "replay.yaml", calibration, density, frames)
    local = _local_replay(recording, params, out / "local.mcap")
    fields = [registry.decode(d, FIELD_TYPE, VoxelGrid) for d in _recorded(local, FIELD_TOPIC)]
    assert len(fields) == 2  # after the last frame and at shutdown: the same cloud, the same field
    assert np.array_equal(fields[0].values, fields[1].values)
    return Capture(recording, params, frames, fields[0])


def play_all(env: dict[str, str], recording: Path, log: Path, subscriptions: dict[str, int]) -> None:
    """``ros2 bag play`` that loses nothing to discovery.

    It starts paused and resumes once every topic has its subscriptions (``subscriptions``; 1, the
    recorder's, for the topics not named there).
    """
    topics = [t.name if t.name.startswith("/") else "/" + t.name for t in open_recording(recording).topics()]
    with RosProcess(["ros2", "bag", "play", "--start-paused", str(recording)], env, log_path=log) as play:
        wait_subscribed(env, {t: subscriptions.get(t, 1) for t in topics})
        time.sleep(DISCOVERY_MARGIN_S)
        resume = run_bounded(["ros2", "service", "call", "/rosbag2_player/resume",
                              "rosbag2_interfaces/srv/Resume"], env, START_TIMEOUT_S)
        assert resume.returncode == 0, resume.output
        done = play.wait(PLAY_TIMEOUT_S)
    assert done.returncode == 0, done.output


@dataclass
class RclpyRun:
    """What the rclpy graph did with the capture: the field it latched and what rosbag2 recorded of it."""

    field: VoxelGrid
    bag: Path


@pytest.fixture(scope="module")
def rclpy_run(ros2_install, capture, tmp_path_factory) -> RclpyRun:
    """``ros2 bag play`` of the capture into gelsight + tactile_fusion, ``ros2 bag record -s mcap -a`` alongside."""
    env, out = ros2_install, tmp_path_factory.mktemp("rclpy_run")
    params = ["--ros-args", "--params-file", str(capture.params)]
    with RosProcess(["ros2", "run", "tactile_field_ros", "gelsight", *params], env,
                    log_path=out / "gelsight.log") as gelsight, \
         RosProcess(["ros2", "run", "tactile_field_ros", "tactile_fusion", *params], env,
                    log_path=out / "tactile_fusion.log") as fusion:
        wait_subscribed(env, {"/gelsight/image_raw": 1, "/gelsight/contact_points": 1, "/mocap/gelsight/pose": 1,
                              "/mocap/object/pose": 1})
        with RosProcess(["ros2", "bag", "record", "-s", "mcap", "-a", "-o", str(out / "recorded")], env,
                        log_path=out / "record.log") as record:
            assert record.wait_for_output("Recording...", START_TIMEOUT_S), record.output_so_far()
            wait_subscribed(env, {FIELD_TOPIC: 1, POINTS_TOPIC: 1})
            play_all(env, capture.recording, out / "play.log", {"/gelsight/image_raw": 2,
                                                                 "/mocap/gelsight/pose": 2, "/mocap/object/pose": 2})
            try:
                cdr = take_latched(env, FIELD_TOPIC, FIELD_TYPE, out / "field.cdr", START_TIMEOUT_S)
            except AssertionError as exc:
                raise AssertionError(f"{exc}\ntactile_fusion: {fusion.output_so_far()[-2000:]}\n"
                                     f"gelsight: {gelsight.output_so_far()[-2000:]}") from None
            stopped = record.stop()
            assert stopped.returncode == 0, stopped.output
    return RclpyRun(registry.decode(cdr, FIELD_TYPE, VoxelGrid), out / "recorded")


def _assert_same_field(field: VoxelGrid, local: VoxelGrid) -> None:
    assert (field.frame_id, field.stamp, field.values.shape) == (local.frame_id, local.stamp, local.values.shape)
    np.testing.assert_array_equal(field.bounds_min, local.bounds_min)
    np.testing.assert_array_equal(field.bounds_max, local.bounds_max)
    np.testing.assert_array_equal(field.values, local.values)


def test_bag_play_into_the_rclpy_graph_fuses_the_local_hosts_field(rclpy_run, capture) -> None:
    _assert_same_field(rclpy_run.field, capture.local_field)
    assert int((capture.local_field.values > capture.local_field.values.min()).sum()) > 0


def test_what_ros2_bag_record_wrote_reads_back(rclpy_run, capture) -> None:
    """Every topic of the running graph, fully qualified, with the counts it carried; every message decodes."""
    recorded = open_recording(rclpy_run.bag)
    topics = {t.name: t for t in recorded.topics()}
    played = {t.name: t for t in open_recording(capture.recording).topics()}
    for name, t in played.items():
        fq = name if name.startswith("/") else "/" + name
        assert (topics[fq].type, topics[fq].count) == (t.type, t.count), fq
    assert topics[POINTS_TOPIC].count == capture.frames
    assert topics[FIELD_TOPIC].count == 1 and topics[FIELD_TOPIC].type == FIELD_TYPE
    assert topics["/gelsight/contact_points"].count == capture.frames
    decoded = sum(1 for _ in recorded.decoded())
    assert decoded == recorded.message_count() == sum(t.count for t in topics.values())


def test_tactile_field_replay_of_the_rosbag2_recording_fuses_the_same_field(rclpy_run, capture, tmp_path) -> None:
    """The bag rosbag2 wrote (fully qualified names, receive-time log stamps) replays into the local host.

    Only tactile_fusion runs: the bag already holds the rclpy gelsight's contact points, so the local
    fusion of them is a check of that node across hosts too.
    """
    out = _local_replay(rclpy_run.bag, capture.params, tmp_path / "again.mcap", "tactile_fusion")
    fields = [registry.decode(d, FIELD_TYPE, VoxelGrid) for d in _recorded(out, FIELD_TOPIC)]
    # the recording already holds the graph's own field; the replayed graph adds its two
    assert len(fields) == 3
    for field in fields:
        _assert_same_field(field, capture.local_field)
