# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The recorder executable subscribes and records each topic with its publishers' QoS, as rosbag2 does.

A latched field published before the recorder subscribed reaches it only through a transient_local
subscription, and the offered QoS written into the file is what ``ros2 bag play`` publishes with.
"""

from __future__ import annotations

import sys
import time
from pathlib import Path

import pytest
from ros2_support import RosProcess

from tactile_field_ros_msg_adapters.recording.qos import parse_qos_profiles
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_nodes.recorder import offered_qos_class

START_TIMEOUT_S = 90  # rclpy start-up and discovery on a loaded 2-core machine
#: After subscribing, for the subscriptions to match and the latched message to arrive.
SETTLE_S = 2.0

#: Publishes one latched and one best-effort String (before any recorder runs), then keeps spinning.
PUBLISHER = """
import rclpy
from rclpy.qos import DurabilityPolicy, QoSProfile, ReliabilityPolicy
from std_msgs.msg import String

rclpy.init()
node = rclpy.create_node("qos_publisher")
latched = node.create_publisher(String, "/field_like", QoSProfile(
    depth=1, reliability=ReliabilityPolicy.RELIABLE, durability=DurabilityPolicy.TRANSIENT_LOCAL))
sensor = node.create_publisher(String, "/sensor_like", QoSProfile(
    depth=5, reliability=ReliabilityPolicy.BEST_EFFORT, durability=DurabilityPolicy.VOLATILE))
latched.publish(String(data="the field"))
print("published", flush=True)
timer = node.create_timer(0.1, lambda: sensor.publish(String(data="a frame")))
try:
    rclpy.spin(node)
except KeyboardInterrupt:
    pass
"""


@pytest.mark.parametrize(("offers", "expected"), [
    ([], None),
    ([(True, True)], "latched"),
    ([(True, True), (True, False)], "reliable"),
    ([(True, False)], "reliable"),
    ([(True, True), (False, True)], "sensor"),
    ([(False, False)], "sensor"),
])
def test_the_qos_class_follows_every_publisher(offers: list[tuple[bool, bool]], expected: str | None) -> None:
    assert offered_qos_class(offers) == expected


def test_a_field_latched_before_the_recorder_started_is_recorded_latched(ros2_install: dict[str, str],
                                                                        tmp_path: Path) -> None:
    out = tmp_path / "qos.mcap"
    recorder_cmd = ["ros2", "run", "tactile_field_ros", "recorder", "--ros-args", "-p", f"path:={out}",
                    "-p", "topics:=/field_like,/sensor_like", "-p", "discovery_period_s:=0.2"]
    with RosProcess([sys.executable, "-c", PUBLISHER], ros2_install, log_path=tmp_path / "pub.log") as publisher:
        assert publisher.wait_for_output("published", START_TIMEOUT_S), publisher.output_so_far()
        with RosProcess(recorder_cmd, ros2_install, log_path=tmp_path / "recorder.log") as recorder:
            for topic in ("/field_like", "/sensor_like"):
                assert recorder.wait_for_output(f"recording {topic} (", START_TIMEOUT_S), recorder.output_so_far()
            time.sleep(SETTLE_S)
            recorded = recorder.stop(grace_s=30)
    assert recorded.returncode == 0, recorded.output[-3000:]
    rec = open_recording(out)
    topics = {t.name: t for t in rec.topics()}
    assert topics["/field_like"].count == 1, recorded.output[-3000:]
    [field_qos] = parse_qos_profiles(topics["/field_like"].offered_qos_profiles)
    assert (field_qos["reliability"], field_qos["durability"]) == ("reliable", "transient_local")
    [sensor_qos] = parse_qos_profiles(topics["/sensor_like"].offered_qos_profiles)
    assert sensor_qos["reliability"] == "best_effort"
