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
