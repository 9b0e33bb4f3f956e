# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Our reader on MCAP files written by real rosbag2 and other tools, against the listed answers."""

from __future__ import annotations

import hashlib
import json
import math

import numpy as np
import pytest

from tactile_field_ros_msg_adapters.recording import (
    McapRecording,
    UnsupportedEncodingError,
    format_info,
    open_recording,
)

EXPECTED = None


def _expected(external_dir):
    global EXPECTED
    if EXPECTED is None:
        EXPECTED = json.loads((external_dir / "EXPECTED_mcap_ros2.json").read_text())
    return EXPECTED


def _files():
    from conftest import _external_dir

    path = _external_dir() / "EXPECTED_mcap_ros2.json"
    return sorted(json.loads(path.read_text())) if path.is_file() else []


def _same(expected, actual, where="msg"):
    """Recursive comparison of a JSON-decoded reference against a rosbags message."""
    if isinstance(expected, dict) and set(expected) == {"__bytes_hex__"}:
        assert bytes(np.asarray(actual, dtype=np.uint8)).hex() == expected["__bytes_hex__"], where
    elif isinstance(expected, dict):
        for key, value in expected.items():
            _same(value, getattr(actual, key), f"{where}.{key}")
    elif isinstance(expected, list):
        if hasattr(actual, "__dataclass_fields__"):  # hand decode lists a struct's fields in order
            actual = [getattr(actual, f) for f in actual.__dataclass_fields__ if f != "__msgtype__"]
        seq = list(actual)
        assert len(seq) == len(expected), where
        for i, (e, a) in enumerate(zip(expected, seq)):
            _same(e, a, f"{where}[{i}]")
    elif isinstance(expected, float):
        assert math.isclose(float(actual), expected, rel_tol=0, abs_tol=0) or float(actual) == expected, where
        assert math.copysign(1, float(actual)) == math.copysign(1, expected), f"{where}: sign of zero"
    elif isinstance(expected, str) and isinstance(actual, np.ndarray | bytes | bytearray):
        assert bytes(actual).hex() == expected, where
    else:
        assert actual == expected, f"{where}: {actual!r} != {expected!r}"


@pytest.mark.parametrize("name", _files())
def test_file_matches_reference_reader(external_dir, name):
    exp = _expected(external_dir)[name]
    path = external_dir / name
    rec = McapRecording(path)
    assert rec.complete and rec.problems() == []
    assert rec.header().profile == exp["profile"] and rec.header().library == exp["library"]
    declared = {v["topic"]: v["schema"] for v in exp["channels_declared"].values()}
    topics = {t.name: t for t in rec.topics()}
    assert {k: t.type for k, t in topics.items()} == declared
    assert {int(k): v["topic"] for k, v in exp["channels_declared"].items()} == {
        cid: ch.topic for cid, ch in rec.files[0].channels.items()}
    assert rec.message_count() == exp["summary"]["message_count"]
    if exp["topics"]:  # (the file's own Statistics can be wrong: convert_a says 1e6, its first log time is 0)
        span = (min(t["first_log_time"] for t in exp["topics"].values()),
                max(t["last_log_time"] for t in exp["topics"].values()))
        assert rec.time_range() == span
    for topic, t in exp["topics"].items():
        assert topics[topic].count == t["count"]
        assert topics[topic].serialization_format == t["message_encoding"]
        assert topics[topic].schema_encoding == t["schema_encoding"]
        records = list(rec.message_records(topics=[topic]))
        # sizes come from the index walk; the payloads read back through the chunks must add up to them
        assert topics[topic].size_bytes == sum(len(r[2].data) for r in records)
        channel, _, first = records[0]
        assert (first.log_time, first.publish_time, first.sequence) == (
            t["first_log_time"], t["first_publish_time"], t["first_sequence"])
        assert len(first.data) == t["first_data_len"]
        assert hashlib.sha256(first.data).hexdigest() == t["first_data_sha256"]
        assert records[-1][2].log_time == t["last_log_time"]
        if t["message_encoding"] != "cdr":
            with pytest.raises(UnsupportedEncodingError, match="not supported"):
                next(rec.decoded(topics=[topic]))
            continue
        decoded = next(rec.decoded(topics=[topic]))
        if isinstance(t.get("first_decoded"), dict):
            _same(t["first_decoded"], decoded.msg)


