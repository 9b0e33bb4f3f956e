# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Chunks behind a damaged stretch, found through the file's summary.

Why: a garbled record length in the middle of a file ends the linear walk there: from that
point on the record boundaries are unknown. A file that was closed properly still has its
footer and summary at the end, and the summary's chunk indexes say where every chunk
starts and how long it is. Reading those chunks by offset recovers everything behind the
damage. Every offset and length in the summary is untrusted like the rest of the file: each
must lie inside the file and point at a chunk record, and each chunk still has to pass its
CRC when the reader takes it.
"""

from __future__ import annotations

import struct
from dataclasses import dataclass
from typing import BinaryIO

from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, ChunkIndex, Footer, Schema

from .errors import RecordingError
from .lexer import MAGIC, RECORD_HEAD, parse_body, read_record_at

_FOOTER_BODY = 8 + 8 + 4  # summary start, summary offset start, summary CRC
_FOOTER_RECORD = RECORD_HEAD.size + _FOOTER_BODY


@dataclass
class SummaryChunk:
    """A chunk record read at the offset a chunk index gives."""

    offset: int
    length: int  # record body length
    chunk: Chunk


@dataclass
class SummaryFindings:
    """Schemas, channels and the indexes of chunks at offsets from ``after`` on, from the summary."""

    schemas: list[Schema]
    channels: list[Channel]
    chunk_indexes: list[ChunkIndex]
    problems: list[str]


def chunks_after(f: BinaryIO, size: int, after: int) -> SummaryFindings | None:
    """What a file's summary says about chunks at offsets >= ``after``; None when there is no usable summary.

    The chunks themselves are read one at a time with :func:`read_indexed_chunk`, so a large
    file behind the damage is never held in memory at once.
    """
    footer = _footer(f, size)
    if footer is None or not len(MAGIC) <= footer.summary_start <= size - _FOOTER_RECORD - len(MAGIC):
        return None
    found = SummaryFindings([], [], [], [])
    indexes: list[ChunkIndex] = []
    offset = footer.summary_start
    end = size - _FOOTER_RECORD - len(MAGIC)
    while offset < end:
        try:
            opcode, body = read_record_at(f, offset, end)
            record = parse_body(opcode, body)
        except RecordingError as exc:
            found.problems.append(f"summary record at offset {offset} unreadable, summary ends there: {exc}")
            break
        if isinstance(record, ChunkIndex):
            indexes.append(record)
        elif isinstance(record, Schema):
            found.schemas.append(record)
        elif isinstance(record, Channel):
            found.channels.append(record)
        offset += RECORD_HEAD.size + len(body)
    found.chunk_indexes = [index for index in indexes if index.chunk_start_offset >= after]
    return found


def _footer(f: BinaryIO, size: int) -> Footer | None:
    if size < len(MAGIC) * 2 + _FOOTER_RECORD:
        return None
    f.seek(size - len(MAGIC) - _FOOTER_RECORD)
    tail = f.read(_FOOTER_RECORD + len(MAGIC))
    opcode, length = RECORD_HEAD.unpack_from(tail)
    if tail[-len(MAGIC):] != MAGIC or opcode != Opcode.FOOTER or length != _FOOTER_BODY:
        return None
    summary_start, summary_offset_start, summary_crc = struct.unpack_from("<QQI", tail, RECORD_HEAD.size)
    return Footer(summary_start=summary_start, summary_offset_start=summary_offset_start, summary_crc=summary_crc)


def read_indexed_chunk(f: BinaryIO, size: int, index: ChunkIndex) -> SummaryChunk:
    """The chunk record at the index's offset, as long as the index says (its own length field may be the damage).

    RecordingError when the index points outside the file or at something else.
    """
    offset, length = index.chunk_start_offset, index.chunk_length - RECORD_HEAD.size
    if length < 0 or offset + RECORD_HEAD.size + length > size:
        raise RecordingError(f"the chunk index gives {index.chunk_length} bytes at offset {offset}, "
                             f"past the end of the file ({size} bytes)")
    f.seek(offset)
    opcode = f.read(1)[0]
    if opcode != Opcode.CHUNK:
        raise RecordingError(f"no chunk record there (opcode 0x{opcode:02x})")
    f.seek(offset + RECORD_HEAD.size)
    record = parse_body(opcode, f.read(length))
    assert isinstance(record, Chunk)
    return SummaryChunk(offset, length, record)
