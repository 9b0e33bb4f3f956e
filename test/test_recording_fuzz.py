# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Seeded mutation fuzzing of real recordings: only RecordingError (or a clean result) may come out.

The corpus is real: files of the MCAP conformance suite, rosbag2's own test bags, a robot
recording (the start of a nav2 turtlebot run) and our recorder's output in every chunk compression. Each case
damages one file (flipped bytes, a cut, a length field rewritten to 0, off by one, 2^32,
2^40, 2^63, 2^64-1) and then opens it, lists it as ``info`` does, reads and decodes its
messages and recovers it. Any other exception type is a bug (a missed check), and so is a
peak of Python allocations above a fixed bound (a length believed). The same seeded cases run
every time, whatever the machine's load (a time budget would test fewer, other cases when busy).
"""

from __future__ import annotations

import io
import random
import struct
import time
import tracemalloc
from pathlib import Path

import numpy as np
from mcap.opcode import Opcode

from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.recording import McapRecorder, McapRecording, RecordingError, format_info, recover
from tactile_field_ros_msg_adapters.recording.lexer import LexResult, lex_file

SEED = 20261215
CASES = 200  # about 8 s on an idle machine
MEMORY_BOUND = 64 * 1024 * 1024
LENGTHS = (0, 1, 2**32, 2**40, 2**63, 2**64 - 1)
MESSAGES_DECODED = 5
ROBOT_HEAD = 48 * 1024  # bytes of the 500 kB robot recording fuzzed (keeps each case fast)


def _our_recordings(folder: Path) -> list[Path]:
    Image = ts.msg_class("sensor_msgs/msg/Image")
    Header = ts.msg_class("std_msgs/msg/Header")
    Time = ts.msg_class("builtin_interfaces/msg/Time")
    String = ts.msg_class("std_msgs/msg/String")
    rng = np.random.default_rng(SEED)
    out = []
    # without CRCs too, so damage inside chunks reaches the record parsing instead of the CRC check
    for compression, crc in (("auto", True), ("lz4", True), ("zstd", True), ("none", True), ("none", False)):
        path = folder / f"ours_{compression}{'' if crc else '_nocrc'}.mcap"
        with McapRecorder(path, chunk_size=2048, compression=compression, metadata={"object": "mug"},
                          crc=crc) as rec:
            rec.add_topic("/camera/image", "sensor_msgs/msg/Image", "sensor")
            rec.add_topic("/status", "std_msgs/msg/String", "latched")
            for i in range(12):
                data = rng.integers(0, 8, 6 * 4 * 3, dtype=np.uint8)  # compressible, not constant
                rec.write_message("/camera/image", 1_000 + i, Image(
                    header=Header(stamp=Time(sec=i, nanosec=0), frame_id="camera"), height=6, width=4,
                    encoding="rgb8", is_bigendian=0, step=12, data=data))
                rec.write_message("/status", 1_000 + i, String(data=f"status {i}"))
        out.append(path)
    return out


def _corpus(external_dir: Path, folder: Path) -> list[Path]:
    conformance = sorted((external_dir / "mcap_conformance" / "data").glob("*/*.mcap"))
    picked = random.Random(SEED).sample(conformance, 16)
    rosbag2 = [external_dir / "rosbag2" / p for p in (
        "rosbag2_py/test/resources/mcap/talker/talker.mcap",
        "rosbag2_cpp/test/rosbag2_cpp/bags/only_services.mcap",
        "rosbag2_tests/resources/mcap/cdr_test/cdr_test_0.mcap",
        "rosbag2_tests/resources/mcap/wrong_rmw_test/wrong_rmw_test_0.mcap",
        "rosbag2_py/test/resources/mcap/wbag/wbag_0.mcap",
        "rosbag2_transport/test/resources/mcap/test_bag_for_seek/test_bag_for_seek_0.mcap",
    )]
    robot = folder / "nav2_turtlebot_head.mcap"  # the start of a robot's recording, as a cut leaves it
    robot.write_bytes((external_dir / "mcap_ros2_sensor" / "evo" / "nav2_turtlebot.mcap").read_bytes()[:ROBOT_HEAD])
    return [*picked, *rosbag2, robot, *_our_recordings(folder)]


def _length_fields(data: bytes) -> list[int]:
    """Offsets of uint64 length fields in ``data``.

    Every top-level record's length; in each chunk its uncompressed size and records length,
    and in an uncompressed chunk every record's length.
    """
    fields = []
    with io.BytesIO(data) as f:
        for lexed in lex_file(f, LexResult(), check_data_crc=False):
            fields.append(lexed.offset + 1)
            if lexed.opcode != Opcode.CHUNK:
                continue
            chunk = lexed.record
            fields.append(lexed.offset + 9 + 16)  # uncompressed size
            records_at = lexed.offset + 9 + 8 + 8 + 8 + 4 + 4 + len(chunk.compression)
            fields.append(records_at)
            if chunk.compression == "":
                pos = 0
                while pos + 9 <= len(chunk.data):
                    fields.append(records_at + 8 + pos + 1)
                    pos += 9 + struct.unpack_from("<Q", chunk.data, pos + 1)[0]
    return fields


def _mutate(data: bytes, rng: random.Random, fields: list[int]) -> tuple[bytes, str]:
    kind = rng.choice(("flip", "flip", "cut", "length", "length"))
    out = bytearray(data)
    if kind == "flip":
        at = rng.randrange(len(out))
        n = rng.choice((1, 4, 16))
        for k in range(at, min(at + n, len(out))):
            out[k] ^= rng.randrange(1, 256)
        return bytes(out), f"flip {n} at {at}"
    if kind == "cut":
        at = rng.randrange(len(out))
        return bytes(out[:at]), f"cut at {at}"
    at = rng.choice(fields)
    old = struct.unpack_from("<Q", out, at)[0]
    value = rng.choice((*LENGTHS, (old + 1) % 2**64, max(old - 1, 0), rng.randrange(2**64)))
    struct.pack_into("<Q", out, at, value)
    return bytes(out), f"length at {at}: {old} -> {value}"


def _exercise(path: Path, out: Path) -> None:
    """What info, replay and recover do with a file; only RecordingError may leave."""
    try:
        rec = McapRecording(path, log_problems=False)
    except RecordingError:
        return
    format_info(rec.info(), verbose=True)
    rec.problems()
    try:
        rec.rosbag2_metadata()
    except RecordingError:
        pass
    sum(len(m.data) for m in rec.messages())
    try:
        for i, _ in enumerate(rec.decoded(skip_unsupported=True)):
            if i + 1 >= MESSAGES_DECODED:
                break
    except RecordingError:
        pass
    try:
        recover(path, out, overwrite=True)
    except RecordingError:
        return
    McapRecording(out, log_problems=False).problems()  # what recover writes is clean MCAP


def test_mutated_recordings_raise_only_recording_errors_with_bounded_memory(external_dir, tmp_path):
    corpus = [(p, p.read_bytes()) for p in _corpus(external_dir, tmp_path)]
    fields = {p: _length_fields(data) for p, data in corpus}
    rng = random.Random(SEED)
    case_path, out_path = tmp_path / "case.mcap", tmp_path / "recovered.mcap"
    start = time.monotonic()
    tracemalloc.start()
    try:
        for case in range(CASES):
            source, data = corpus[rng.randrange(len(corpus))]
            mutated, what = _mutate(data, rng, fields[source])
            case_path.write_bytes(mutated)
            tracemalloc.reset_peak()
            try:
                _exercise(case_path, out_path)
            except RecordingError as exc:
                raise AssertionError(f"case {case}: a RecordingError escaped _exercise: {exc}") from exc
            except Exception as exc:  # any other type is a bug: name the reproducing case, keep the traceback
                raise AssertionError(f"case {case} ({source.name}, {what}): {type(exc).__name__}: {exc}") from exc
            peak = tracemalloc.get_traced_memory()[1]
            assert peak < MEMORY_BOUND, f"case {case} ({source.name}, {what}): peak {peak / 2**20:.0f} MiB"
    finally:
        tracemalloc.stop()
    print(f"{CASES} mutated recordings in {time.monotonic() - start:.1f} s")
