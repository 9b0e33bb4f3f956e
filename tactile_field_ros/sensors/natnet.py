# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""NatNet 3.x FrameOfData packets: the decoder the mocap relay runs, and the encoder simulators and tests use.

Layout (little endian), after the packet header ``uint16 message id (7), uint16 payload size``:
frame number; marker sets (name NUL-terminated, count, xyz float32 each); other (unlabelled)
markers; rigid bodies (int32 id, xyz, qx qy qz qw float32, float32 mean marker error, int16 params
with bit 0 = tracking valid; no per-body marker lists from NatNet 3.0 on); skeletons (id, rigid
bodies as above); labelled markers (int32 id = model_id << 16 | marker_id, xyz, float32 size, int16
params, float32 residual); force plates and devices (id, channels, frames of float32); then uint32
timecode and sub-timecode, float64 timestamp (s), uint64 camera mid-exposure, data-received and
transmit stamps (hi-res clock ticks), int16 frame params (bit 0 recording, bit 1 tracked models
changed) and an int32 end-of-data marker 0. This is what Motive 2.x sends (checked byte-for-byte
against a Motive 2.1 capture in the tests).

Packets arrive from the network and are untrusted: every count is checked against the bytes left
before anything is read or allocated for it, and :class:`NatNetError` is the only error the decoder
raises for a bad packet.
"""

from __future__ import annotations

import struct
from collections.abc import Sequence
from dataclasses import dataclass, field

from tactile_field_ros.validation import ValidationError

NAT_FRAMEOFDATA = 7


class NatNetError(ValidationError):
    """A packet that is not a well-formed NatNet 3.x FrameOfData (truncated, bad count, trailing bytes)."""


@dataclass(frozen=True)
class NatNetRigidBody:
    """One rigid body as NatNet 3 sends it."""

    body_id: int
    position: tuple[float, float, float]
    orientation: tuple[float, float, float, float]  # x, y, z, w
    mean_error: float = 0.0
    params: int = 1  # bit 0: tracking valid

    @property
    def tracking_valid(self) -> bool:
        """Bit 0 of ``params``."""
        return bool(self.params & 0x01)


@dataclass(frozen=True)
class NatNetLabeledMarker:
    """A labelled marker: ``model_id`` and ``marker_id`` pack into one int32 on the wire."""

    model_id: int
    marker_id: int
    position: tuple[float, float, float]
    size: float
    params: int = 0
    residual: float = 0.0


@dataclass(frozen=True)
class NatNetAnalogDevice:
    """A force plate or device: id and per-channel frames of float32 samples."""

    device_id: int
    channels: tuple[tuple[float, ...], ...] = ()


@dataclass(frozen=True)
class NatNetFrame:
    """A decoded or to-be-encoded FrameOfData (NatNet 3.x)."""

    frame_number: int
    rigid_bodies: tuple[NatNetRigidBody, ...] = ()
    marker_sets: tuple[tuple[str, tuple[tuple[float, float, float], ...]], ...] = ()
    other_markers: tuple[tuple[float, float, float], ...] = ()
    skeletons: tuple[tuple[int, tuple[NatNetRigidBody, ...]], ...] = ()
    labeled_markers: tuple[NatNetLabeledMarker, ...] = ()
    force_plates: tuple[NatNetAnalogDevice, ...] = ()
    devices: tuple[NatNetAnalogDevice, ...] = ()
    timecode: int = 0
    timecode_sub: int = 0
    timestamp: float = 0.0
    stamp_camera_mid_exposure: int = 0
    stamp_data_received: int = 0
    stamp_transmit: int = 0
    params: int = 0
    extra: dict = field(default_factory=dict, compare=False)

    @property
    def is_recording(self) -> bool:
        """Frame params bit 0."""
        return bool(self.params & 0x01)

    @property
    def tracked_models_changed(self) -> bool:
        """Frame params bit 1."""
        return bool(self.params & 0x02)


# Smallest wire size of one item of each counted list, so a count is checked before it is trusted.
_MARKER_SET_MIN = 5  # NUL-terminated name + int32 count
_MARKER_SIZE = struct.calcsize("<3f")
_RIGID_BODY_FMT = "<i3f4ffh"
_RIGID_BODY_SIZE = struct.calcsize(_RIGID_BODY_FMT)
_SKELETON_MIN = struct.calcsize("<ii")
_LABELED_MARKER_FMT = "<I3ffhf"
_LABELED_MARKER_SIZE = struct.calcsize(_LABELED_MARKER_FMT)
_DEVICE_MIN = struct.calcsize("<ii")
_CHANNEL_MIN = struct.calcsize("<i")
_SAMPLE_SIZE = struct.calcsize("<f")


def _rigid_body(rb: NatNetRigidBody) -> bytes:
    return struct.pack(_RIGID_BODY_FMT, rb.body_id, *rb.position, *rb.orientation, rb.mean_error, rb.params)


def _devices(devs: Sequence[NatNetAnalogDevice]) -> bytes:
    out = [struct.pack("<i", len(devs))]
    for dev in devs:
        out.append(struct.pack("<ii", dev.device_id, len(dev.channels)))
        for channel in dev.channels:
            out.append(struct.pack(f"<i{len(channel)}f", len(channel), *channel))
    return b"".join(out)


def encode_frame_of_data(frame: NatNetFrame) -> bytes:
    """The whole UDP packet (header + payload) for ``frame`` in the NatNet 3.x layout."""
    out = [struct.pack("<ii", frame.frame_number, len(frame.marker_sets))]
    for name, markers in frame.marker_sets:
        out.append(name.encode("utf-8") + b"\x00")
        out.append(struct.pack("<i", len(markers)))
        out.extend(struct.pack("<3f", *m) for m in markers)
    out.append(struct.pack("<i", len(frame.other_markers)))
    out.extend(struct.pack("<3f", *m) for m in frame.other_markers)
    out.append(struct.pack("<i", len(frame.rigid_bodies)))
    out.extend(_rigid_body(rb) for rb in frame.rigid_bodies)
    out.append(struct.pack("<i", len(frame.skeletons)))
    for skel_id, bodies in frame.skeletons:
        out.append(struct.pack("<ii", skel_id, len(bodies)))
        out.extend(_rigid_body(rb) for rb in bodies)
    out.append(struct.pack("<i", len(frame.labeled_markers)))
    for m in frame.labeled_markers:
        packed_id = ((m.model_id & 0xFFFF) << 16) | (m.marker_id & 0xFFFF)
        out.append(struct.pack(_LABELED_MARKER_FMT, packed_id, *m.position, m.size, m.params, m.residual))
    out.append(_devices(frame.force_plates))
    out.append(_devices(frame.devices))
    out.append(struct.pack("<IIdQQQhi", frame.timecode, frame.timecode_sub, frame.timestamp,
                           frame.stamp_camera_mid_exposure, frame.stamp_data_received, frame.stamp_transmit,
                           frame.params, 0))
    payload = b"".join(out)
    if len(payload) > 0xFFFF:
        raise NatNetError(f"encode_frame_of_data: payload of {len(payload)} bytes does not fit a NatNet packet")
    return struct.pack("<HH", NAT_FRAMEOFDATA, len(payload)) + payload


class _Reader:
    """A cursor over one payload that refuses to read past its end."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.pos = 0

    def take(self, fmt: str) -> tuple:
        size = struct.calcsize(fmt)
        if self.pos + size > len(self.data):
            raise NatNetError(f"NatNet FrameOfData: truncated at byte {self.pos} (need {size} more)")
        values = struct.unpack_from(fmt, self.data, self.pos)
        self.pos += size
        return values

    def count(self, what: str, item_size: int) -> int:
        """An int32 count of ``what``, refused when negative or larger than the bytes left could hold."""
        at = self.pos
        (n,) = self.take("<i")
        if n < 0:
            raise NatNetError(f"NatNet FrameOfData: negative {what} count {n} at byte {at}")
        left = len(self.data) - self.pos
        if n * item_size > left:
            raise NatNetError(f"NatNet FrameOfData: {what} count {n} at byte {at} needs at least "
                              f"{n * item_size} bytes, {left} left")
        return n

    def cstring(self) -> str:
        end = self.data.find(b"\x00", self.pos)
        if end < 0:
            raise NatNetError(f"NatNet FrameOfData: unterminated name at byte {self.pos}")
        text = self.data[self.pos:end].decode("utf-8", errors="replace")
        self.pos = end + 1
        return text

    def rigid_body(self) -> NatNetRigidBody:
        v = self.take(_RIGID_BODY_FMT)
        return NatNetRigidBody(v[0], v[1:4], v[4:8], v[8], v[9])

    def devices(self, what: str) -> tuple[NatNetAnalogDevice, ...]:
        devs = []
        for _ in range(self.count(what, _DEVICE_MIN)):
            (dev_id,) = self.take("<i")
            channels = []
            for _ in range(self.count(f"{what} channel", _CHANNEL_MIN)):
                n = self.count(f"{what} sample", _SAMPLE_SIZE)
                channels.append(self.take(f"<{n}f"))
            devs.append(NatNetAnalogDevice(dev_id, tuple(channels)))
        return tuple(devs)


