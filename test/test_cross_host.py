# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""One capture, two hosts, one field: ``tactile-field replay`` and ``ros2 bag play`` into rclpy nodes.

The local host replays the recording through gelsight + tactile_fusion in one process; the rclpy
graph is the installed executables started with ``ros2 run``, each its own process, fed by the real
``ros2 bag play`` over DDS loopback. Both read the same parameter file, which has tactile_fusion
publish the field once the capture's last contact frame is fused: a graph that lost a frame never
publishes it, so "no field" and "a different field" both fail here.
"""

from __future__ import annotations

import contextlib
import io
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml
from ros2_support import RosProcess, run_bounded
from rosbag2_support import START_TIMEOUT_S, replay_files, small_capture, take_latched, wait_subscribed

from msg_adapters import registry
from msg_adapters.recording.reader import open_recording
from nodes.cli import main as cli
from tactile_field_ros.types import VoxelGrid

GRID = 24
FIELD_TYPE = "sensor_msgs/msg/PointCloud2"
#: Fully qualified names, as rosbag2 and the rclpy graph see them (the port names resolved in "/").
FIELD_TOPIC, POINTS_TOPIC = "/tactile/field", "/tactile/points"
#: The wall time the recording needs to play (8.3 s at rate 1) plus start-up on a loaded machine.
PLAY_TIMEOUT_S = 120.0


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


def _local_replay(recording: Path, params: Path, out: Path) -> Path:
    with contextlib.redirect_stdout(io.StringIO()):
        assert cli(["replay", str(recording), "--params", str(params), "--record", str(out), "--force",
                    "--quiet"]) == 0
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


def test_bag_play_into_the_rclpy_graph_fuses_the_local_hosts_field(ros2_install, capture, tmp_path) -> None:
    env = ros2_install
    params = ["--ros-args", "--params-file", str(capture.params)]
    with RosProcess(["ros2", "run", "tactile_field_ros", "gelsight", *params], env,
                    log_path=tmp_path / "gelsight.log") as gelsight, \
         RosProcess(["ros2", "run", "tactile_field_ros", "tactile_fusion", *params], env,
                    log_path=tmp_path / "tactile_fusion.log") as fusion:
        wait_subscribed(env, {"/gelsight/image_raw": 1, "/gelsight/contact_points": 1, "/mocap/gelsight/pose": 1,
                              "/mocap/object/pose": 1})
        play = run_bounded(["ros2", "bag", "play", str(capture.recording)], env, PLAY_TIMEOUT_S)
        assert play.returncode == 0, play.output
        try:
            cdr = take_latched(env, FIELD_TOPIC, FIELD_TYPE, tmp_path / "field.cdr", START_TIMEOUT_S)
        except AssertionError as exc:
            raise AssertionError(f"{exc}\ntactile_fusion: {fusion.output_so_far()[-2000:]}\n"
                                 f"gelsight: {gelsight.output_so_far()[-2000:]}") from None
    field = registry.decode(cdr, FIELD_TYPE, VoxelGrid)
    local = capture.local_field
    assert (field.frame_id, field.stamp, field.values.shape) == (local.frame_id, local.stamp, local.values.shape)
    np.testing.assert_array_equal(field.bounds_min, local.bounds_min)
    np.testing.assert_array_equal(field.bounds_max, local.bounds_max)
    np.testing.assert_array_equal(field.values, local.values)
    assert int((local.values > local.values.min()).sum()) > 0
