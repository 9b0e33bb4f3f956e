# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Our ``rosbag2`` metadata record, field by field, against what ``ros2 bag record -s mcap`` writes.

rosbag2's MCAP storage parses that record before anything else; one field of the wrong YAML kind
and ``ros2 bag info`` / ``play`` refuse the whole file. The reference bag is recorded here, under the
ROS 2 in use, from a publisher offering the QoS the rclpy host gives each of our port classes.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest
import yaml
from mcap.reader import make_reader
from ros2_support import RosProcess, run_bounded
from rosbag2_support import REFERENCE_CUSTOM_DATA, REFERENCE_TOPICS, START_TIMEOUT_S, record_reference_bag

from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.recording import McapRecorder
from tactile_field_ros_msg_adapters.recording.bag_metadata import (
    ROSBAG2_METADATA_KEY,
    ROSBAG2_METADATA_NAME,
    TopicRecord,
    bag_metadata_dict,
    bag_metadata_yaml,
    parse_bag_metadata,
)
from tactile_field_ros_msg_adapters.recording.qos import dump_qos_profiles, parse_qos_profiles, resolve_qos
from tactile_field_ros_msg_adapters.recording.recover import recover

Header = ts.msg_class("std_msgs/msg/Header")
Time = ts.msg_class("builtin_interfaces/msg/Time")


def _records(path: Path) -> list[str]:
    """Every ``rosbag2`` metadata record's text, in file order (rosbag2 writes one at open, one at close)."""
    with path.open("rb") as f:
        return [m.metadata[ROSBAG2_METADATA_KEY] for m in make_reader(f).iter_metadata()
                if m.name == ROSBAG2_METADATA_NAME]


def _statistics(path: Path) -> Any:
    with path.open("rb") as f:
        return make_reader(f).get_summary().statistics


@pytest.fixture(scope="module")
def reference(ros2, tmp_path_factory) -> Path:
    return record_reference_bag(tmp_path_factory.mktemp("rosbag2_reference"), ros2)


