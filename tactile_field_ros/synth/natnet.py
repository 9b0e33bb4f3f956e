# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Simulated mocap as NatNet 3.x FrameOfData packets, to feed the mocap relay over a real UDP socket.

The codec itself is protocol code and lives in :mod:`tactile_field_ros.sensors.natnet`; it is
re-exported here for the simulator's callers.
"""

from __future__ import annotations

from collections.abc import Iterator

from tactile_field_ros.sensors.natnet import (  # noqa: F401 - re-exported
    NAT_FRAMEOFDATA,
    NatNetAnalogDevice,
    NatNetError,
    NatNetFrame,
    NatNetLabeledMarker,
    NatNetRigidBody,
    decode_frame_of_data,
    encode_frame_of_data,
)
from tactile_field_ros.synth.mocap_sim import MocapStream


def mocap_packets(stream: MocapStream, clock_hz: int = 10_000_000) -> Iterator[tuple[int, bytes]]:
    """(arrival ns, FrameOfData packet) for every frame of a simulated mocap stream.

    The float64 timestamp is seconds of the mocap clock (the frame's stamp), the uint64 stamps are
    ticks of a ``clock_hz`` hi-res clock on the same timebase, as Motive sends them.
    """
    for k in range(stream.frame_numbers.size):
        bodies = tuple(
            NatNetRigidBody(body.body_id, tuple(float(v) for v in stream.positions[b, k]),
                            tuple(float(v) for v in stream.orientations[b, k]), float(stream.mean_error[b, k]),
                            1 if stream.valid[b, k] else 0)
            for b, body in enumerate(stream.bodies)
        )
        stamp = int(stream.stamp_ns[k])
        ticks = stamp * clock_hz // 1_000_000_000
        frame = NatNetFrame(int(stream.frame_numbers[k]), bodies, timestamp=stamp / 1e9,
                            stamp_camera_mid_exposure=ticks, stamp_data_received=ticks + clock_hz // 1000,
                            stamp_transmit=ticks + 2 * clock_hz // 1000)
        yield int(stream.arrival_ns[k]), encode_frame_of_data(frame)
