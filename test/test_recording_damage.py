# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Damaged recordings: corruption is detected, lengths are never trusted, nothing written is lost.

Every file here is real MCAP written by our recorder (or built from the mcap library's own
record classes) and then damaged the way disks, cut cables and hostile users damage files:
flipped bytes, a cut at an arbitrary offset, a rewritten length field.
"""

from __future__ import annotations

import logging
import os
import struct
import tracemalloc
import zlib
from pathlib import Path

import lz4.frame
import pytest
import zstandard
from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, DataEnd, Header, Message, Schema

from tactile_field_ros_msg_adapters.recording import (
    McapRecorder,
    McapRecording,
    RecordingError,
    UnsupportedSchemaError,
    open_recording,
)
from tactile_field_ros_msg_adapters.recording.lexer import MAGIC, LexResult, lex_file
from tactile_field_ros_nodes.cli import main as cli_main
from tactile_field_ros_nodes.replay import replay_source

TOPIC = "/frames"
MEMORY_BOUND = 48 * 1024 * 1024  # peak Python allocations while reading a hostile file


def _payload(i: int, size: int) -> bytes:
    """CDR-looking bytes that carry their index, so every message read back can be checked."""
    return b"\x00\x01\x00\x00" + i.to_bytes(4, "little") * (size // 4)


def _write(path: Path, *, n: int, size: int = 400, chunk_size: int = 8 * 1024, compression: str = "none",
           **options) -> Path:
    with McapRecorder(path, chunk_size=chunk_size, compression=compression, **options) as rec:
        rec.add_topic(TOPIC, "std_msgs/msg/UInt8MultiArray", "sensor")
        for i in range(n):
            rec.write(TOPIC, 1_000 + i, _payload(i, size))
    return path


def _chunks(path: Path) -> list[tuple[int, Chunk]]:
    with path.open("rb") as f:
        return [(r.offset, r.record) for r in lex_file(f, LexResult()) if r.opcode == Opcode.CHUNK]


def _chunk_data_offset(offset: int, chunk: Chunk) -> int:
    """File offset of a chunk's (compressed) records: opcode, length, 4 u64/u32 fields, name, u64 length."""
    return offset + 9 + 8 + 8 + 8 + 4 + 4 + len(chunk.compression) + 8


def _indices(rec: McapRecording) -> list[int]:
    out = []
    for m in rec.messages(topics=[TOPIC]):
        i = int.from_bytes(m.data[4:8], "little")
        assert m.data == _payload(i, len(m.data) - 4), "a corrupted payload was passed on"
        out.append(i)
    return out


def _chunk_messages(path: Path) -> list[list[int]]:
    """Message indices per chunk of an intact file, from the chunks themselves."""
    from tactile_field_ros_msg_adapters.recording.chunks import chunk_data
    from tactile_field_ros_msg_adapters.recording.lexer import lex_chunk

    return [[int.from_bytes(m.data[4:8], "little") for op, _, m in lex_chunk(chunk_data(c)) if op == Opcode.MESSAGE]
            for _, c in _chunks(path)]


def _cli(args: list[str], capsys) -> tuple[int, str, str]:
    code = cli_main(args)
    out, err = capsys.readouterr()
    return code, out, err


# -- CRCs --------------------------------------------------------------------------------------

@pytest.mark.parametrize("compression", ["auto", "lz4", "zstd", "none"])
def test_writer_writes_chunk_and_data_section_crcs_by_default(tmp_path, compression):
    from tactile_field_ros_msg_adapters.recording.chunks import chunk_data

    path = _write(tmp_path / "crc.mcap", n=60, compression=compression)
    data = path.read_bytes()
    chunks = _chunks(path)
    assert len(chunks) >= 3
    for _, chunk in chunks:
        assert chunk.uncompressed_crc != 0
        assert chunk.uncompressed_crc == zlib.crc32(chunk_data(chunk, validate_crc=False))
    with path.open("rb") as f:
        (end,) = [r for r in lex_file(f, LexResult()) if r.opcode == Opcode.DATA_END]
    assert isinstance(end.record, DataEnd) and end.record.data_section_crc == zlib.crc32(data[:end.offset])
    assert open_recording(path).problems() == []