def test_service_events_are_decoded(external_dir):
    rec = open_recording(external_dir / "rosbag2/rosbag2_cpp/test/rosbag2_cpp/bags/only_services.mcap")
    events = [m.msg for m in rec.decoded()]
    assert [e.info.event_type for e in events] == [1, 2] * 6
    assert [e.info.sequence_number for e in events] == [i for i in range(1, 7) for _ in (0, 1)]
    assert [(e.request[0].a, e.request[0].b) for e in events[::2]] == [(i, 3) for i in range(1, 7)]
    assert [e.response[0].sum for e in events[1::2]] == list(range(4, 10))
    assert all(len(e.request) == 0 for e in events[1::2]) and all(len(e.response) == 0 for e in events[::2])
    assert bytes(events[0].info.client_gid).hex() == "010feb7d6c2aa9d20000000000001304"


def test_wrong_encoding_is_refused_cleanly_and_raw_bytes_stay_readable(external_dir):
    rec = open_recording(external_dir / "rosbag2/rosbag2_tests/resources/mcap/wrong_rmw_test")
    assert {t.serialization_format for t in rec.topics()} == {"wrong_format"}
    assert len(list(rec.messages())) == 7
    with pytest.raises(UnsupportedEncodingError, match="wrong_format"):
        next(rec.decoded())
    assert list(rec.decoded(skip_unsupported=True)) == []


def test_talker_sequence_and_seek(external_dir):
    rec = open_recording(external_dir / "rosbag2/rosbag2_py/test/resources/mcap/talker")
    assert [m.msg.data for m in rec.decoded(topics=["/topic"])] == [f"Hello, world! {i}" for i in range(10)]
    assert {t.name: t.count for t in rec.topics()}["/parameter_events"] == 0
    cur = rec.cursor()
    cur.seek(1585866237113147888)
    first, second = cur.read_next(), cur.read_next()
    assert first.topic == "/rosout" and first.typename == "rcl_interfaces/msg/Log"
    assert second.topic == "/topic"
    assert next(rec.decoded(topics="/topic", start=second.log_time_ns)).msg.data == "Hello, world! 5"
    encodings = {s.name: s.encoding for s in rec.files[0].schemas.values()}
    assert encodings == {"rcl_interfaces/msg/Log": "ros2msg", "rcl_interfaces/msg/ParameterEvent": "ros2msg",
                         "std_msgs/msg/String": "ros2msg"}


def test_wbag_split_files_read_as_one_bag_with_upstream_order(external_dir):
    rec = open_recording(external_dir / "rosbag2/rosbag2_py/test/resources/mcap/wbag")
    assert len(rec.files) == 5 and rec.message_count() == 6074
    counts = {t.name: t.count for t in rec.topics()}
    assert counts == {"AAA": 804, "BBB": 742, "CCC": 742, "DDD": 753, "EEE": 804, "FFF": 772, "GGG": 731,
                      "HHH": 726}
    # per-file channel ids differ: channel 1 is AAA in file 0 and HHH in files 1..4
    assert rec.files[0].channels[1].topic == "AAA" and rec.files[1].channels[1].topic == "HHH"

    def nxt(cur):
        m = cur.read_next()
        return m.topic, m.log_time_ns

    cur = rec.cursor()
    cur.set_filter(["AAA", "CCC", "DDD"])
    assert [nxt(cur) for _ in range(3)] == [("AAA", 1001), ("CCC", 1002), ("AAA", 1004)]
    cur.reset_filter()
    assert [nxt(cur) for _ in range(3)] == [("FFF", 1004), ("BBB", 1004), ("EEE", 1005)]
    cur.seek(1822)
    assert nxt(cur) == ("CCC", 1822)
    cur.set_filter(["BBB", "GGG"])
    assert [nxt(cur) for _ in range(3)] == [("GGG", 1822), ("GGG", 1822), ("BBB", 1826)]
    cur.seek(1408)
    assert [nxt(cur) for _ in range(3)] == [("BBB", 1408), ("GGG", 1408), ("BBB", 1413)]
    # data decodes per file with that file's schemas (the per-file id trap)
    strings = {m.msg.data for m in rec.decoded(topics=["HHH"], start=2500)}
    assert strings and all(isinstance(s, str) for s in strings)


