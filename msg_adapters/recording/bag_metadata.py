# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The ``rosbag2`` metadata record: BagMetadata (version 9) as YAML, laid out as rosbag2 writes it.

Why: rosbag2's MCAP storage parses this record before anything else when a bare ``.mcap`` is
opened (``ros2 bag info``, ``ros2 bag play``, reindex); a field of the wrong YAML kind makes it
refuse the whole file ("yaml-cpp: ... bad conversion"). Every field, its order and its kind
follow ``rosbag2_storage/yaml.hpp`` (Jazzy) and what ``ros2 bag record -s mcap`` writes; the
tests compare them with a bag the real recorder wrote.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import yaml

from .qos import parse_qos_profiles

ROSBAG2_METADATA_NAME = "rosbag2"
ROSBAG2_METADATA_KEY = "serialized_metadata"
BAG_METADATA_VERSION = 9
#: metadata.yaml wraps the same mapping under this key.
BAGFILE_INFORMATION_KEY = "rosbag2_bagfile_information"
#: rosbag2's starting time of a bag without messages: ``time_point::max()`` in nanoseconds.
NO_MESSAGES_START_NS = 2**63 - 1


@dataclass
class TopicRecord:
    """What the writer knows about one topic at close."""

    name: str
    type: str
    #: the channel's ``offered_qos_profiles`` text (our own, or copied from another file by ``recover``)
    qos_yaml: str
    type_hash: str
    count: int


class _YamlCppStyleDumper(yaml.SafeDumper):
    """PyYAML laid out like yaml-cpp's emitter: block sequences indented under their key, ``~``, ``""``."""

    def increase_indent(self, flow: bool = False, indentless: bool = False) -> None:
        super().increase_indent(flow, False)


def _represent_none(dumper: yaml.SafeDumper, _: None) -> yaml.ScalarNode:
    return dumper.represent_scalar("tag:yaml.org,2002:null", "~")


def _represent_str(dumper: yaml.SafeDumper, value: str) -> yaml.ScalarNode:
    if not value:
        return dumper.represent_scalar("tag:yaml.org,2002:str", "", style='"')
    return dumper.represent_str(value)


_YamlCppStyleDumper.add_representer(type(None), _represent_none)
_YamlCppStyleDumper.add_representer(str, _represent_str)


def _offered_profiles(topic: TopicRecord) -> list[dict[str, Any]]:
    """The topic's profiles as a YAML sequence (v9); a foreign channel's unreadable text gives none.

    ``recover`` copies channels from damaged files as they are; one unreadable QoS text must not make
    the record itself unreadable (the channel keeps its text, which rosbag2 parses on its own).
    """
    try:
        return parse_qos_profiles(topic.qos_yaml)
    except ValueError:
        return []


def bag_metadata_dict(*, file_name: str, topics: list[TopicRecord], start_ns: int, end_ns: int,
                      message_count: int, custom_data: dict[str, str] | None) -> dict[str, Any]:
    """BagMetadata v9 as rosbag2's ``convert<BagMetadata>::encode`` builds it (same keys, order, kinds)."""
    duration = max(0, end_ns - start_ns) if message_count else 0
    start = start_ns if message_count else NO_MESSAGES_START_NS
    return {
        "version": BAG_METADATA_VERSION,
        "storage_identifier": "mcap",
        "duration": {"nanoseconds": duration},
        "starting_time": {"nanoseconds_since_epoch": start},
        "message_count": message_count,
        "topics_with_message_count": [
            {
                "topic_metadata": {
                    "name": t.name, "type": t.type, "serialization_format": "cdr",
                    "offered_qos_profiles": _offered_profiles(t), "type_description_hash": t.type_hash,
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
        "custom_data": dict(custom_data) if custom_data else None,
        "ros_distro": "jazzy",
    }


def dump_bag_metadata(doc: dict[str, Any]) -> str:
    """YAML text of a BagMetadata mapping in yaml-cpp's layout (no line folding, no final newline)."""
    return yaml.dump(doc, Dumper=_YamlCppStyleDumper, sort_keys=False, default_flow_style=False,
                     width=1 << 30, allow_unicode=True).rstrip("\n")


def bag_metadata_yaml(*, file_name: str, topics: list[TopicRecord], start_ns: int, end_ns: int,
                      message_count: int, compression: str, custom_data: dict[str, str] | None) -> str:
    """The ``serialized_metadata`` text of the record (``compression`` lives in the chunks, not here)."""
    del compression
    return dump_bag_metadata(bag_metadata_dict(file_name=file_name, topics=topics, start_ns=start_ns,
                                               end_ns=end_ns, message_count=message_count,
                                               custom_data=custom_data))


def parse_bag_metadata(text: str) -> dict[str, Any]:
    """Parse a ``serialized_metadata`` YAML (any version); tolerates the wrapped metadata.yaml form.

    ``custom_data`` is rosbag2's string -> string map: rosbag2 writes ``seed: 3`` plain, and reads it
    back as the string "3", so its values are read untyped here too (not as YAML's int 3).
    """
    try:
        data = yaml.safe_load(text) or {}
        untyped = yaml.load(text, Loader=yaml.BaseLoader) or {}
    except yaml.YAMLError as exc:
        raise ValueError(f"serialized_metadata: not valid YAML ({exc.__class__.__name__})") from None
    info = data.get(BAGFILE_INFORMATION_KEY, data) if isinstance(data, dict) else None
    if not isinstance(info, dict):
        raise ValueError("serialized_metadata: expected a YAML mapping")
    if isinstance(info.get("custom_data"), dict):
        custom = untyped.get(BAGFILE_INFORMATION_KEY, untyped).get("custom_data")
        if not all(isinstance(v, str) for v in custom.values()):
            raise ValueError("serialized_metadata: custom_data must map names to strings")
        info["custom_data"] = custom
    return info
