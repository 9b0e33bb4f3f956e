# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""CRC-32 (the zlib polynomial MCAP uses) with ``combine``: crc(A + B) from crc(A), crc(B), len(B).

Why: an MCAP file carries a CRC per chunk (over its uncompressed records) and one over the
whole data section. For an uncompressed chunk both cover the same bytes; combining the
chunk's CRC into the running data-section CRC instead of hashing those bytes twice keeps
the writer's cost at one CRC pass over each payload. Python's ``zlib`` has no
``crc32_combine``, so this is zlib's algorithm: appending n zero bytes to a CRC is a
linear map over GF(2); the maps for n = 2^k are built once and applied per set bit of n.
"""

from __future__ import annotations

import os
import zlib
from collections.abc import Callable, Sequence
from concurrent.futures import ThreadPoolExecutor

try:  # ISA-L's CRC-32 (same values as zlib's) runs ~5x faster here (11 vs 2.2 GB/s on one core)
    from isal.isal_zlib import crc32
except ImportError:  # requirements.txt pins isal; without it recordings are still checked, only slower
    crc32 = zlib.crc32

_POLYNOMIAL = 0xEDB88320  # reflected CRC-32 (zlib, MCAP)
_MAX_LENGTH_BITS = 64  # MCAP lengths are uint64


def _times(matrix: list[int], vector: int) -> int:
    """Matrix (32 columns as ints) times a 32-bit vector over GF(2)."""
    out, i = 0, 0
    while vector:
        if vector & 1:
            out ^= matrix[i]
        vector >>= 1
        i += 1
    return out


def _square(matrix: list[int]) -> list[int]:
    return [_times(matrix, column) for column in matrix]


def _zero_byte_operators() -> list[list[int]]:
    """Operator k appends 2^k zero bytes to a CRC register."""
    one_bit = [_POLYNOMIAL] + [1 << n for n in range(31)]  # one zero bit
    op = one_bit
    for _ in range(3):  # 1 bit -> 8 bits = one zero byte
        op = _square(op)
    operators = [op]
    for _ in range(_MAX_LENGTH_BITS - 1):
        op = _square(op)
        operators.append(op)
    return operators


_OPERATORS = _zero_byte_operators()


def crc32_combine(crc_a: int, crc_b: int, length_b: int) -> int:
    """The CRC-32 of A followed by B, given crc32(A), crc32(B) and len(B)."""
    if length_b < 0 or length_b >= 1 << _MAX_LENGTH_BITS:
        raise ValueError(f"length_b: {length_b} is outside 0..2^64-1")
    k = 0
    while length_b:
        if length_b & 1:
            crc_a = _times(_OPERATORS[k], crc_a)
        length_b >>= 1
        k += 1
    return crc_a ^ crc_b


_MIN_SEGMENT = 1 << 20  # below this, a thread costs more than it saves


def crc32_of(pieces: Sequence[bytes | bytearray | memoryview]) -> int:
    """CRC-32 of the concatenation of ``pieces`` (no copy)."""
    crc = 0
    for piece in pieces:
        crc = crc32(piece, crc)
    return crc


class ParallelCrc:
    """CRC-32 of big buffers on worker threads, so it overlaps compression and other CRC work.

    Why: CRC-32 runs at about 1.5 GB/s per core, slower than copying a chunk into the page
    cache; ``zlib.crc32`` releases the GIL, so splitting a chunk into segments hashed on
    several cores (joined with :func:`crc32_combine`) and hashing while lz4/zstd compress
    keep the integrity check from halving the recorder's write rate.
    """

    def __init__(self, workers: int | None = None) -> None:
        self._workers = max(1, min(4, os.cpu_count() or 1) if workers is None else workers)
        self._pool: ThreadPoolExecutor | None = None

    def submit(self, pieces: Sequence[bytes | bytearray | memoryview], *, inline_share: bool = True
               ) -> Callable[[], int]:
        """Start hashing ``pieces``; returns a function giving the CRC (waits for the threads).

        ``inline_share``: the caller's thread hashes one segment itself when it asks for the
        result (set False when it has other work, e.g. compressing, to do meanwhile).
        """
        total = sum(len(p) for p in pieces)
        parts = min(self._workers, total // _MIN_SEGMENT)
        if parts <= 1:
            return lambda: crc32_of(pieces)
        if self._pool is None:
            self._pool = ThreadPoolExecutor(self._workers, thread_name_prefix="mcap-crc")
        segments = _split(pieces, -(-total // parts))
        inline = segments.pop() if inline_share else None
        futures = [(self._pool.submit(crc32_of, seg), sum(len(p) for p in seg)) for seg in segments]

        def result() -> int:
            tail = None if inline is None else (crc32_of(inline), sum(len(p) for p in inline))
            crc = 0
            for future, length in futures:
                crc = crc32_combine(crc, future.result(), length)
            if tail is not None:
                crc = crc32_combine(crc, *tail)
            return crc

        return result

    def close(self) -> None:
        """Stop the worker threads."""
        if self._pool is not None:
            self._pool.shutdown(wait=True)
            self._pool = None


def _split(pieces: Sequence[bytes | bytearray | memoryview], size: int) -> list[list[memoryview]]:
    """Consecutive segments of about ``size`` bytes, as views (big pieces are cut, never copied)."""
    segments: list[list[memoryview]] = [[]]
    room = size
    for piece in pieces:
        view = memoryview(piece).cast("B")
        while len(view):
            if room == 0:
                segments.append([])
                room = size
            take = view[:room]
            segments[-1].append(take)
            room -= len(take)
            view = view[len(take):]
    return [s for s in segments if s]
