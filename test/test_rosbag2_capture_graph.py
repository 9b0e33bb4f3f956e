# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``ros2 bag record -s mcap -a`` beside the running capture graph; our reader and replay take its bag.

The capture graph is the four installed executables of ``capture.launch.py`` (camera on its synthetic
source, gelsight, mocap_relay, tactile_fusion), each started with ``ros2 run``. A rig process stands in
for the hardware: it publishes the GelSight Mini's images as the sensor's driver would and sends the
mocap stream as NatNet packets over UDP on loopback to the relay, both at the capture's pace.
"""

from __future__ import annotations

import contextlib
import io
import re
import socket
import time
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest
import yaml
from ros2_support import RosProcess
from rosbag2_support import START_TIMEOUT_S, replay_files, small_capture, start_rig, wait_subscribed

from tactile_field_ros.types import VoxelGrid
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_nodes.cli import main as cli

KIND, SEED, GELSIGHT_FRAMES, GRID = "plant", 3, 60, 24
FIELD_TYPE = "sensor_msgs/msg/PointCloud2"
#: The rig's streams last 8.3 s; start-up and a loaded machine take the rest.
RIG_TIMEOUT_S = 120.0
#: After the last frame, time for the graph's last messages to reach the recorder.
SETTLE_S = 2.0
#: tactile_fusion computes its field when it stops; the first field in a fresh installation compiles
#: the fusion kernels (numba, cached per installation): 10.7 s measured on the loaded 2-core machine.
FUSION_STOP_GRACE_S = 90.0
GRAPH_TOPICS = ("/camera/color/image_raw", "/camera/color/camera_info", "/gelsight/image_raw", "/gelsight/pressure",
                "/gelsight/contact_points", "/mocap/camera/pose", "/mocap/gelsight/pose", "/mocap/object/pose",
                "/tactile/points", "/tactile/field")


def _free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _params(path: Path, calibration: Path, density: Path, port: int) -> Path:
    doc = {
        "camera": {"ros__parameters": {"source": "synthetic", "synthetic_kind": KIND, "synthetic_seed": SEED,
                                       "width": 64, "height": 48, "rate_hz": 2.0}},
        "gelsight": {"ros__parameters": {"source": "topic", "estimator": "classical",
                                         "calibration_file": str(calibration)}},
        "mocap_relay": {"ros__parameters": {"local_address": "127.0.0.1", "data_port": port,
                                            "stamp_source": "natnet"}},
        "tactile_fusion": {"ros__parameters": {"grid_size": GRID, "density_file": str(density),
                                               "clock_offset_ns": 12_500_000}},
    }
    path.write_text(yaml.safe_dump(doc, sort_keys=False))
    return path


@dataclass
class Recorded:
    """The bag rosbag2 wrote from the running capture graph, its parameter file and what the rig sent."""

    bag: Path
    params: Path
    images: int
    natnet_frames: int


@pytest.fixture(scope="module")
def recorded(ros2_install, tmp_path_factory) -> Recorded:
    env, out = ros2_install, tmp_path_factory.mktemp("capture_graph")
    calibration, density = replay_files(out, small_capture(out, KIND, SEED, GELSIGHT_FRAMES), GRID)
    port = _free_udp_port()
    params = _params(out / "capture.yaml", calibration, density, port)
    with contextlib.ExitStack() as stack:
        nodes = {name: stack.enter_context(RosProcess(
            ["ros2", "run", "tactile_field_ros", name, "--ros-args", "--params-file", str(params)], env,
            log_path=out / f"{name}.log")) for name in ("gelsight", "tactile_fusion", "mocap_relay", "camera")}
        wait_subscribed(env, {"/gelsight/image_raw": 1, "/gelsight/contact_points": 1, "/mocap/gelsight/pose": 1,
                              "/mocap/object/pose": 1})
        with RosProcess(["ros2", "bag", "record", "-s", "mcap", "-a", "-o", str(out / "bag")], env,
                        log_path=out / "record.log") as record:
            assert record.wait_for_output("Recording...", START_TIMEOUT_S), record.output_so_far()
            trigger = out / "go"
            with start_rig(env, port, KIND, SEED, GELSIGHT_FRAMES, trigger, out / "rig.log") as rig:
                assert rig.wait_for_output("ready", START_TIMEOUT_S), rig.output_so_far()
                wait_subscribed(env, {t: 1 for t in GRAPH_TOPICS} | {"/gelsight/contact_points": 2,
                                                                     "/mocap/gelsight/pose": 2,
                                                                     "/mocap/object/pose": 2})
                trigger.touch()
                sent = rig.wait(RIG_TIMEOUT_S)
            counts = re.search(r"sent (\d+) images and (\d+) NatNet frames", sent.output)
            assert sent.returncode == 0 and counts, sent.output
            time.sleep(SETTLE_S)
            # tactile_fusion publishes the field as it stops (SIGINT), while the recorder still runs
            for name in ("camera", "mocap_relay", "gelsight", "tactile_fusion"):
                grace = FUSION_STOP_GRACE_S if name == "tactile_fusion" else 10.0
                done = nodes[name].stop(grace_s=grace)
                assert done.returncode == 0, f"{name} did not stop cleanly:\n{done.output[-2000:]}"
            time.sleep(SETTLE_S)
            stopped = record.stop()
            assert stopped.returncode == 0, stopped.output
    return Recorded(out / "bag", params, int(counts[1]), int(counts[2]))


def test_our_reader_reads_every_topic_and_message(recorded) -> None:
    rec = open_recording(recorded.bag)
    topics = {t.name: t for t in rec.topics()}
    assert set(GRAPH_TOPICS) <= set(topics)
    # the relay publishes /tf for every NatNet frame, and each body's pose while it is tracked
    assert topics["/tf"].count == recorded.natnet_frames > 900
    for body in ("camera", "gelsight", "object"):
        assert 0.9 * recorded.natnet_frames <= topics[f"/mocap/{body}/pose"].count <= recorded.natnet_frames
    assert topics["/camera/color/image_raw"].count >= 1
    assert topics["/gelsight/image_raw"].count == topics["/gelsight/pressure"].count == recorded.images
    frames = topics["/tactile/points"].count
    assert frames >= 20 and frames == topics["/gelsight/contact_points"].count
    assert topics["/tactile/field"].count == 1
    assert sum(1 for _ in rec.decoded()) == rec.message_count() == sum(t.count for t in topics.values())


def test_tactile_field_replay_of_the_bag_fuses_the_graphs_field(recorded, tmp_path) -> None:
    """tactile_fusion alone, in the local host, on what the graph recorded: the field the graph fused."""
    (live,) = [registry.decode(d, FIELD_TYPE, VoxelGrid) for _, _, _, d in
               open_recording(recorded.bag).messages(topics=["/tactile/field"])]
    with contextlib.redirect_stdout(io.StringIO()):
        assert cli(["replay", str(recorded.bag), "--params", str(recorded.params), "--nodes", "tactile_fusion",
                    "--record", str(tmp_path / "again.mcap"), "--quiet"]) == 0
    fields = [registry.decode(d, FIELD_TYPE, VoxelGrid) for _, _, _, d in
              open_recording(tmp_path / "again.mcap").messages(topics=["/tactile/field"])]
    # the graph's field (replayed from the bag) and the local fusion's, published as it stops
    final = [f for f in fields if f.stamp == live.stamp]
    assert len(final) == 2
    for field in final:
        np.testing.assert_array_equal(field.values, live.values)
        np.testing.assert_array_equal(field.bounds_min, live.bounds_min)
    assert int((live.values > live.values.min()).sum()) > 0
