# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Chunk payloads: bounded decompression, the CRC check, and what a cut-off chunk still holds.

Why a module of its own: every byte count in a chunk (its uncompressed size, a zstd frame's
content size, an lz4 frame's blocks) comes from the file and is untrusted. Decompression
here produces at most the size the chunk header declares (plus one byte, to notice more),
into buffers no larger than the compressed bytes can plausibly fill, so a garbled header
or a decompression bomb costs at most what the chunk claims and what its data really
expands to, never what a frame header inside it claims. A chunk whose CRC fails is refused,
so corrupted payloads are never passed on; a CRC of 0 means "not computed" (MCAP spec).
"""

from __future__ import annotations

from typing import BinaryIO

from mcap.records import Chunk

from tactile_field_ros_msg_adapters.recording.crc import crc32

from .errors import RecordingError
from .lexer import CHUNK_FIXED_HEAD, RECORD_HEAD, whole_records_length

_STEP = 1 << 20  # smallest decompression buffer grown to
_LZ4_MAX_RATIO = 256  # lz4 cannot expand data more than ~255x: a bigger claim is grown to step by step
_INCOMPRESSIBLE_OVERHEAD = 100  # lz4 / zstd grow incompressible data by well under 1 %
_FRAME_OVERHEAD = 1 << 16  # frame headers, block headers, checksums
_ZSTD_FIRST_RATIO = 64  # zstd can (zeros): past 64x the buffer is grown to step by step


def chunk_data(chunk: Chunk, *, validate_crc: bool = True) -> bytes:
    """The chunk's records, decompressed and CRC-checked; RecordingError when they are damaged."""
    size = chunk.uncompressed_size
    data = decompress(chunk.compression, chunk.data, size)
    if len(data) != size:
        raise RecordingError(f"chunk: {len(data)}{'+' if len(data) > size else ''} bytes after decompression, "
                             f"header says {size}")
    if validate_crc and chunk.uncompressed_crc != 0:
        crc = crc32(data)
        if crc != chunk.uncompressed_crc:
            raise RecordingError(f"chunk: CRC mismatch (corrupt chunk: header says {chunk.uncompressed_crc:#010x}, "
                                 f"data gives {crc:#010x})")
    return data


def decompress(compression: str, data: bytes, limit: int, *, partial: bool = False) -> bytes:
    """At most ``limit + 1`` decompressed bytes (one more than a valid chunk holds, to tell "too many").

    ``partial``: ``data`` is the cut-off start of a frame; return what its complete blocks give
    instead of raising for the missing end.
    """
    if compression == "":
        return data
    if compression == "zstd":
        return _zstd(data, limit, partial)
    if compression == "lz4":
        return _lz4(data, limit, partial)
    raise RecordingError(f"chunk: unsupported compression {compression!r}")


def _zstd(data: bytes, limit: int, partial: bool) -> bytes:
    import zstandard

    try:
        declared = zstandard.frame_content_size(data)
    except zstandard.ZstdError as exc:
        raise RecordingError(f"chunk: not a zstd frame ({exc})") from exc
    if declared > limit:  # -1: the frame does not say
        raise RecordingError(f"chunk: zstd frame says {declared} bytes, chunk header says {limit}")
    pieces, got = [], 0
    ask = _first_ask(limit, len(data), _ZSTD_FIRST_RATIO)
    try:
        with zstandard.ZstdDecompressor().stream_reader(data) as reader:
            while got <= limit:
                piece = reader.read(ask)  # allocates ``ask`` bytes: never more than the chunk may hold
                if not piece:
                    break
                pieces.append(piece)
                got += len(piece)
                ask = _next_ask(limit, got)
    except zstandard.ZstdError as exc:
        if not partial:
            raise RecordingError(f"chunk: corrupt zstd data ({exc})") from exc
    return pieces[0] if len(pieces) == 1 else b"".join(pieces)


def _lz4(data: bytes, limit: int, partial: bool) -> bytes:
    import lz4.frame

    decompressor = lz4.frame.LZ4FrameDecompressor()
    pieces, got = [], 0
    ask = _first_ask(limit, len(data), _LZ4_MAX_RATIO)
    pending = data
    try:
        while True:
            piece = decompressor.decompress(pending, max_length=ask)  # allocates ``ask`` bytes
            pending = b""
            pieces.append(piece)
            got += len(piece)
            if decompressor.eof or decompressor.needs_input or got > limit:  # frame end / all input used
                break
            ask = _next_ask(limit, got)
    except RuntimeError as exc:  # lz4.frame's error for corrupt frames
        if not partial:
            raise RecordingError(f"chunk: corrupt lz4 data ({exc})") from exc
    return pieces[0] if len(pieces) == 1 else b"".join(pieces)


def _first_ask(limit: int, compressed: int, ratio: int) -> int:
    """First output buffer: the whole chunk when that is plausible for its compressed size, else a step.

    One call decompresses a normal chunk (no joins); a tiny frame claiming a huge chunk
    grows its buffer step by step, so memory follows what it really expands to.
    """
    return min(limit + 1, max(_STEP, ratio * compressed))


def _next_ask(limit: int, got: int) -> int:
    return max(1, min(max(_STEP, got), limit + 1 - got))  # doubling: few calls, bounded waste


def read_cut_chunk(f: BinaryIO, offset: int, size: int) -> bytes:
    """The body bytes of the cut-off chunk record at ``offset`` worth salvaging, read from ``f``.

    Why not simply the rest of the file: behind a garbled length there may be gigabytes. A
    chunk's stored records are at most its declared uncompressed size (compression adds a
    fraction of a percent on incompressible data), so no more than that is read.
    """
    start = offset + RECORD_HEAD.size
    f.seek(start)
    fixed = f.read(CHUNK_FIXED_HEAD.size)
    if len(fixed) < CHUNK_FIXED_HEAD.size:
        return fixed
    _, _, uncompressed, _, name_length = CHUNK_FIXED_HEAD.unpack(fixed)
    header = CHUNK_FIXED_HEAD.size + name_length + 8
    most = header + uncompressed + uncompressed // _INCOMPRESSIBLE_OVERHEAD + _FRAME_OVERHEAD
    f.seek(start)
    return f.read(min(most, size - start))


def salvage_cut_chunk(body: bytes) -> tuple[Chunk, bytes]:
    """The header of a chunk whose record was cut off, and the complete records its bytes still hold.

    Why: a recording cut at 10 % of a large uncompressed (or lz4 / zstd) chunk still holds
    hundreds of whole messages; readers that need the whole chunk (the mcap library's stream
    reader) lose all of them. The chunk CRC covers the whole chunk, so these records cannot
    be checked: they are what the writer handed to the OS before the cut.
    """
    if len(body) < CHUNK_FIXED_HEAD.size:
        raise RecordingError("cut-off chunk: its header is incomplete")
    start, end, size, crc, name_length = CHUNK_FIXED_HEAD.unpack_from(body)
    pos = CHUNK_FIXED_HEAD.size
    if pos + name_length + 8 > len(body):
        raise RecordingError("cut-off chunk: its header is incomplete")
    try:
        compression = body[pos:pos + name_length].decode()
    except UnicodeDecodeError as exc:
        raise RecordingError("cut-off chunk: compression name is not UTF-8") from exc
    records = decompress(compression, body[pos + name_length + 8:], size, partial=True)[:size]
    header = Chunk(message_start_time=start, message_end_time=end, uncompressed_size=size, uncompressed_crc=crc,
                   compression=compression, data=b"")
    return header, records[:whole_records_length(records)]
