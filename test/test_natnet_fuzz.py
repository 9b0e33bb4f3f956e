# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The NatNet decoder on hostile packets: real Motive captures, mutated by a seeded loop.

Only NatNetError may leave the decoder, and no count read from a packet may make it allocate more
than the packet could hold. The work per packet is bounded by its bytes (each count is checked against
the bytes left before it is read, see the bad-count test below); the decoder's speed is not asserted
here: a loaded machine makes timings flaky, and speed belongs in bench/.
"""

from __future__ import annotations

import random
import struct
import tracemalloc
from pathlib import Path

import pytest
from natnet_mutation import mutate

from tactile_field_ros.sensors.natnet import (
    NatNetAnalogDevice,
    NatNetError,
    NatNetFrame,
    NatNetRigidBody,
    decode_frame_of_data,
    encode_frame_of_data,
)
from tactile_field_ros.validation import ValidationError

MUTATED_PACKETS = 20_000
PEAK_MEMORY_BYTES = 4 * 2**20


def _with_devices() -> bytes:
    """A frame that fills the lists the captures leave empty (skeletons, force plates, devices)."""
    body = NatNetRigidBody(4, (0.1, 0.2, 0.3), (0.0, 0.0, 0.0, 1.0))
    frame = NatNetFrame(9, (body,), skeletons=((1, (body, body)),),
                        force_plates=(NatNetAnalogDevice(1, ((1.0, 2.0), (3.0,))),),
                        devices=(NatNetAnalogDevice(2, ((4.0, 5.0, 6.0),)),), timestamp=12.5)
    return encode_frame_of_data(frame)


def _seed_packets(external_dir: Path) -> list[bytes]:
    captures = sorted((external_dir / "natnet").rglob("*.bin"))
    assert len(captures) >= 20, f"expected the NatNet captures under {external_dir / 'natnet'}"
    return [p.read_bytes() for p in captures] + [_with_devices()]


def test_only_natnet_error_leaves_the_decoder_in_bounded_memory(external_dir: Path) -> None:
    seeds = _seed_packets(external_dir)
    frames = [p for p in seeds if p[:2] == b"\x07\x00"]  # mutated most often: they reach every list
    rng = random.Random(20260101)
    decoded = refused = 0
    peak = 0
    tracemalloc.start()
    try:
        for k in range(MUTATED_PACKETS):
            packet = mutate(rng.choice(frames if rng.random() < 0.75 else seeds), rng)
            tracemalloc.reset_peak()
            base = tracemalloc.get_traced_memory()[0]
            try:
                decode_frame_of_data(packet)
                decoded += 1
            except NatNetError:
                refused += 1
            except Exception as exc:  # the property under test: report which packet broke it
                pytest.fail(f"packet {k} ({packet.hex()}): {type(exc).__name__}: {exc}")
            peak = max(peak, tracemalloc.get_traced_memory()[1] - base)
    finally:
        tracemalloc.stop()
    assert decoded + refused == MUTATED_PACKETS
    assert decoded > 100 and refused > 1000, (decoded, refused)  # the mutations reach both outcomes
    assert peak < PEAK_MEMORY_BYTES, f"one packet made the decoder allocate {peak} bytes"


def test_unmutated_motive_1_5_capture_is_refused_with_the_decoders_error(external_dir: Path) -> None:
    packet = (external_dir / "natnet" / "natnet-decode" / "frame-motive-1.5.0-001.bin").read_bytes()
    with pytest.raises(NatNetError, match="FrameOfData"):
        decode_frame_of_data(packet)


def _packet_with_sample_count(count: int) -> bytes:
    """A valid frame whose first force-plate channel claims ``count`` samples."""
    packet = bytearray(_with_devices())
    marker = struct.pack("<iii", 1, 2, 2)  # force plate id 1, 2 channels, first channel 2 samples
    i = packet.index(marker) + 8
    struct.pack_into("<i", packet, i, count)
    return bytes(packet)


@pytest.mark.parametrize("count, message", [(-1, "negative force plate sample count -1"),
                                            (2**31 - 1, "force plate sample count 2147483647 .* needs at least")])
def test_a_bad_count_is_named_before_anything_is_read_for_it(count: int, message: str) -> None:
    assert decode_frame_of_data(_packet_with_sample_count(2)).force_plates[0].channels[0] == (1.0, 2.0)
    with pytest.raises(NatNetError, match=message):
        decode_frame_of_data(_packet_with_sample_count(count))


def test_natnet_error_is_a_validation_error_so_hosts_count_it_as_bad_input() -> None:
    assert issubclass(NatNetError, ValidationError)