def decode_frame_of_data(packet: bytes) -> NatNetFrame:
    """Parse a whole FrameOfData packet (header + payload) in the NatNet 3.x layout; NatNetError if malformed."""
    if len(packet) < 4:
        raise NatNetError("NatNet packet: shorter than its 4-byte header")
    message_id, size = struct.unpack_from("<HH", packet, 0)
    if message_id != NAT_FRAMEOFDATA:
        raise NatNetError(f"NatNet packet: message id {message_id} is not FrameOfData ({NAT_FRAMEOFDATA})")
    if len(packet) != 4 + size:
        raise NatNetError(f"NatNet packet: header says {size} payload bytes, packet has {len(packet) - 4}")
    r = _Reader(bytes(packet[4:]))
    (frame_number,) = r.take("<i")
    sets = []
    for _ in range(r.count("marker set", _MARKER_SET_MIN)):
        name = r.cstring()
        n = r.count("marker", _MARKER_SIZE)
        sets.append((name, tuple(r.take("<3f") for _ in range(n))))
    n_other = r.count("unlabelled marker", _MARKER_SIZE)
    other = tuple(r.take("<3f") for _ in range(n_other))
    n_rb = r.count("rigid body", _RIGID_BODY_SIZE)
    bodies = tuple(r.rigid_body() for _ in range(n_rb))
    skeletons = []
    for _ in range(r.count("skeleton", _SKELETON_MIN)):
        (skel_id,) = r.take("<i")
        n = r.count("skeleton rigid body", _RIGID_BODY_SIZE)
        skeletons.append((skel_id, tuple(r.rigid_body() for _ in range(n))))
    labeled = []
    for _ in range(r.count("labelled marker", _LABELED_MARKER_SIZE)):
        v = r.take(_LABELED_MARKER_FMT)
        labeled.append(NatNetLabeledMarker(v[0] >> 16, v[0] & 0xFFFF, v[1:4], v[4], v[5], v[6]))
    plates = r.devices("force plate")
    devices = r.devices("device")
    tc, tc_sub, ts, mid, received, transmit, params = r.take("<IIdQQQh")
    if r.pos + 4 <= len(r.data):
        r.take("<i")  # end-of-data marker
    if r.pos != len(r.data):
        raise NatNetError(f"NatNet FrameOfData: {len(r.data) - r.pos} unexpected trailing bytes")
    return NatNetFrame(frame_number, bodies, tuple(sets), other, tuple(skeletons), tuple(labeled), plates, devices,
                       tc, tc_sub, ts, mid, received, transmit, params)
