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


def main() -> int:
    """``ros2 run tactile_field_ros recorder``: points at the standard rosbag2 recorder."""
    import sys

    print("recorder: on a ROS 2 workstation record with `ros2 bag record -s mcap <topics>`; our MCAP files and "
          "rosbag2's are interchangeable. Without ROS, `tactile-field run PARAMS --record OUT.mcap` records.",
          file=sys.stderr)
    return 0
