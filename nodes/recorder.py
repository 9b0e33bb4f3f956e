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
from dataclasses import dataclass
from typing import Any

from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.recording.topic_names import root_qualified, root_qualified_set
from tactile_field_ros_msg_adapters.recording.writer import McapRecorder
from tactile_field_ros_nodes.component import param
from tactile_field_ros_nodes.local_host import RawMessage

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
        # Fully qualified, as rosbag2 records them; a relative name given here is in the root namespace.
        self.topics = None if topics is None else root_qualified_set(topics)
        self._qos_of = qos_of
        self.recorder = McapRecorder(path, metadata=metadata, overwrite=overwrite, **recorder_options)
        self._declared: set[str] = set()
        self.count = 0

    def wants(self, topic: str) -> bool:
        """Record everything, or only the configured topics."""
        return self.topics is None or root_qualified(topic) in self.topics

    def declare(self, topic: str, typename: str, qos: str | None = None) -> None:
        """Declare a topic up front, so it is listed even if it never carries a message."""
        topic = root_qualified(topic)
        if topic in self._declared:
            return
        if qos is None:
            default = DEFAULT_QOS_BY_TYPE.get(typename, "reliable")
            qos = self._qos_of(topic, default) if self._qos_of else default
        self.recorder.add_topic(topic, typename, qos)
        self._declared.add(topic)

    def write(self, topic: str, typename: str, stamp_ns: int, payload: Any) -> None:
        """Serialize (or copy) one message into the recording."""
        topic = root_qualified(topic)
        self.declare(topic, typename)
        data = payload.data if isinstance(payload, RawMessage) else registry.encode(payload, typename)
        self.recorder.write(topic, stamp_ns, data)
        self.count += 1

    def close(self) -> None:
        """Finish the file: last chunk, summary, footer."""
        self.recorder.close()


@dataclass(frozen=True)
class RecorderParams:
    """Parameters of the recorder executable."""

    path: str = param("recording.mcap", "MCAP file to write (an existing file is not overwritten)")
    topics: str = param("", "comma-separated topics to record; empty: every topic with a known type")
    discovery_period_s: float = param(1.0, "how often new topics are looked for", low=0.05, high=60.0)


def offered_qos_class(offers: Iterable[tuple[bool, bool]]) -> str | None:
    """The QoS class to subscribe and record a topic with, from its publishers' (reliable, transient_local).

    Why, as rosbag2 adapts its request to the offers: a latched field published before the recorder
    subscribed reaches it only through a transient_local subscription, and the offered QoS it writes
    is what ``ros2 bag play`` publishes with (a field replayed best effort cannot reach a reliable
    subscriber). Reliable only if every publisher is, transient_local only if every one is. None
    while the topic has no publisher yet (it is looked at again at the next discovery).
    """
    offers = list(offers)
    if not offers:
        return None
    if not all(reliable for reliable, _ in offers):
        return "sensor"
    return "latched" if all(latched for _, latched in offers) else "reliable"


def make_recorder_node(**node_kwargs: Any) -> Any:
    """The rclpy recorder node: raw subscriptions, bytes to the file unchanged (rclpy must be initialized)."""
    from rclpy.node import Node
    from rclpy.qos import DurabilityPolicy, ReliabilityPolicy

    from tactile_field_ros_msg_adapters.typestore import has_type, msg_class
    from tactile_field_ros_nodes.rclpy_host import HandlerGuard, ParameterBinding, qos_profile

    class RecorderNode(Node):
        """Subscribes to the wanted topics as serialized messages and writes them to one MCAP file."""

        def __init__(self) -> None:
            super().__init__("recorder", **node_kwargs)
            self.parameters = ParameterBinding(self, RecorderParams)
            p = self.parameters.params
            # As rcl resolves them for this node (relative names under its namespace), like ros2 bag record.
            self.wanted = {self.resolve_topic_name(t.strip()) for t in p.topics.split(",") if t.strip()}
            self.recorder = McapRecorder(p.path)
            self.parameters.declare(on_change=lambda params: None)
            self.guard = HandlerGuard(self.get_logger())
            self.subscribed: set[str] = set()
            self.count = 0
            self.discover()
            self.create_timer(p.discovery_period_s, lambda: self.guard.call("<timer>", self.discover))
            self.get_logger().info(f"recorder ready: writing {p.path}")

        def discover(self) -> None:
            """Subscribe to every wanted topic that has appeared since the last look."""
            for topic, types in self.get_topic_names_and_types():
                if topic in self.subscribed or (self.wanted and topic not in self.wanted) or not types:
                    continue
                if not has_type(types[0]):
                    continue
                qos = offered_qos_class(
                    (info.qos_profile.reliability == ReliabilityPolicy.RELIABLE,
                     info.qos_profile.durability == DurabilityPolicy.TRANSIENT_LOCAL)
                    for info in self.get_publishers_info_by_topic(topic))
                if qos is None:
                    continue
                self.recorder.add_topic(topic, types[0], qos)
                self.create_subscription(msg_class(types[0]), topic,
                                         lambda data, t=topic: self.guard.call(t, self._write, t, data),
                                         qos_profile(qos), raw=True)
                self.subscribed.add(topic)
                self.get_logger().info(f"recording {topic} ({types[0]}, {qos})")

        def _write(self, topic: str, data: bytes) -> None:
            self.recorder.write(topic, self.get_clock().now().nanoseconds, bytes(data))
            self.count += 1

        @property
        def handler_errors(self) -> int:
            """Writes that failed with an error (a full disk, a bug)."""
            return sum(self.guard.errors.values())

        def shutdown(self) -> None:
            """Finish the file (last chunk, summary, footer) so every tool reads it."""
            self.guard.call("<shutdown>", self.recorder.close)
            self.get_logger().info(f"recorder stopped: {self.count} message(s) on {len(self.subscribed)} topic(s) "
                                   f"in {self.parameters.params.path}; {self.guard.summary()}")

    return RecorderNode()


def main(argv: list[str] | None = None) -> int:
    """``ros2 run tactile_field_ros recorder --ros-args -p path:=out.mcap -p topics:="a,b"``.

    Subscribes to the wanted topics as serialized (raw) messages, so bytes go to the file unchanged, with
    their publishers' QoS (:func:`offered_qos_class`), and picks up topics that appear later. ``topics``
    empty records every topic. Equivalent to ``ros2 bag record -s mcap``; it exists so one parameter file
    can describe a capture. Ctrl-C (or ``ros2 launch`` stopping) closes the file properly and exits 0.
    """
    from tactile_field_ros_nodes.rclpy_host import run_node

    return run_node("recorder", make_recorder_node, argv)
