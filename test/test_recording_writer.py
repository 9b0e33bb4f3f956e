# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Our recordings read back with rosbags, mcap-ros2-support, pymcap-cli and our own reader."""

from __future__ import annotations

import errno
import shutil
import subprocess
import sys

import numpy as np
import pytest
import yaml
from mcap.reader import make_reader
from mcap_ros2.reader import read_ros2_messages
from rosbags.rosbag2 import Reader as RosbagsReader

from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.recording import McapRecorder, open_recording

Time = ts.msg_class("builtin_interfaces/msg/Time")
Header = ts.msg_class("std_msgs/msg/Header")
Image = ts.msg_class("sensor_msgs/msg/Image")
String = ts.msg_class("std_msgs/msg/String")


def _image(i: int) -> object:
    data = np.full(8 * 6 * 3, i % 256, np.uint8)
    return Image(header=Header(stamp=Time(sec=100 + i, nanosec=i), frame_id="camera_color_optical_frame"),
                 height=6, width=8, encoding="rgb8", is_bigendian=0, step=24, data=data)


@pytest.fixture(scope="module", params=["auto", "lz4", "zstd", "none"])
def bag(request, tmp_path_factory):
    path = tmp_path_factory.mktemp("rec") / f"run_{request.param}.mcap"
    with McapRecorder(path, chunk_size=2048, compression=request.param,
                      metadata={"object": "mug", "seed": "7"}) as rec:
        rec.add_topic("/camera/image", "sensor_msgs/msg/Image", "sensor")
        rec.add_topic("/status", "std_msgs/msg/String", "latched")
        rec.add_topic("/never", "geometry_msgs/msg/PoseStamped", {"depth": 3})
        for i in range(40):
            rec.write_message("/camera/image", 1_000_000_000 + i * 33_333_333, _image(i))
            if i % 10 == 0:
                rec.write_message("/status", 1_000_000_000 + i * 33_333_333 + 1, String(data=f"s{i}"))
    return path


def test_file_looks_like_rosbag2(bag):
    with bag.open("rb") as f:
        reader = make_reader(f)
        summary = reader.get_summary()
        assert reader.get_header().profile == "ros2"
        schemas = {s.name: s for s in summary.schemas.values()}
        assert schemas["sensor_msgs/msg/Image"].encoding == "ros2msg"
        assert b"MSG: std_msgs/msg/Header" in schemas["sensor_msgs/msg/Image"].data
        for ch in summary.channels.values():
            assert ch.message_encoding == "cdr"
            assert ch.metadata["topic_type_hash"] == ts.type_hash(summary.schemas[ch.schema_id].name)
            (qos,) = yaml.safe_load(ch.metadata["offered_qos_profiles"])
            assert set(qos) >= {"history", "depth", "reliability", "durability", "deadline", "lifespan"}
        assert summary.statistics.chunk_count >= 5 and summary.statistics.message_count == 44
        meta = {m.name: m.metadata for m in reader.iter_metadata()}
    bagmeta = yaml.safe_load(meta["rosbag2"]["serialized_metadata"])
    assert bagmeta["version"] == 9 and bagmeta["message_count"] == 44
    counts = {t["topic_metadata"]["name"]: t["message_count"] for t in bagmeta["topics_with_message_count"]}
    assert counts == {"/camera/image": 40, "/status": 4, "/never": 0}
    assert meta["tactile_field_ros"] == {"object": "mug", "seed": "7"}


def test_reads_back_in_rosbags(bag):
    with RosbagsReader(bag) as reader:
        conns = {c.topic: c for c in reader.connections}
        assert conns["/camera/image"].msgcount == 40 and conns["/never"].msgcount == 0
        qos = conns["/camera/image"].ext.offered_qos_profiles[0]
        assert qos.reliability.name == "BEST_EFFORT" and qos.depth == 5
        stamps = []
        for conn, t, raw in reader.messages(connections=[conns["/camera/image"]]):
            msg = ts.TYPESTORE.deserialize_cdr(raw, conn.msgtype)
            stamps.append((t, msg.header.stamp.sec, int(msg.data[0])))
    assert stamps == [(1_000_000_000 + i * 33_333_333, 100 + i, i) for i in range(40)]


def test_reads_back_in_mcap_ros2(bag):
    msgs = list(read_ros2_messages(str(bag), topics=["/status"]))
    assert [m.ros_msg.data for m in msgs] == ["s0", "s10", "s20", "s30"]
    images = list(read_ros2_messages(str(bag), topics=["/camera/image"]))
    assert [m.ros_msg.header.stamp.nanosec for m in images] == list(range(40))
    assert bytes(images[7].ros_msg.data) == bytes([7]) * 144


