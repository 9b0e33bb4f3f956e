# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Seeded mutations of NatNet packets, for the fuzz tests of the decoder and the mocap relay.

Most mutations keep the header's payload size consistent, so that the damage reaches the payload
parser instead of stopping at the size check.
"""

from __future__ import annotations

import random
import struct

#: Values written where a count may be: negative, huge, boundary.
INTERESTING_INT32 = (-1, -2, -(2**31), 2**31 - 1, 2**30, 0x10000, 0xFFFF, 0, 1, 7)


def mutate(packet: bytes, rng: random.Random) -> bytes:
    data = bytearray(packet)
    for _ in range(rng.randint(1, 4)):
        op = rng.randrange(6)
        if op == 0 and data:  # flip a bit
            i = rng.randrange(len(data))
            data[i] ^= 1 << rng.randrange(8)
        elif op == 1 and len(data) >= 8:  # a count-like int32 where one may be
            i = rng.randrange(4, len(data) - 3)
            struct.pack_into("<i", data, i, rng.choice(INTERESTING_INT32))
        elif op == 2 and data:  # cut off
            del data[rng.randrange(len(data)):]
        elif op == 3:  # insert random bytes
            i = rng.randrange(len(data) + 1)
            data[i:i] = rng.randbytes(rng.randint(1, 16))
        elif op == 4 and len(data) > 1:  # delete a slice
            i = rng.randrange(len(data))
            del data[i:i + rng.randint(1, 16)]
        elif op == 5 and data:  # repeat a slice
            i = rng.randrange(len(data))
            data[i:i] = data[i:i + rng.randint(1, 64)]
    if len(data) >= 4 and rng.random() < 0.9:  # keep the header consistent so the payload gets parsed
        struct.pack_into("<HH", data, 0, 7, min(len(data) - 4, 0xFFFF))
    return bytes(data)