@pytest.mark.parametrize("compression", ["lz4", "zstd", "none"])
def test_sixteen_flipped_bytes_in_a_chunk_are_reported_and_the_chunk_skipped(tmp_path, compression, capsys, caplog):
    path = _write(tmp_path / "flip.mcap", n=100, compression=compression, size=2000 if compression != "none" else 400)
    per_chunk = _chunk_messages(path)
    offset, chunk = _chunks(path)[2]
    start = _chunk_data_offset(offset, chunk) + len(chunk.data) // 2
    data = bytearray(path.read_bytes())
    for k in range(16):
        data[start + k] ^= 0x5A
    path.write_bytes(data)

    expected = [i for n, chunk_ids in enumerate(per_chunk) if n != 2 for i in chunk_ids]
    with caplog.at_level(logging.WARNING, logger="tactile_field_ros_msg_adapters.recording"):
        rec = McapRecording(path)
    assert _indices(rec) == expected
    problem, *also = rec.problems()
    assert f"chunk at offset {offset} skipped" in problem
    assert all("data section CRC mismatch" in p for p in also), also
    assert f"chunk at offset {offset} skipped" in caplog.text  # replay, fuse ... say so too

    code, out, _ = _cli(["info", str(path)], capsys)
    assert code == 0 and f"Messages:          {len(expected)}" in out and "Warning:" in out and "skipped" in out

    replayed = [int.from_bytes(raw.data[4:8], "little") for _, _, raw in replay_source(path)]
    assert replayed == expected

    code, out, _ = _cli(["recover", str(path), str(tmp_path / "clean.mcap")], capsys)
    assert code == 0 and f"{len(expected)} messages" in out and f"chunk at offset {offset} skipped" in out
    clean = McapRecording(tmp_path / "clean.mcap")
    assert clean.problems() == [] and _indices(clean) == expected


def test_a_chunk_crc_of_zero_means_not_computed(tmp_path):
    path = _write(tmp_path / "nocrc.mcap", n=40, crc=False)
    assert {c.uncompressed_crc for _, c in _chunks(path)} == {0}
    rec = McapRecording(path)
    assert rec.problems() == [] and _indices(rec) == list(range(40))


# -- untrusted lengths ---------------------------------------------------------------------------

@pytest.mark.parametrize("length", [2**40, 2**63, 2**64 - 1])
def test_a_huge_length_in_a_tiny_file_is_truncation_not_an_allocation(tmp_path, capsys, length):
    path = tmp_path / "tiny.mcap"
    path.write_bytes(MAGIC + struct.pack("<BQ", Opcode.HEADER, length))
    assert path.stat().st_size == 17
    with pytest.raises(RecordingError, match="no MCAP header"):
        McapRecording(path)
    for args in (["info", str(path)], ["recover", str(path), str(tmp_path / "out.mcap")],
                 ["replay", "--quiet", str(path)], ["fuse", str(path), "--out", str(tmp_path / "f.npz")]):
        code, out, err = _cli(args, capsys)
        assert code == 1 and "no MCAP header" in err and len(err.strip().splitlines()) == 1, (args, err)
    assert not (tmp_path / "out.mcap").exists()


