# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""launch_test: ``capture.launch.py`` with ``record:=``: sensors -> fusion -> an MCAP three readers read.

Run by ``test/test_launch_graphs.py`` with the ``launch_test`` command from the colcon install (pytest
does not collect this file). In ``TACTILE_LAUNCH_INPUTS``: ``capture_graph.yaml`` (the camera on the
synthetic world, the relay on a loopback UDP port, gelsight listening to its topic) and a synthetic
capture whose GelSight images this test publishes over DDS and whose mocap poses it sends to the
relay as NatNet packets over real UDP, paced as recorded. After the launch stops, ``recorded.mcap``
must hold the camera, mocap, GelSight and fusion topics for our reader, rosbags and mcap-ros2-support.
"""

import os
import socket
import time
import unittest
from pathlib import Path
from typing import Any

import launch_testing
import launch_testing.asserts
import rclpy
import yaml
from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource

from tactile_field_ros.sensors.natnet import NatNetFrame, NatNetRigidBody, encode_frame_of_data
from tactile_field_ros.types import PoseSample, TactileCloud
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_msg_adapters.typestore import msg_class
from tactile_field_ros_nodes.camera import CameraNode
from tactile_field_ros_nodes.gelsight import GelSightNode
from tactile_field_ros_nodes.jobs.fuse import recording_metadata
from tactile_field_ros_nodes.mocap_relay import MocapRelayNode
from tactile_field_ros_nodes.rclpy_host import qos_profile
from tactile_field_ros_nodes.tactile_fusion import TactileFusionNode

INPUTS = Path(os.environ.get("TACTILE_LAUNCH_INPUTS", "."))
RECORDED = INPUTS / "recorded.mcap"
#: Replay the capture's sensor streams at this multiple of real time.
SPEEDUP = 2.0
DEADLINE_S = 90.0


def generate_test_description() -> LaunchDescription:
    """The package's capture launch file with the test's parameters and its recorder on."""
    share = get_package_share_directory("tactile_field_ros")
    capture = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(os.path.join(share, "launch", "capture.launch.py")),
        launch_arguments={"params": str(INPUTS / "capture_graph.yaml"), "record": str(RECORDED)}.items())
    return LaunchDescription([capture, launch_testing.actions.ReadyToTest()])


def relay_port() -> int:
    """The UDP port capture_graph.yaml gives the relay."""
    params = yaml.safe_load((INPUTS / "capture_graph.yaml").read_text())
    return int(params["mocap_relay"]["ros__parameters"]["data_port"])


def sensor_stream(capture: Path) -> list[tuple[int, str, Any]]:
    """(log time, 'gelsight' | 'natnet', CDR bytes | packet) of the capture, in log-time order.

    Poses of one mocap frame share a stamp; they go out as one FrameOfData with the capture's body ids.
    """
    ids = {name: body["id"] for name, body in recording_metadata(capture)["mocap"]["bodies"].items()}
    stream: list[tuple[int, str, Any]] = []
    frames: dict[int, tuple[int, list[NatNetRigidBody]]] = {}
    for message in open_recording(capture).messages():
        topic = message.topic.lstrip("/")
        if topic == GelSightNode.inputs()["image"].topic.lstrip("/"):
            stream.append((message.log_time_ns, "gelsight", bytes(message.data)))
        elif topic.startswith("mocap/") and topic.endswith("/pose"):
            sample = registry.decode(message.data, message.typename, PoseSample)
            body = NatNetRigidBody(ids[topic.split("/")[1]], tuple(map(float, sample.pose.position)),
                                   tuple(map(float, sample.pose.orientation)))
            frames.setdefault(sample.stamp, (message.log_time_ns, []))[1].append(body)
    for number, (stamp, (log_time, bodies)) in enumerate(sorted(frames.items())):
        frame = NatNetFrame(number, tuple(bodies), timestamp=stamp / 1e9)
        stream.append((log_time, "natnet", encode_frame_of_data(frame)))
    return sorted(stream, key=lambda item: item[0])


class TestCaptureGraph(unittest.TestCase):
    """GelSight images and NatNet packets in; fused contact points out."""

    def test_sensors_flow_into_fusion(self, proc_output: Any) -> None:
        proc_output.assertWaitFor("recording /gelsight/image_raw", timeout=DEADLINE_S)
        # Each node logs "ready" after its on_start: the relay is bound to its UDP port, and fusion has
        # compiled its field loops (seconds on a fresh install), so no paced frame passes unseen.
        for name in ("mocap_relay", "gelsight", "tactile_fusion"):
            proc_output.assertWaitFor(f"{name} ready", timeout=DEADLINE_S)
        rclpy.init()
        node = rclpy.create_node("capture_probe")
        udp = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
        try:
            image_port = GelSightNode.inputs()["image"]
            images = node.create_publisher(msg_class("sensor_msgs/msg/Image"), image_port.topic,
                                           qos_profile(image_port.qos))
            points_port = TactileFusionNode.outputs()["points"]
            points_type = registry.default_typename(TactileCloud)
            fused: list[TactileCloud] = []
            node.create_subscription(msg_class(points_type), points_port.topic,
                                     lambda m: fused.append(registry.from_msg(m, points_type, TactileCloud)),
                                     qos_profile(points_port.qos))
            end = time.monotonic() + DEADLINE_S
            while images.get_subscription_count() == 0 and time.monotonic() < end:
                rclpy.spin_once(node, timeout_sec=0.1)
            self.assertGreater(images.get_subscription_count(), 0, "gelsight never subscribed to its images")
            stream = sensor_stream(INPUTS / "capture.mcap")
            start_wall, start_log = time.monotonic(), stream[0][0]
            for log_time, kind, payload in stream:
                delay = (log_time - start_log) / 1e9 / SPEEDUP - (time.monotonic() - start_wall)
                if delay > 0:
                    rclpy.spin_once(node, timeout_sec=delay)
                if kind == "gelsight":
                    images.publish(payload)
                else:
                    udp.sendto(payload, ("127.0.0.1", relay_port()))
            end = time.monotonic() + DEADLINE_S
            while not fused and time.monotonic() < end:
                rclpy.spin_once(node, timeout_sec=0.1)
            self.assertTrue(fused, f"no fused contact points on {points_port.topic} within {DEADLINE_S} s")
            self.assertEqual(fused[0].frame_id, "object")
            time.sleep(2.0)  # the recorder's last chunk fills while the launch is still up
        finally:
            udp.close()
            node.destroy_node()
            rclpy.shutdown()


@launch_testing.post_shutdown_test()
class TestRecording(unittest.TestCase):
    """The recorder's MCAP, finished at shutdown, holds the graph's topics for three readers."""

    def expected_topics(self) -> set[str]:
        """Outputs of each node: the camera image, a mocap pose, the GelSight pressure, fused points and field."""
        ports = [CameraNode.outputs()["image"], MocapRelayNode.outputs()["gelsight_pose"],
                 GelSightNode.outputs()["pressure"], TactileFusionNode.outputs()["points"],
                 TactileFusionNode.outputs()["field"]]
        return {"/" + port.topic.lstrip("/") for port in ports}

    def test_exit_codes(self, proc_info: Any) -> None:
        launch_testing.asserts.assertExitCodes(proc_info)

    def test_our_reader(self) -> None:
        counts = {t.name: t.count for t in open_recording(RECORDED).topics()}
        print(f"recorded message counts: {counts}")
        for topic in self.expected_topics():
            self.assertGreater(counts.get(topic, 0), 0, f"{topic} not recorded: {counts}")

    def test_rosbags(self) -> None:
        from rosbags.highlevel import AnyReader

        with AnyReader([RECORDED]) as reader:
            seen = {c.topic for c in reader.connections if c.msgcount}
            for connection, _, raw in reader.messages([c for c in reader.connections
                                                       if c.topic in self.expected_topics()]):
                reader.deserialize(raw, connection.msgtype)
        self.assertTrue(self.expected_topics() <= seen, seen)

    def test_mcap_ros2_support(self) -> None:
        from mcap.reader import make_reader
        from mcap_ros2.decoder import DecoderFactory

        seen = set()
        with open(RECORDED, "rb") as f:
            for _, channel, _, _ in make_reader(f, decoder_factories=[DecoderFactory()]).iter_decoded_messages(
                    topics=sorted(self.expected_topics())):
                seen.add(channel.topic)
        self.assertEqual(seen, self.expected_topics())
