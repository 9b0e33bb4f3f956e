# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""All 416 files of the official MCAP conformance suite, against the upstream expected JSON.

Streamed view: our lexer's records in file order with chunks expanded inline (no Chunk or
MessageIndex records). Indexed view (upstream TestRunner): our reader's messages sorted by
log time (stable), on files with chunk indexes, message indexes and repeated records.
Truncated copies must read back every complete record and stop cleanly.
"""

from __future__ import annotations

import dataclasses
import json
from pathlib import Path

import pytest
from mcap.opcode import Opcode

from tactile_field_ros_msg_adapters.recording import McapRecording, RecordingError
from tactile_field_ros_msg_adapters.recording.chunks import chunk_data
from tactile_field_ros_msg_adapters.recording.lexer import LexResult, lex_chunk, lex_file


def _cases():
    from conftest import _external_dir

    root = _external_dir() / "mcap_conformance" / "data"
    return sorted(str(p.relative_to(root)) for p in root.glob("*/*.mcap")) if root.is_dir() else []


def _jsonify(value):
    if isinstance(value, bytes | bytearray):
        return [str(b) for b in value]
    if isinstance(value, bool):
        return value
    if isinstance(value, int):
        return str(value)
    if isinstance(value, dict):
        return {str(k): _jsonify(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonify(v) for v in value]
    return value


def _record_json(record) -> dict:
    fields = [[f.name, _jsonify(getattr(record, f.name))] for f in dataclasses.fields(record)]
    return {"type": type(record).__name__, "fields": sorted(fields)}


def streamed_view(path: Path) -> list[dict]:
    out = []
    with path.open("rb") as f:
        result = LexResult()
        for lexed in lex_file(f, result, path=path):
            if lexed.record is None or lexed.opcode == Opcode.MESSAGE_INDEX:
                continue
            if lexed.opcode == Opcode.CHUNK:
                for op, _, inner in lex_chunk(chunk_data(lexed.record)):
                    if inner is not None and op != Opcode.MESSAGE_INDEX:
                        out.append(_record_json(inner))
                continue
            out.append(_record_json(lexed.record))
    assert result.complete, result.stop_reason
    return out


@pytest.fixture(scope="module")
def conformance_root(external_dir):
    return external_dir / "mcap_conformance" / "data"


@pytest.mark.parametrize("case", _cases())
def test_streamed_view_matches_upstream(conformance_root, case):
    path = conformance_root / case
    expected = json.loads(path.with_suffix(".json").read_text())["records"]
    assert streamed_view(path) == expected


@pytest.mark.parametrize("case", [c for c in _cases() if "TenMessages" in c or "OneMessage" in c])
def test_indexed_view_messages_sorted_stably(conformance_root, case):
    path = conformance_root / case
    expected = json.loads(path.with_suffix(".json").read_text())["records"]
    messages = [r for r in expected if r["type"] == "Message"]
    messages.sort(key=lambda r: int(dict(r["fields"])["log_time"]))  # stable, as upstream TestRunner
    rec = McapRecording(path)
    got = [_record_json(m) for _, _, m in rec.message_records()]
    assert got == messages
    channels = {json.dumps(r) for r in expected if r["type"] == "Channel"}
    assert {json.dumps(_record_json(c)) for f in rec.files for c in f.channels.values()} == channels


def test_truncated_files_read_complete_records_and_stop_cleanly(conformance_root, tmp_path):
    src = conformance_root / "TenMessages" / "TenMessages-ch-chx-mx-st-sum.mcap"
    data = src.read_bytes()
    stored = [r for r in streamed_view(src) if r["type"] == "Message"]  # file order
    assert len(stored) == 10
    counts = []
    for cut in range(9, len(data), 7):
        p = tmp_path / f"cut{cut}.mcap"
        p.write_bytes(data[:cut])
        try:
            rec = McapRecording(p)  # never raises on a cut-off tail once the header is complete
        except RecordingError as exc:
            assert cut < 8 + 9 + 8 and "no MCAP header" in str(exc)  # cut inside the Header record
            continue
        got = [_record_json(m) for _, _, m in rec.message_records()]
        # the cut-off chunk gives up its complete messages: the first n stored, in log-time order
        assert got == sorted(stored[:len(got)], key=lambda r: int(dict(r["fields"])["log_time"]))
        if cut < len(data) - 8:
            assert not rec.complete and rec.problems()
        counts.append(len(got))
    assert counts == sorted(counts) and set(counts) == set(range(11))  # one more message per complete record


def test_bad_magic_is_a_clear_error(tmp_path):
    p = tmp_path / "bad.mcap"
    p.write_bytes(b"NOTMCAP!" + b"\0" * 32)
    with pytest.raises(RecordingError, match="invalid magic"):
        McapRecording(p)


def test_every_crc_of_the_suite_checks_and_a_flipped_byte_fails_it(conformance_root, tmp_path):
    """Every file of the suite has a data-section CRC (chunked ones chunk CRCs too).

    Our checks agree with all of them, and notice one flipped byte outside any chunk.
    """
    cases = _cases()
    assert len(cases) == 416
    for case in cases:
        assert McapRecording(conformance_root / case, log_problems=False).problems() == [], case
    src = conformance_root / "OneMessage" / "OneMessage-ch-chx-mx-st-sum.mcap"
    with src.open("rb") as f:
        (index,) = [r for r in lex_file(f, LexResult()) if r.opcode == Opcode.MESSAGE_INDEX]
    data = bytearray(src.read_bytes())
    data[index.offset + 9 + 2 + 4] ^= 0x01  # the message index's first timestamp: parses, but is not what was written
    flipped = tmp_path / "flipped.mcap"
    flipped.write_bytes(data)
    problems = McapRecording(flipped, log_problems=False).problems()
    assert len(problems) == 1 and "data section CRC mismatch" in problems[0]
