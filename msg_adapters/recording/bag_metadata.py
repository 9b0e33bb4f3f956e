# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The ``rosbag2`` metadata record: BagMetadata (version 9) as YAML.

Why: rosbag2 reads topic QoS, type hashes and counts from this record when a bare
``.mcap`` is played or reindexed; writing it makes our files look like ``ros2 bag record``'s.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import yaml

ROSBAG2_METADATA_NAME = "rosbag2"
ROSBAG2_METADATA_KEY = "serialized_metadata"
BAG_METADATA_VERSION = 9


@dataclass
class TopicRecord:
    """What the writer knows about one topic at close."""

    name: str
    type: str
    qos_yaml: str
    type_hash: str
    count: int


def bag_metadata_yaml(*, file_name: str, topics: list[TopicRecord], start_ns: int, end_ns: int,
                      message_count: int, compression: str, custom_data: dict[str, str] | None) -> str:
    """Serialise BagMetadata v9 the way rosbag2_storage's YAML emitter lays it out."""
    duration = max(0, end_ns - start_ns) if message_count else 0
    start = start_ns if message_count else 0
    doc: dict[str, Any] = {
        "version": BAG_METADATA_VERSION,
        "storage_identifier": "mcap",
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": message_count,
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": t.name, "type": t.type, "serialization_format": "cdr",
                    "offered_qos_profiles": t.qos_yaml, "type_description_hash": t.type_hash,
                },
                "message_count": t.count,
            }
            for t in topics
        ],
        # rosbag2's compression_* describe *file* compression; MCAP chunk compression is internal.
        "compression_format": "",
        "compression_mode": "",
        "relative_file_paths": [file_name],
        "files": [{
            "path": file_name, "starting_time": {"nanoseconds_since_epoch": start},
            "duration": {"nanoseconds": duration}, "message_count": message_count,
        }],
        "custom_data": dict(custom_data or {}) or None,
        "ros_distro": "jazzy",
    }
    del compression  # recorded in the chunks themselves
    return yaml.safe_dump(doc, sort_keys=False, default_flow_style=False)


def parse_bag_metadata(text: str) -> dict[str, Any]:
    """Parse a ``serialized_metadata`` YAML (any version); tolerates the wrapped metadata.yaml form."""
    data = yaml.safe_load(text) or {}
    if not isinstance(data, dict):
        raise ValueError("serialized_metadata: expected a YAML mapping")
    return data.get("rosbag2_bagfile_information", data)
