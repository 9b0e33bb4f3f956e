# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Tolerant MCAP record lexer: every complete record with its file offset, stopping cleanly.

Why: a recording cut off by a kill or power loss has no footer, no summary and maybe half
a chunk at the end. The reader, ``recover`` and the conformance checks all need the same
thing: walk the records in file order, parse them with the ``mcap`` library's record
classes, skip unknown opcodes and unknown trailing record bytes (the spec's padding rule),
and report *why* the walk stopped instead of raising mid-file.
"""

from __future__ import annotations

import io
import struct
import zlib
from collections.abc import Iterator
from dataclasses import dataclass
from typing import BinaryIO

from mcap.data_stream import ReadDataStream
from mcap.opcode import Opcode
from mcap.records import (
    Attachment,
    AttachmentIndex,
    Channel,
    Chunk,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    McapRecord,
    Message,
    MessageIndex,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)

from .errors import RecordingError

MAGIC = b"\x89MCAP0\r\n"
_RECORD_HEAD = struct.Struct("<BQ")
_MESSAGE_HEAD = struct.Struct("<HIQQ")

_PARSERS = {
    Opcode.HEADER: Header.read, Opcode.FOOTER: Footer.read, Opcode.SCHEMA: Schema.read,
    Opcode.CHANNEL: Channel.read, Opcode.CHUNK: Chunk.read, Opcode.MESSAGE_INDEX: MessageIndex.read,
    Opcode.CHUNK_INDEX: ChunkIndex.read, Opcode.ATTACHMENT: Attachment.read,
    Opcode.ATTACHMENT_INDEX: AttachmentIndex.read, Opcode.STATISTICS: Statistics.read,
    Opcode.METADATA: Metadata.read, Opcode.METADATA_INDEX: MetadataIndex.read,
    Opcode.SUMMARY_OFFSET: SummaryOffset.read, Opcode.DATA_END: DataEnd.read,
}


@dataclass
class LexedRecord:
    """One complete record: opcode, offset of its opcode byte, parsed record (None if unknown)."""

    opcode: int
    offset: int
    record: McapRecord | None


@dataclass
class LexResult:
    """Why a lex stopped: ``complete`` (footer + magic), or the reason it ended early."""

    complete: bool = False
    stop_reason: str = ""
    end_offset: int = 0


def parse_body(opcode: int, body: bytes) -> McapRecord | None:
    """Parse one record body with the ``mcap`` record classes; trailing extra bytes are ignored."""
    if opcode == Opcode.MESSAGE:
        channel_id, sequence, log_time, publish_time = _MESSAGE_HEAD.unpack_from(body)
        return Message(channel_id=channel_id, sequence=sequence, log_time=log_time,
                       publish_time=publish_time, data=body[_MESSAGE_HEAD.size:])
    parser = _PARSERS.get(opcode)
    if parser is None:
        return None
    return parser(ReadDataStream(io.BytesIO(body)))


def check_magic(f: BinaryIO, path: object = "<stream>") -> None:
    """Raise RecordingError unless the stream starts with the MCAP magic."""
    head = f.read(len(MAGIC))
    if head != MAGIC:
        raise RecordingError(f"{path}: not an MCAP file (invalid magic {head!r})")


def lex_file(f: BinaryIO, result: LexResult, *, path: object = "<stream>") -> Iterator[LexedRecord]:
    """Yield every complete top-level record after the leading magic; fill ``result`` at the end."""
    f.seek(0)
    check_magic(f, path)
    offset = len(MAGIC)
    while True:
        head = f.read(_RECORD_HEAD.size)
        if len(head) < _RECORD_HEAD.size:
            result.stop_reason = "end of file before a footer" if head == b"" else "truncated record header"
            break
        opcode, length = _RECORD_HEAD.unpack(head)
        body = f.read(length)
        if len(body) < length:
            result.stop_reason = f"truncated {_opname(opcode)} record at offset {offset}"
            break
        try:
            record = parse_body(opcode, body)
        except Exception as exc:  # garbled body: stop here, keep what came before
            result.stop_reason = f"unparsable {_opname(opcode)} record at offset {offset}: {exc}"
            break
        yield LexedRecord(opcode, offset, record)
        offset += _RECORD_HEAD.size + length
        if opcode == Opcode.FOOTER:
            result.complete = f.read(len(MAGIC)) == MAGIC
            result.stop_reason = "" if result.complete else "footer without trailing magic"
            break
    result.end_offset = offset


def _opname(opcode: int) -> str:
    try:
        return Opcode(opcode).name.lower()
    except ValueError:
        return f"opcode 0x{opcode:02x}"


def chunk_data(chunk: Chunk, *, validate_crc: bool = True) -> bytes:
    """Decompress a chunk; verify its CRC when one was written (0 means none)."""
    if chunk.compression == "":
        data = chunk.data
    elif chunk.compression == "zstd":
        import zstandard

        data = zstandard.ZstdDecompressor().decompress(chunk.data, max_output_size=chunk.uncompressed_size)
    elif chunk.compression == "lz4":
        import lz4.frame

        data = lz4.frame.decompress(chunk.data)
    else:
        raise RecordingError(f"chunk: unsupported compression {chunk.compression!r}")
    if len(data) != chunk.uncompressed_size:
        raise RecordingError(f"chunk: {len(data)} bytes after decompression, header says {chunk.uncompressed_size}")
    if validate_crc and chunk.uncompressed_crc != 0 and zlib.crc32(data) != chunk.uncompressed_crc:
        raise RecordingError("chunk: CRC mismatch (corrupt chunk)")
    return data


def lex_chunk(data: bytes) -> Iterator[tuple[int, int, McapRecord | None]]:
    """Yield (opcode, offset in the uncompressed chunk, record) for the records inside a chunk."""
    view = memoryview(data)
    pos, end = 0, len(data)
    while pos + _RECORD_HEAD.size <= end:
        opcode, length = _RECORD_HEAD.unpack_from(view, pos)
        stop = pos + _RECORD_HEAD.size + length
        if stop > end:
            raise RecordingError(f"chunk: record at {pos} runs past the chunk end")
        yield opcode, pos, parse_body(opcode, bytes(view[pos + _RECORD_HEAD.size:stop]))
        pos = stop


def index_chunk(data: bytes) -> Iterator[tuple[int, int, McapRecord | tuple[int, int, int, int, int]]]:
    """Like :func:`lex_chunk`, but messages come as (channel_id, sequence, log_time, publish_time, payload size).

    Why: indexing must not copy megabytes of image payload it will read again later.
    """
    pos, end = 0, len(data)
    while pos + _RECORD_HEAD.size <= end:
        opcode, length = _RECORD_HEAD.unpack_from(data, pos)
        start, stop = pos + _RECORD_HEAD.size, pos + _RECORD_HEAD.size + length
        if stop > end:
            raise RecordingError(f"chunk: record at {pos} runs past the chunk end")
        if opcode == Opcode.MESSAGE:
            yield opcode, pos, (*_MESSAGE_HEAD.unpack_from(data, start), length - _MESSAGE_HEAD.size)
        else:
            yield opcode, pos, parse_body(opcode, bytes(data[start:stop]))
        pos = stop


def message_at(data: bytes, offset: int) -> Message:
    """Parse the Message record starting at ``offset`` of an uncompressed chunk (one payload copy)."""
    opcode, length = _RECORD_HEAD.unpack_from(data, offset)
    if opcode != Opcode.MESSAGE:
        raise RecordingError(f"chunk: no message record at offset {offset} (opcode 0x{opcode:02x})")
    start = offset + _RECORD_HEAD.size
    channel_id, sequence, log_time, publish_time = _MESSAGE_HEAD.unpack_from(data, start)
    payload = data[start + _MESSAGE_HEAD.size:start + length]
    return Message(channel_id=channel_id, sequence=sequence, log_time=log_time,
                   publish_time=publish_time, data=bytes(payload))