@pytest.mark.parametrize("length", [2**40, 2**63])
@pytest.mark.parametrize("footer", [True, False])
def test_a_huge_length_mid_file_keeps_the_chunks_before_it(tmp_path, capsys, length, footer):
    path = _write(tmp_path / "mid.mcap", n=160)
    per_chunk = _chunk_messages(path)
    offsets = [offset for offset, _ in _chunks(path)]
    assert len(offsets) >= 8
    data = bytearray(path.read_bytes())
    data[offsets[3] + 1:offsets[3] + 9] = struct.pack("<Q", length)  # a chunk's record length
    data[offsets[5] + 1:offsets[5] + 9] = struct.pack("<Q", length)
    data[offsets[5] + 9 + 8 + 8 + 8 + 4 + 4 + 8 - 1] ^= 0x40  # and that chunk's own records length: lost there
    if not footer:
        del data[-100:]  # no summary to find the chunks behind the damage by
    path.write_bytes(data)
    # chunk 3 is read as its own fields give it (its CRC confirms); chunk 5 is where the walk ends. With the
    # footer, the summary's chunk indexes give chunk 5 and those behind it whole; without, chunk 5's complete
    # messages are kept as for a cut-off file and the chunks behind it are lost.
    kept = [i for ids in (per_chunk if footer else per_chunk[:6]) for i in ids]
    rec = McapRecording(path)
    assert _indices(rec) == kept
    assert any(f"chunk record at offset {offsets[3]}: length field says {length}" in p for p in rec.problems())
    assert any(f"chunks behind offset {offsets[5]} read at the offsets the summary gives" in p
               for p in rec.problems()) == footer
    code, out, _ = _cli(["recover", str(path), str(tmp_path / "clean.mcap")], capsys)
    assert code == 0 and f"wrote {tmp_path / 'clean.mcap'}: {len(kept)} messages" in out
    assert _indices(McapRecording(tmp_path / "clean.mcap")) == kept