@pytest.fixture(scope="module")
def ours(tmp_path_factory) -> Path:
    """Our recording of the reference topics, QoS classes and custom data."""
    path = tmp_path_factory.mktemp("ours") / "ours.mcap"
    with McapRecorder(path, metadata=dict(REFERENCE_CUSTOM_DATA)) as rec:
        for topic, typename, qos in REFERENCE_TOPICS:
            rec.add_topic(topic, typename, qos)
        for i in range(5):
            stamp = 1_767_225_600_000_000_000 + i * 50_000_000
            for topic, typename, _ in REFERENCE_TOPICS:
                msg = ts.msg_class(typename)(header=Header(stamp=Time(sec=stamp // 10**9, nanosec=stamp % 10**9),
                                                           frame_id="object"))
                rec.write_message(topic, stamp + 1, msg)
    return path


def _kind(value: Any) -> str:
    """A YAML node's kind as yaml-cpp's converters see it (a scalar converts to int, str or bool alike)."""
    if isinstance(value, dict):
        return "map"
    if isinstance(value, list):
        return "seq"
    return "null" if value is None else "scalar"


#: Mappings whose keys are the user's, kept by rosbag2 in an unordered_map: their order is arbitrary.
_UNORDERED = ("custom_data",)


def _shape(value: Any) -> Any:
    """Keys in order and node kinds, recursively; the items of a sequence must all share one shape."""
    if isinstance(value, dict):
        out = [(key, sorted(_shape(v)) if key in _UNORDERED and isinstance(v, dict) else
                _shape(v) if isinstance(v, dict | list) else _kind(v)) for key, v in value.items()]
        return out
    if isinstance(value, list):
        shapes = {repr(_shape(v)) if isinstance(v, dict | list) else _kind(v) for v in value}
        assert len(shapes) <= 1, f"sequence items of different shapes: {shapes}"
        return ["seq of", shapes.pop() if shapes else "nothing"]
    return _kind(value)


def _check_consistent(doc: dict[str, Any], path: Path) -> None:
    """The relations between a record's figures and its file that rosbag2's own record holds too."""
    stats = _statistics(path)
    assert doc["message_count"] == stats.message_count == sum(t["message_count"]
                                                              for t in doc["topics_with_message_count"])
    assert doc["starting_time"]["nanoseconds_since_epoch"] == stats.message_start_time
    assert doc["duration"]["nanoseconds"] == stats.message_end_time - stats.message_start_time
    assert doc["relative_file_paths"] == [path.name]
    (file_info,) = doc["files"]
    assert file_info == {"path": path.name, "starting_time": doc["starting_time"], "duration": doc["duration"],
                         "message_count": doc["message_count"]}


def test_record_has_rosbag2s_fields_in_order_and_kind(reference, ours) -> None:
    theirs, mine = parse_bag_metadata(_records(reference)[-1]), parse_bag_metadata(_records(ours)[-1])
    assert _shape(mine) == _shape(theirs)
    # the field that made rosbag2 refuse our files: a sequence of profiles, not the quoted text form
    for topic in mine["topics_with_message_count"]:
        assert _kind(topic["topic_metadata"]["offered_qos_profiles"]) == "seq"


def test_record_values_match_rosbag2s(reference, ours) -> None:
    theirs, mine = parse_bag_metadata(_records(reference)[-1]), parse_bag_metadata(_records(ours)[-1])
    for key in ("version", "storage_identifier", "compression_format", "compression_mode", "ros_distro"):
        assert mine[key] == theirs[key], key
    # strings, as yaml-cpp reads them back, though rosbag2 writes seed: 3 plain and we write '3'
    assert mine["custom_data"] == theirs["custom_data"] == REFERENCE_CUSTOM_DATA
    by_name = {t["topic_metadata"]["name"]: t["topic_metadata"] for t in theirs["topics_with_message_count"]}
    assert sorted(by_name) == sorted(t for t, _, _ in REFERENCE_TOPICS)
    for topic in mine["topics_with_message_count"]:
        meta = topic["topic_metadata"]
        assert meta == by_name[meta["name"]], meta["name"]
    _check_consistent(theirs, reference)
    _check_consistent(mine, ours)


def test_record_text_is_rosbag2s_given_its_figures(reference) -> None:
    """Fed the reference bag's own figures, our text is rosbag2's byte for byte, custom_data aside.

    yaml-cpp writes a custom value plain where PyYAML quotes it (``seed: 3`` / ``seed: '3'``); both
    read back as the same strings, which test_record_values_match_rosbag2s checks.
    """
    theirs = _records(reference)[-1]
    doc = parse_bag_metadata(theirs)
    topics = [TopicRecord(t["topic_metadata"]["name"], t["topic_metadata"]["type"],
                          dump_qos_profiles(t["topic_metadata"]["offered_qos_profiles"]),
                          t["topic_metadata"]["type_description_hash"], t["message_count"])
              for t in doc["topics_with_message_count"]]
    start = doc["starting_time"]["nanoseconds_since_epoch"]
    mine = bag_metadata_yaml(file_name=reference.name, topics=topics, start_ns=start,
                             end_ns=start + doc["duration"]["nanoseconds"], message_count=doc["message_count"],
                             compression="none", custom_data=doc["custom_data"])

    def without_custom_data(text: str) -> str:
        head, rest = text.split("\ncustom_data:\n", 1)
        return head + "\n" + rest[rest.index("\nros_distro:"):]

    assert without_custom_data(mine) == without_custom_data(theirs)


def test_channel_metadata_matches_rosbag2s(reference, ours) -> None:
    def channels(path: Path) -> dict[str, dict[str, str]]:
        with path.open("rb") as f:
            return {c.topic: dict(c.metadata) for c in make_reader(f).get_summary().channels.values()}

    assert channels(ours) == channels(reference)


def test_metadata_yaml_is_the_same_mapping(reference) -> None:
    """A bag directory's metadata.yaml wraps what the record holds; our reader takes either form."""
    from_dir = parse_bag_metadata((reference.parent / "metadata.yaml").read_text())
    assert from_dir == parse_bag_metadata(_records(reference)[-1])


def test_record_of_a_bag_without_messages_matches_rosbag2s(ros2, tmp_path) -> None:
    with RosProcess(["ros2", "bag", "record", "-s", "mcap", "-o", str(tmp_path / "empty"), "/nobody_publishes"],
                    ros2, log_path=tmp_path / "record.log") as rec:
        assert rec.wait_for_output("Recording...", START_TIMEOUT_S), rec.output_so_far()
        assert rec.stop().returncode == 0
    (theirs_path,) = (tmp_path / "empty").glob("*.mcap")
    theirs = parse_bag_metadata(_records(theirs_path)[-1])
    with McapRecorder(tmp_path / "ours.mcap") as rec:
        rec.add_topic("/status", "std_msgs/msg/String")
    mine = parse_bag_metadata(_records(tmp_path / "ours.mcap")[-1])
    for key in ("duration", "starting_time", "message_count", "custom_data"):
        assert mine[key] == theirs[key], key
    assert mine["files"][0]["starting_time"] == theirs["files"][0]["starting_time"]
    assert run_bounded(["ros2", "bag", "info", str(tmp_path / "ours.mcap")], ros2, 60).returncode == 0


def test_ros2_bag_info_reads_ours_and_its_recovered_copy(ros2, ours, tmp_path) -> None:
    recovered = tmp_path / "recovered.mcap"
    recover(ours, recovered)
    for path in (ours, recovered):
        done = run_bounded(["ros2", "bag", "info", str(path)], ros2, 60)
        assert done.returncode == 0, done.output
        assert "/tactile/field | Type: sensor_msgs/msg/PointCloud2 | Count: 5" in done.output


def test_qos_text_forms_rosbag2_has_written() -> None:
    ours = dump_qos_profiles([resolve_qos("latched")])
    assert parse_qos_profiles(ours) == [resolve_qos("latched")]
    assert parse_qos_profiles("") == []
    # before version 9 policies were enum integers; rosbag2's parser tells the forms apart per profile
    humble = "- history: 1\n  depth: 10\n  reliability: 1\n  durability: 2\n  deadline:\n    sec: 0\n    nsec: 0"
    assert parse_qos_profiles(humble)[0]["reliability"] == 1
    for bad in ("history: [", "just text", "- 1\n- 2"):
        with pytest.raises(ValueError, match="offered_qos_profiles"):
            parse_qos_profiles(bad)


def test_unreadable_records_are_refused_with_their_field() -> None:
    for custom in ("custom_data:\n  a: [1, 2]", "custom_data:\n  a:\n    b: c"):
        with pytest.raises(ValueError, match="custom_data"):
            parse_bag_metadata(f"version: 9\n{custom}")
    assert parse_bag_metadata("version: 9\ncustom_data: ~")["custom_data"] is None
    for not_a_mapping in ("- 1", "rosbag2_bagfile_information: 5", "version: [", "'text'"):
        with pytest.raises(ValueError, match="serialized_metadata"):
            parse_bag_metadata(not_a_mapping)


def test_unreadable_foreign_qos_text_keeps_the_record_readable() -> None:
    doc = bag_metadata_dict(file_name="x.mcap", topics=[TopicRecord("/a", "std_msgs/msg/String", "{{{", "", 1)],
                            start_ns=5, end_ns=5, message_count=1, custom_data=None)
    assert doc["topics_with_message_count"][0]["topic_metadata"]["offered_qos_profiles"] == []
    assert yaml.safe_load(yaml.safe_dump(doc)) == doc