def test_multiple_files_without_metadata_yaml(external_dir):
    rec = open_recording(external_dir / "rosbag2/rosbag2_py/test/resources/mcap/reindex_test_bags/multiple_files")
    assert [f.path.name for f in rec.files] == [f"multiple_files_{i}.mcap" for i in range(3)]
    assert rec.message_count() == 3177
    assert rec.time_range() == (1616653333034080451, 1616653339386193357)
    assert {m.msg.data for m in rec.decoded()} == {"test"}


def test_legacy_type_name_and_seek_bag(external_dir):
    rec = open_recording(external_dir / "rosbag2/rosbag2_transport/test/resources/mcap/test_bag_for_seek")
    (topic,) = rec.topics()
    assert topic.type == "test_msgs/BasicTypes" and topic.count == 5
    msgs = list(rec.decoded())
    assert [m.msg.int32_value for m in msgs] == [1, 2, 3, 4, 5]
    assert [m.log_time_ns for m in msgs] == [1_000_000_000 + i * 100_000_000 for i in range(5)]
    assert [m.msg.int32_value for m in rec.decoded(start=1_200_000_000)] == [3, 4, 5]


def test_info_matches_ros2_bag_info_upstream(external_dir):
    cdr = open_recording(external_dir / "rosbag2/rosbag2_tests/resources/mcap/cdr_test").info()
    assert cdr.duration_ns == 151137181 and cdr.message_count == 7
    assert (cdr.start_ns, cdr.end_ns) == (1586406456763032325, 1586406456914169506)
    assert [(t.name, t.count) for t in cdr.topics] == [("/array_topic", 4), ("/test_topic", 3)]
    text = format_info(cdr)
    assert "Duration:          0.151137181s" in text and "Messages:          7" in text
    assert "Topic: /array_topic | Type: test_msgs/msg/Arrays | Count: 4 | Serialization Format: cdr" in text
    assert "Size Contribution" not in text
    verbose = format_info(cdr, verbose=True).splitlines()
    sizes = {t.name: t.size_bytes for t in cdr.topics}
    rec = open_recording(external_dir / "rosbag2/rosbag2_tests/resources/mcap/cdr_test")
    assert sizes == {t: sum(len(m.data) for m in rec.messages(topics=[t])) for t in sizes} and min(sizes.values()) > 0
    shares = [float(line.split("(")[-1].split(" %")[0]) for line in verbose if "Size Contribution" in line]
    assert len(shares) == 2 and abs(sum(shares) - 100.0) < 0.11
    assert any(f"Topic: /test_topic | Type: test_msgs/msg/BasicTypes | Count: 3 | Serialization Format: cdr | "
               f"Size Contribution: {sizes['/test_topic']} B (" in line for line in verbose)

    svc = open_recording(external_dir / "rosbag2/rosbag2_tests/resources/mcap/bag_with_topics_and_service_events")
    info = svc.info()
    assert info.message_count == 2 and abs(info.duration_ns / 1e9 - 0.0706) < 0.0005
    assert [(s.name, s.count) for s in info.services] == [
        ("/test_service1/_service_event", 4), ("/test_service2/_service_event", 4)]
    assert "Service:           2" in format_info(info)