def test_salvaging_a_chunk_reads_what_it_can_hold_not_the_rest_of_the_file(tmp_path):
    path = _write(tmp_path / "long.mcap", n=700, size=60_000, chunk_size=64 * 1024)
    per_chunk = _chunk_messages(path)
    offsets = [offset for offset, _ in _chunks(path)]
    data = bytearray(path.read_bytes()[:-200])  # no footer: no summary to resync through
    data[offsets[1] + 1:offsets[1] + 9] = struct.pack("<Q", 2**62)
    data[offsets[1] + 9 + 8 + 8 + 8 + 4 + 4 + 8 - 1] ^= 0x40  # its records length too: the walk ends there
    path.write_bytes(data)
    assert len(data) > 40 << 20
    tracemalloc.start()
    try:
        rec = McapRecording(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert _indices(rec) == per_chunk[0] + per_chunk[1]  # chunk 0, and chunk 1 salvaged
    assert peak < 4 << 20, f"peak {peak / 2**20:.0f} MiB for a {len(data) >> 20} MiB file"


def test_an_inner_chunk_length_of_2_63_is_a_damaged_chunk(tmp_path):
    path = _write(tmp_path / "inner.mcap", n=60)
    per_chunk = _chunk_messages(path)
    offset, chunk = _chunks(path)[1]
    data = bytearray(path.read_bytes())
    records_length_at = _chunk_data_offset(offset, chunk) - 8
    data[records_length_at:records_length_at + 8] = struct.pack("<Q", 2**63)
    path.write_bytes(data)
    rec = McapRecording(path)
    assert _indices(rec) == [i for n, ids in enumerate(per_chunk) if n != 1 for i in ids]
    assert any(f"offset {offset}" in p for p in rec.problems())


def _mcap_with_chunk(path: Path, chunk: Chunk) -> Path:
    builder = RecordBuilder()
    Header(profile="ros2", library="test").write(builder)
    chunk.write(builder)
    path.write_bytes(MAGIC + builder.end())
    return path


def _lz4_zeros(total: int) -> bytes:
    """An lz4 frame of ``total`` zero bytes (about 1/250 of that), built in pieces."""
    comp = lz4.frame.LZ4FrameCompressor(compression_level=0)
    out = [comp.begin()]
    piece = bytes(1 << 20)
    out += [comp.compress(piece) for _ in range(total >> 20)]
    out.append(comp.flush())
    return b"".join(out)


def _zstd_with_stated_size(stated: int) -> bytes:
    """A zstd frame of 1000 zero bytes whose header claims ``stated`` bytes of content."""
    blocks = zstandard.ZstdCompressor(level=1, write_content_size=False).compress(bytes(1000))
    params = zstandard.get_frame_parameters(blocks)
    assert params.content_size == zstandard.CONTENTSIZE_UNKNOWN
    header_size = zstandard.frame_header_size(blocks)
    descriptor = blocks[4]
    window = blocks[5:header_size] if not descriptor & 0x20 else b""
    new_descriptor = (descriptor & 0x3F & ~0x20) | 0xC0  # 8-byte content size, keep the window descriptor
    frame = blocks[:4] + bytes([new_descriptor]) + window + struct.pack("<Q", stated) + blocks[header_size:]
    assert zstandard.frame_content_size(frame) == stated
    return frame


@pytest.mark.parametrize("kind", ["lz4_bomb", "zstd_bomb", "zstd_stated_size"])
def test_decompression_is_capped_by_the_declared_uncompressed_size(tmp_path, kind):
    if kind == "lz4_bomb":  # 256 MB of zeros in ~1 MB, the chunk header says 1000 bytes
        chunk = Chunk(message_start_time=0, message_end_time=0, uncompressed_size=1000, uncompressed_crc=0,
                      compression="lz4", data=_lz4_zeros(256 << 20))
    elif kind == "zstd_bomb":
        comp = zstandard.ZstdCompressor(level=1).compressobj()
        data = b"".join(comp.compress(bytes(1 << 20)) for _ in range(256)) + comp.flush()
        chunk = Chunk(message_start_time=0, message_end_time=0, uncompressed_size=1000, uncompressed_crc=0,
                      compression="zstd", data=data)
    else:  # the frame claims 2 GiB; the chunk header 1000 bytes
        chunk = Chunk(message_start_time=0, message_end_time=0, uncompressed_size=1000, uncompressed_crc=0,
                      compression="zstd", data=_zstd_with_stated_size(2**31))
    path = _mcap_with_chunk(tmp_path / f"{kind}.mcap", chunk)
    assert path.stat().st_size < 2 << 20
    tracemalloc.start()
    try:
        rec = McapRecording(path)
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < MEMORY_BOUND, f"peak {peak / 2**20:.0f} MiB reading a {path.stat().st_size} B file"
    assert rec.message_count() == 0 and "chunk at offset" in rec.problems()[-1]


# -- recover keeps every complete message before the damage -------------------------------------

@pytest.mark.parametrize("compression", ["none", "lz4", "zstd"])
def test_recover_keeps_the_complete_messages_of_a_cut_off_chunk(tmp_path, capsys, compression):
    size = 2000
    path = _write(tmp_path / "big.mcap", n=1654, size=size, chunk_size=64 << 20, compression=compression)
    (offset, chunk), = _chunks(path)
    data = path.read_bytes()
    cut = len(data) // 10
    path.write_bytes(data[:cut])
    code, out, _ = _cli(["recover", str(path), str(tmp_path / "clean.mcap")], capsys)
    assert code == 0
    kept = _indices(McapRecording(tmp_path / "clean.mcap"))
    if compression == "none":
        record = 9 + 22 + 4 + size  # opcode, length, message header, payload
        assert len(kept) == (cut - _chunk_data_offset(offset, chunk)) // record  # every complete one
    else:  # the complete compressed blocks before the cut
        assert len(kept) > 1654 // 20
    assert kept == list(range(len(kept)))
    assert f"kept its {len(kept)} complete messages" in out


def test_recover_refuses_the_same_file_by_hard_link_or_symlink(tmp_path, capsys):
    src = _write(tmp_path / "in.mcap", n=50)
    before = src.read_bytes()
    os.link(src, tmp_path / "hard.mcap")
    os.symlink(src, tmp_path / "soft.mcap")
    bag = tmp_path / "bag"
    bag.mkdir()
    os.link(src, bag / "bag_0.mcap")
    for src_arg, dst in ((src, "hard.mcap"), (src, "soft.mcap"), (bag, "in.mcap"), (tmp_path / "soft.mcap", "in.mcap")):
        code, _, err = _cli(["recover", str(src_arg), str(tmp_path / dst), "--force"], capsys)
        assert code == 1 and "same file" in err, (src_arg, dst, err)
    assert src.read_bytes() == before


def test_recover_replaces_its_output_only_when_complete(tmp_path, capsys):
    src = _write(tmp_path / "in.mcap", n=50)
    out = tmp_path / "out.mcap"
    out.write_bytes(b"previous")
    bad = tmp_path / "bad.mcap"
    bad.write_bytes(MAGIC + b"\x01" + b"\xff" * 8)
    code, _, err = _cli(["recover", str(bad), str(out), "--force"], capsys)
    assert code == 1 and out.read_bytes() == b"previous"
    code, _, err = _cli(["recover", str(src), str(out)], capsys)
    assert code == 1 and "exists" in err and out.read_bytes() == b"previous"
    code, _, _ = _cli(["recover", str(src), str(out), "--force"], capsys)
    assert code == 0 and _indices(McapRecording(out)) == list(range(50))
    assert sorted(p.name for p in tmp_path.iterdir()) == ["bad.mcap", "in.mcap", "out.mcap"]  # no temp file left
    bag_meta = McapRecording(out).rosbag2_metadata()
    assert bag_meta["relative_file_paths"] == ["out.mcap"]  # the final name, not the temporary one


# -- rosbag2 directories ----------------------------------------------------------------------------

@pytest.mark.parametrize("text", [
    b"rosbag2_bagfile_information: {version: [",  # not YAML
    b"- a\n- b\n",  # not a mapping
    b"rosbag2_bagfile_information: 5\n",
    b"rosbag2_bagfile_information:\n  relative_file_paths: 5\n",
    b"rosbag2_bagfile_information:\n  relative_file_paths: [1, 2]\n",
    b"\xff\xfe\x00garbage",  # not UTF-8
])
def test_a_malformed_metadata_yaml_is_one_clear_error(tmp_path, capsys, text):
    bag = tmp_path / "bag"
    bag.mkdir()
    _write(bag / "bag_0.mcap", n=5)
    (bag / "metadata.yaml").write_bytes(text)
    with pytest.raises(RecordingError, match="metadata.yaml: malformed bag metadata"):
        open_recording(bag)
    code, _, err = _cli(["info", str(bag)], capsys)
    assert code == 1 and "malformed bag metadata" in err and len(err.strip().splitlines()) == 1


# -- schemas --------------------------------------------------------------------------------------

@pytest.mark.parametrize("schema", [None, Schema(id=1, name="std_msgs/msg/String", encoding="ros2msg",
                                                  data=b"string data\xff\xfe")])
def test_a_missing_or_garbled_schema_is_an_unsupported_schema(tmp_path, schema):
    builder = RecordBuilder()
    Header(profile="ros2", library="test").write(builder)
    if schema is not None:
        schema.write(builder)
    Channel(id=1, topic="/s", message_encoding="cdr", schema_id=1, metadata={}).write(builder)
    Message(channel_id=1, sequence=0, log_time=1, publish_time=1, data=b"\x00\x01\x00\x00\x02\x00\x00\x00a\x00").write(
        builder)
    path = tmp_path / "schema.mcap"
    path.write_bytes(MAGIC + builder.end())
    rec = McapRecording(path)
    assert [m.data for m in rec.messages()] == [b"\x00\x01\x00\x00\x02\x00\x00\x00a\x00"]  # raw bytes stay readable
    with pytest.raises(UnsupportedSchemaError, match="schema"):
        next(rec.decoded())
    assert list(rec.decoded(skip_unsupported=True)) == []