def test_reads_back_in_our_reader(bag):
    rec = open_recording(bag)
    assert [(t.name, t.count) for t in rec.topics()] == [("/camera/image", 40), ("/never", 0), ("/status", 4)]
    decoded = list(rec.decoded())
    assert [m.log_time_ns for m in decoded] == sorted(m.log_time_ns for m in decoded)
    assert ts.serialize(decoded[0].msg, decoded[0].typename) == ts.serialize(_image(0), "sensor_msgs/msg/Image")
    assert rec.metadata()["tactile_field_ros"]["object"] == "mug"


@pytest.mark.skipif(shutil.which("pymcap-cli") is None, reason="pymcap-cli not installed")
def test_pymcap_cli_doctor_and_info_are_clean(bag):
    doctor = subprocess.run(["pymcap-cli", "doctor", str(bag)], capture_output=True, text=True, timeout=60)
    assert doctor.returncode == 0, doctor.stdout + doctor.stderr
    assert "passed MCAP doctor checks" in doctor.stdout
    assert "error" not in doctor.stdout.lower() and "warning" not in doctor.stdout.lower()
    info = subprocess.run(["pymcap-cli", "info", str(bag)], capture_output=True, text=True, timeout=60)
    assert info.returncode == 0 and "Messages:    44" in info.stdout and "ros2" in info.stdout


def test_bad_arguments_name_the_field(tmp_path):
    with pytest.raises(ValueError, match="compression"):
        McapRecorder(tmp_path / "a.mcap", compression="gzip")
    with McapRecorder(tmp_path / "b.mcap") as rec:
        rec.add_topic("/a", "std_msgs/msg/String")
        with pytest.raises(ValueError, match="topic"):
            rec.write("/b", 1, b"\x00\x01\x00\x00")
        with pytest.raises(ValueError, match="already added"):
            rec.add_topic("/a", "std_msgs/msg/String")
        with pytest.raises(TypeError, match="stamp_ns"):
            rec.write("/a", 1.5, b"\x00\x01\x00\x00")
        with pytest.raises(ValueError, match="qos"):
            rec.add_topic("/q", "std_msgs/msg/String", "fast")
        with pytest.raises(ValueError, match="typestore"):
            rec.add_topic("/x", "nope_msgs/msg/Nope")
    with pytest.raises(FileExistsError, match="exists"):
        McapRecorder(tmp_path / "b.mcap")


def test_auto_compression_compresses_only_when_it_pays(tmp_path):
    rng = np.random.default_rng(0)
    path = tmp_path / "auto.mcap"
    with McapRecorder(path, chunk_size=64 * 1024) as rec:  # default compression='auto'
        rec.add_topic("/noise", "std_msgs/msg/String")
        for i in range(40):  # incompressible payload first, then highly compressible
            rec.write("/noise", i, b"\x00\x01\x00\x00" + rng.bytes(20_000))
        for i in range(40, 400):
            rec.write("/noise", i, b"\x00\x01\x00\x00" + bytes(20_000))
    with path.open("rb") as f:
        chunks = make_reader(f).get_summary().chunk_indexes
    kinds = [c.compression for c in chunks]
    assert kinds[:2] == ["", ""]  # the lz4 probe did not pay on noise: stored plainly
    assert kinds[-1] == "lz4" and kinds.count("lz4") > len(kinds) // 2  # re-probed and back on lz4
    assert [m.log_time_ns for m in open_recording(path).messages()] == list(range(400))


#: Writes a recording past a 64 KiB file-size limit (EFBIG, as a full disk gives ENOSPC) and prints
#: what the recorder raised: while writing chunks (chunk_size 1024) or when closing (one big chunk).
_FULL_DISK_PROBE = """
import resource, signal, sys
signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
resource.setrlimit(resource.RLIMIT_FSIZE, (64 * 1024, 64 * 1024))
from tactile_field_ros_msg_adapters.recording import McapRecorder
path, chunk_size = sys.argv[1], int(sys.argv[2])
rec = McapRecorder(path, chunk_size=chunk_size, compression="none")
rec.add_topic("/data", "std_msgs/msg/String")
try:
    for i in range(200):
        rec.write("/data", i, bytes(4) + bytes(1024))
    rec.close()
except OSError as exc:
    print(type(exc).__name__, exc.errno, exc.filename)
"""


@pytest.mark.parametrize("chunk_size", [1024, 4 * 1024 * 1024])
def test_a_full_disk_names_the_recording(tmp_path, repo_root, chunk_size):
    path = tmp_path / "full.mcap"
    done = subprocess.run([sys.executable, "-c", _FULL_DISK_PROBE, str(path), str(chunk_size)], cwd=repo_root,
                          capture_output=True, text=True, timeout=60)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["OSError", str(errno.EFBIG), str(path)], done.stdout + done.stderr
