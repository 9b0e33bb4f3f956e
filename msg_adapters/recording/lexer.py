# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Tolerant MCAP record lexer: every complete record with its file offset, stopping cleanly.

Why: a recording cut off by a kill or power loss has no footer, no summary and maybe half
a chunk at the end. The reader, ``recover`` and the conformance checks all need the same
thing: walk the records in file order, parse them with the ``mcap`` library's record
classes, skip unknown opcodes and unknown trailing record bytes (the spec's padding rule),
and report *why* the walk stopped instead of raising mid-file.

Every length is untrusted: it is compared with the bytes left in the file before anything
is read, so a record claiming more than is there ends the walk ("truncated here") and is
never an allocation. A record whose framing is intact but whose body does not parse is
skipped and named; a chunk whose length field is garbled is read as long as its own fields
say, when that fits. The data-section CRC (DataEnd) is checked on the way.
"""

from __future__ import annotations

import io
import struct
from collections.abc import Iterator
from dataclasses import dataclass, field
from typing import BinaryIO

from mcap.data_stream import ReadDataStream
from mcap.exceptions import EndOfFile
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

from tactile_field_ros_msg_adapters.recording.crc import crc32

from .crc import crc32_combine
from .errors import RecordingError

MAGIC = b"\x89MCAP0\r\n"
RECORD_HEAD = struct.Struct("<BQ")
_MESSAGE_HEAD = struct.Struct("<HIQQ")
CHUNK_FIXED_HEAD = struct.Struct("<QQQII")  # start, end, uncompressed size, CRC, compression length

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
    """One complete record: opcode, offset of its opcode byte, parsed record (None if unknown), body length."""

    opcode: int
    offset: int
    record: McapRecord | None
    length: int = 0


@dataclass
class LexResult:
    """Why a lex stopped: ``complete`` (footer + magic), or the reason it ended early.

    ``cut_offset`` is the offset of a record that runs past the end of the file (a cut-off
    file, or a corrupt length), and ``cut_opcode`` its opcode: a cut-off chunk still holds
    complete messages (see ``chunks.salvage_cut_chunk``). ``data_crc_problem`` is set when
    the DataEnd record's data-section CRC does not match the bytes before it. ``skipped``
    names records whose framing was intact but whose body did not parse.
    """

    complete: bool = False
    stop_reason: str = ""
    end_offset: int = 0
    cut_offset: int | None = None
    cut_opcode: int | None = None
    data_crc_problem: str = ""
    skipped: list[str] = field(default_factory=list)


class _DataCrc:
    """Running CRC-32 of the data section (magic up to the DataEnd record), as the lexer walks it.

    An uncompressed chunk's records are covered by its own CRC, checked when the chunk is
    read; combining that CRC in instead of hashing the records again halves the read cost.
    If the chunk CRC is wrong the chunk is reported on its own, and this CRC fails with it.
    """

    def __init__(self) -> None:
        self.value = crc32(MAGIC)

    def add(self, head: bytes, body: bytes, record: McapRecord | None) -> None:
        self.value = crc32(head, self.value)
        if isinstance(record, Chunk) and record.compression == "" and record.uncompressed_crc != 0:
            data_start = CHUNK_FIXED_HEAD.size + len(record.compression.encode()) + 8
            data_end = data_start + len(record.data)
            self.value = crc32(body[:data_start], self.value)
            self.value = crc32_combine(self.value, record.uncompressed_crc, len(record.data))
            self.value = crc32(body[data_end:], self.value)
        else:
            self.value = crc32(body, self.value)


def parse_body(opcode: int, body: bytes) -> McapRecord | None:
    """Parse one record body with the ``mcap`` record classes; trailing extra bytes are ignored.

    Every way a garbled body can fail to parse (short fields, bad UTF-8, a length past the
    body) becomes a RecordingError naming the record; nothing else is caught.
    """
    try:
        if opcode == Opcode.MESSAGE:
            channel_id, sequence, log_time, publish_time = _MESSAGE_HEAD.unpack_from(body)
            return Message(channel_id=channel_id, sequence=sequence, log_time=log_time,
                           publish_time=publish_time, data=body[_MESSAGE_HEAD.size:])
        parser = _PARSERS.get(opcode)
        if parser is None:
            return None
        return parser(ReadDataStream(io.BytesIO(body)))
    except (struct.error, EndOfFile, UnicodeDecodeError, OverflowError) as exc:
        raise RecordingError(f"{_opname(opcode)} record: {_describe(exc)}") from exc


def _describe(exc: Exception) -> str:
    if isinstance(exc, EndOfFile):
        return "a field runs past the end of the record"
    if isinstance(exc, OverflowError):
        return "a length field is larger than any file"
    return str(exc) or type(exc).__name__


def check_magic(f: BinaryIO, path: object = "<stream>") -> None:
    """Raise RecordingError unless the stream starts with the MCAP magic."""
    head = f.read(len(MAGIC))
    if head != MAGIC:
        raise RecordingError(f"{path}: not an MCAP file (invalid magic {head!r})")


def file_size(f: BinaryIO) -> int:
    """Bytes in the open file (lengths read from it are checked against what is really there)."""
    here = f.tell()
    size = f.seek(0, io.SEEK_END)
    f.seek(here)
    return size


def read_record_at(f: BinaryIO, offset: int, size: int | None = None) -> tuple[int, bytes]:
    """(opcode, body) of the record at ``offset``; RecordingError if its length runs past the file.

    Why: the length field is untrusted input; it is compared with the bytes left before
    anything is read, so a garbled length is an error and never an allocation.
    """
    size = file_size(f) if size is None else size
    f.seek(offset)
    head = f.read(RECORD_HEAD.size)
    if len(head) < RECORD_HEAD.size:
        raise RecordingError(f"record at offset {offset}: truncated record header")
    opcode, length = RECORD_HEAD.unpack(head)
    left = size - offset - RECORD_HEAD.size
    if length > left:
        raise RecordingError(f"{_opname(opcode)} record at offset {offset}: length {length} "
                             f"but only {left} bytes left in the file")
    return opcode, f.read(length)


def lex_file(f: BinaryIO, result: LexResult, *, path: object = "<stream>",
             check_data_crc: bool = True) -> Iterator[LexedRecord]:
    """Yield every complete top-level record after the leading magic; fill ``result`` at the end.

    A record whose length runs past the end of the file stops the walk ("truncated here");
    its opcode and offset are kept in ``result`` so a cut-off chunk can be salvaged.
    """
    size = file_size(f)
    f.seek(0)
    check_magic(f, path)
    offset = len(MAGIC)
    data_crc = _DataCrc() if check_data_crc else None
    while True:
        head = f.read(RECORD_HEAD.size)
        if len(head) < RECORD_HEAD.size:
            result.stop_reason = "end of file before a footer" if head == b"" else "truncated record header"
            break
        opcode, length = RECORD_HEAD.unpack(head)
        left = size - offset - RECORD_HEAD.size
        if length > left and opcode == Opcode.CHUNK:
            length = _chunk_length_from_contents(f, offset, length, left, result)
        if length > left:
            result.cut_offset, result.cut_opcode = offset, opcode
            result.stop_reason = (f"truncated {_opname(opcode)} record at offset {offset} "
                                  f"(length {length}, {left} bytes left)")
            break
        body = f.read(length)
        garbled = False
        try:
            record = parse_body(opcode, body)
        except RecordingError as exc:  # garbled body inside intact framing: skip it, go on
            result.skipped.append(f"unparsable record at offset {offset} skipped: {exc}")
            record, garbled = None, True
        if opcode == Opcode.DATA_END and data_crc is not None:
            _check_data_crc(record, data_crc.value, offset, result)
            data_crc = None
        if data_crc is not None:
            data_crc.add(head, body, record)
        if not garbled:
            yield LexedRecord(opcode, offset, record, length)
        offset += RECORD_HEAD.size + length
        if opcode == Opcode.FOOTER:
            result.complete = f.read(len(MAGIC)) == MAGIC
            result.stop_reason = "" if result.complete else "footer without trailing magic"
            break
    result.end_offset = offset


def _chunk_length_from_contents(f: BinaryIO, offset: int, length: int, left: int, result: LexResult) -> int:
    """A chunk's record length as its own fields give it, when the length field is garbled.

    Why: a chunk states its compression name and records length inside; when those fit in
    the file, the walk can go on after the chunk instead of losing everything behind a
    single bad length field. The chunk's CRC then tells whether the guess was right (a
    chunk that fails it is skipped). A chunk cut off by the end of the file keeps ``length``.
    """
    here = f.tell()
    fixed = f.read(CHUNK_FIXED_HEAD.size)
    if len(fixed) < CHUNK_FIXED_HEAD.size:
        f.seek(here)
        return length
    name_length = CHUNK_FIXED_HEAD.unpack(fixed)[4]
    f.seek(here + CHUNK_FIXED_HEAD.size + name_length)
    records = f.read(8)
    f.seek(here)
    if len(records) < 8:
        return length
    implied = CHUNK_FIXED_HEAD.size + name_length + 8 + struct.unpack("<Q", records)[0]
    if implied > left:
        return length
    result.skipped.append(f"chunk record at offset {offset}: length field says {length} bytes but only {left} "
                          f"are left; read as the {implied} bytes its contents give")
    return implied


def _check_data_crc(record: McapRecord | None, crc: int, offset: int, result: LexResult) -> None:
    written = record.data_section_crc if isinstance(record, DataEnd) else 0
    if written != 0 and written != crc:  # 0: the writer did not compute one (spec)
        result.data_crc_problem = (f"data section CRC mismatch at the DataEnd record (offset {offset}): "
                                   f"file says {written:#010x}, bytes give {crc:#010x}")


def _opname(opcode: int) -> str:
    try:
        return Opcode(opcode).name.lower()
    except ValueError:
        return f"opcode 0x{opcode:02x}"


def lex_chunk(data: bytes) -> Iterator[tuple[int, int, McapRecord | None]]:
    """Yield (opcode, offset in the uncompressed chunk, record) for the records inside a chunk."""
    view = memoryview(data)
    pos, end = 0, len(data)
    while pos + RECORD_HEAD.size <= end:
        opcode, length = RECORD_HEAD.unpack_from(view, pos)
        stop = pos + RECORD_HEAD.size + length
        if stop > end:
            raise RecordingError(f"chunk: record at {pos} runs past the chunk end")
        yield opcode, pos, parse_body(opcode, bytes(view[pos + RECORD_HEAD.size:stop]))
        pos = stop


def index_chunk(data: bytes) -> Iterator[tuple[int, int, McapRecord | tuple[int, int, int, int, int]]]:
    """Like :func:`lex_chunk`, but messages come as (channel_id, sequence, log_time, publish_time, payload size).

    Why: indexing must not copy megabytes of image payload it will read again later.
    """
    pos, end = 0, len(data)
    while pos + RECORD_HEAD.size <= end:
        opcode, length = RECORD_HEAD.unpack_from(data, pos)
        start, stop = pos + RECORD_HEAD.size, pos + RECORD_HEAD.size + length
        if stop > end:
            raise RecordingError(f"chunk: record at {pos} runs past the chunk end")
        if opcode == Opcode.MESSAGE:
            if length < _MESSAGE_HEAD.size:
                raise RecordingError(f"chunk: message record at {pos} is {length} bytes, "
                                     f"shorter than a message header")
            yield opcode, pos, (*_MESSAGE_HEAD.unpack_from(data, start), length - _MESSAGE_HEAD.size)
        else:
            yield opcode, pos, parse_body(opcode, bytes(data[start:stop]))
        pos = stop


def whole_records_length(data: bytes | memoryview) -> int:
    """Length of the longest prefix of ``data`` made of complete records (a cut-off chunk's usable part)."""
    pos, end = 0, len(data)
    while pos + RECORD_HEAD.size <= end:
        _, length = RECORD_HEAD.unpack_from(data, pos)
        if pos + RECORD_HEAD.size + length > end:
            break
        pos += RECORD_HEAD.size + length
    return pos


def message_at(data: bytes, offset: int) -> Message:
    """Parse the Message record starting at ``offset`` of an uncompressed chunk (one payload copy)."""
    opcode, length = RECORD_HEAD.unpack_from(data, offset)
    if opcode != Opcode.MESSAGE:
        raise RecordingError(f"chunk: no message record at offset {offset} (opcode 0x{opcode:02x})")
    start = offset + RECORD_HEAD.size
    channel_id, sequence, log_time, publish_time = _MESSAGE_HEAD.unpack_from(data, start)
    payload = data[start + _MESSAGE_HEAD.size:start + length]
    return Message(channel_id=channel_id, sequence=sequence, log_time=log_time,
                   publish_time=publish_time, data=bytes(payload))
