# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Recordings and names: ours hold fully qualified names as rosbag2 writes them; older ones still replay.

Also the CLI side: remapping rules given the ROS way reach the graph, and a bad rule is one line.
"""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

from tactile_field_ros.types import PressureMap
from tactile_field_ros_msg_adapters.recording import open_recording
from tactile_field_ros_msg_adapters.recording.writer import McapRecorder
from tactile_field_ros_msg_adapters.registry import encode
from tactile_field_ros_nodes.cli import main as cli
from tactile_field_ros_nodes.component import Component, In, Out
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.local_host import LocalHost
from tactile_field_ros_nodes.recorder import RecorderSink
from tactile_field_ros_nodes.replay import replay_source


def _pressure(stamp: int) -> PressureMap:
    return PressureMap(stamp, "gelsight_skin", np.full((3, 4), 0.25, np.float32))


class Halver(Component):
    """Takes pressure maps, publishes them halved (a relative in and out port)."""

    name = "halver"
    pressure = In("gelsight/pressure", PressureMap)
    halved = Out("halved", PressureMap)

    def on_pressure(self, msg: PressureMap) -> None:
        """Publish the map at half the value."""
        self.halved.publish(PressureMap(msg.stamp, msg.frame_id, msg.values * 0.5))


def test_capture_recordings_hold_fully_qualified_names(tmp_path):
    path = tmp_path / "capture.mcap"
    record_stream([("gelsight/pressure", t, _pressure(t)) for t in (1, 2)] + [("/tf_like/pressure", 3, _pressure(3))],
                  path, {"kind": "test"})
    assert {t.name: t.count for t in open_recording(path).topics()} == {"/gelsight/pressure": 2,
                                                                       "/tf_like/pressure": 1}
    # A filter naming the topic either way finds it.
    assert len(list(open_recording(path).messages(topics=["gelsight/pressure"]))) == 2
    assert len(list(open_recording(path).messages(topics=["/gelsight/pressure"]))) == 2
    cursor = open_recording(path).cursor()  # the rosbag2-style reader filters the same way
    cursor.set_filter(["tf_like/pressure"])
    assert cursor.has_next() and cursor.read_next()[0] == "/tf_like/pressure" and not cursor.has_next()


def test_a_recording_with_relative_names_still_replays(tmp_path):
    old = tmp_path / "old.mcap"
    with McapRecorder(old) as rec:  # what this package wrote before: relative names
        rec.add_topic("gelsight/pressure", "sensor_msgs/msg/Image", "sensor")
        for t in (1, 2, 3):
            rec.write("gelsight/pressure", t, encode(_pressure(t)))
    assert [t.name for t in open_recording(old).topics()] == ["gelsight/pressure"]
    out = tmp_path / "out.mcap"
    host = LocalHost([Halver()])
    host.add_sink(RecorderSink(out, topics=["halved"], qos_of=host.topic_qos))
    host.add_source(replay_source(old))
    with host:
        stats = host.run()
    assert stats.delivered["/gelsight/pressure"] == 3
    # The sink was asked for 'halved' and records the fully qualified name; nothing else.
    assert {t.name: t.count for t in open_recording(out).topics()} == {"/halved": 3}


def test_replay_cli_takes_ros_remapping_rules(tmp_path, capsys):
    rec = tmp_path / "field.mcap"
    from tactile_field_ros.planning.scenes import synthetic_field

    grid = synthetic_field("heavy", n=16, seed=0)
    record_stream([("/robot/tactile/predicted_field", grid.stamp, grid)], rec, {"kind": "test"})
    params = tmp_path / "planner.yaml"
    params.write_text("planner:\n  ros__parameters:\n    tau: 0.09\n    time_limit: 0.3\n")

    def delivered(*extra: str) -> int:
        assert cli(["replay", str(rec), "--params", str(params), "--quiet", *extra]) == 0
        line = next(ln for ln in capsys.readouterr().out.splitlines() if ln.startswith("delivered"))
        return int(line.split()[1])

    assert delivered() == 0  # the planner listens on /tactile/predicted_field
    assert delivered("--ros-args", "-r", "__ns:=/robot") == 1
    assert delivered("-r", "planner:tactile/predicted_field:=/robot/tactile/predicted_field") == 1
    assert cli(["replay", str(rec), "--params", str(params), "-r", "tactile/field"]) == 1
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "remap rule 'tactile/field'" in err[0]


@pytest.mark.skipif(importlib.util.find_spec("rclpy") is None,
                    reason="rclpy not importable: source a ROS 2 Jazzy (scripts/ros2_env.sh)")
def test_rclpy_recorder_resolves_its_topics_for_its_namespace(tmp_path):
    import rclpy
    from rclpy.parameter import Parameter

    from tactile_field_ros_nodes.recorder import make_recorder_node

    context = rclpy.Context()
    rclpy.init(context=context)
    try:
        node = make_recorder_node(
            namespace="/robot", context=context,
            parameter_overrides=[Parameter("path", value=str(tmp_path / "r.mcap")),
                                 Parameter("topics", value="tactile/field, /tf,~/debug")])
        try:
            assert node.wanted == {"/robot/tactile/field", "/tf", "/robot/recorder/debug"}
        finally:
            node.shutdown()
            node.destroy_node()
    finally:
        rclpy.shutdown(context=context)
