# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The recorder: writes topics to an MCAP file as rosbag2 would.

In the local host it is a sink that sees every message; core objects are serialized to CDR with
``msg_adapters``, raw messages from a replay are copied byte for byte. On a ROS workstation
``ros2 bag record -s mcap`` does the same job; the ``recorder`` executable exists so that one
parameter file can describe a whole capture setup.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from typing import Any

from msg_adapters import registry
from msg_adapters.recording.writer import McapRecorder
from nodes.local_host import RawMessage

#: QoS a recorded topic is declared with when its publisher is not known (rosbag2 records what it sees).
DEFAULT_QOS_BY_TYPE = {
    "sensor_msgs/msg/Image": "sensor",
    "sensor_msgs/msg/CameraInfo": "sensor",
    "geometry_msgs/msg/PoseStamped": "sensor",
}


class RecorderSink:
    """A local-host sink writing the topics it wants into an MCAP recording."""

    def __init__(
        self,
        path: str | os.PathLike[str],
        *,
        topics: Iterable[str] | None = None,
        metadata: dict[str, str] | None = None,
        qos_of: Callable[[str, str], str] | None = None,
        overwrite: bool = False,
        **recorder_options: Any,
    ) -> None:
        self.topics = None if topics is None else set(topics)
        self._qos_of = qos_of
        self.recorder = McapRecorder(path, metadata=metadata, overwrite=overwrite, **recorder_options)
        self._declared: set[str] = set()
        self.count = 0

    def wants(self, topic: str) -> bool:
        """Record everything, or only the configured topics."""
        return self.topics is None or topic in self.topics

    def declare(self, topic: str, typename: str, qos: str | None = None) -> None:
        """Declare a topic up front, so it is listed even if it never carries a message."""
        if topic in self._declared:
            return
        if qos is None:
            default = DEFAULT_QOS_BY_TYPE.get(typename, "reliable")
            qos = self._qos_of(topic, default) if self._qos_of else default
        self.recorder.add_topic(topic, typename, qos)
        self._declared.add(topic)

    def write(self, topic: str, typename: str, stamp_ns: int, payload: Any) -> None:
        """Serialize (or copy) one message into the recording."""
        self.declare(topic, typename)
        data = payload.data if isinstance(payload, RawMessage) else registry.encode(payload, typename)
        self.recorder.write(topic, stamp_ns, data)
        self.count += 1

    def close(self) -> None:
        """Finish the file: last chunk, summary, footer."""
        self.recorder.close()


def main(argv: list[str] | None = None) -> int:
    """``ros2 run tactile_field_ros recorder --ros-args -p path:=out.mcap -p topics:="a,b"``.

    Subscribes to the wanted topics as serialized (raw) messages, so bytes go to the file unchanged, and
    picks up topics that appear later (checked every second). ``topics`` empty records every topic.
    Equivalent to ``ros2 bag record -s mcap``; it exists so one parameter file can describe a capture.
    Not exercised by the test suite (no rclpy here): the sink above is what the tests cover.
    """
    import sys

    try:
        import rclpy
        from rclpy.qos import qos_profile_sensor_data
    except ImportError:
        print("recorder: rclpy is not available; without ROS record with `tactile-field run PARAMS --record OUT`",
              file=sys.stderr)
        return 1
    from msg_adapters.typestore import has_type, msg_class

    rclpy.init(args=argv if argv is not None else sys.argv)
    node = rclpy.create_node("recorder")
    path = node.declare_parameter("path", "recording.mcap").value
    wanted = {t for t in str(node.declare_parameter("topics", "").value).split(",") if t}
    recorder = McapRecorder(path)
    subscribed: set[str] = set()

    def discover() -> None:
        for topic, types in node.get_topic_names_and_types():
            if topic in subscribed or (wanted and topic not in wanted) or not types or not has_type(types[0]):
                continue
            recorder.add_topic(topic, types[0], "sensor")
            node.create_subscription(
                msg_class(types[0]), topic,
                lambda data, t=topic: recorder.write(t, node.get_clock().now().nanoseconds, bytes(data)),
                qos_profile_sensor_data, raw=True)
            subscribed.add(topic)
            node.get_logger().info(f"recording {topic} ({types[0]})")

    discover()
    node.create_timer(1.0, discover)
    try:
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        recorder.close()
        node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0
