# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""CRC-32 helpers of the recorder against zlib's own CRC of the concatenated bytes."""

from __future__ import annotations

import random
import zlib

import pytest

from tactile_field_ros_msg_adapters.recording.crc import ParallelCrc, crc32_combine, crc32_of


def test_combine_equals_the_crc_of_the_concatenation():
    rng = random.Random(7)
    for length_a, length_b in [(0, 0), (0, 5), (5, 0), (1, 1), (3, 4096), (100_000, 3 << 20), (17, 1 << 16)]:
        a, b = rng.randbytes(length_a), rng.randbytes(length_b)
        assert crc32_combine(zlib.crc32(a), zlib.crc32(b), len(b)) == zlib.crc32(a + b), (length_a, length_b)
    with pytest.raises(ValueError, match="length_b"):
        crc32_combine(0, 0, -1)


@pytest.mark.parametrize("sizes", [[], [10], [5 << 20], [921_672] * 5 + [31] * 5, [3 << 20, 100, 7 << 20]])
@pytest.mark.parametrize("inline_share", [True, False])
def test_parallel_crc_equals_zlib(sizes, inline_share):
    rng = random.Random(len(sizes))
    pieces = [rng.randbytes(n) for n in sizes]
    pieces = [memoryview(p) if i % 2 else p for i, p in enumerate(pieces)]  # the recorder hands both kinds
    expected = zlib.crc32(b"".join(bytes(p) for p in pieces))
    workers = ParallelCrc(workers=3)
    try:
        assert workers.submit(pieces, inline_share=inline_share)() == expected
        assert crc32_of(pieces) == expected
    finally:
        workers.close()
