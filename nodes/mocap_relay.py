# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""mocap_relay: OptiTrack NatNet 3.x FrameOfData over UDP -> PoseStamped per rigid body and /tf.

Listens on the NatNet data port (unicast, or joins the multicast group), decodes every packet,
and publishes the bodies named in ``bodies`` ("<natnet id>:<name>"): ``camera``, ``gelsight`` and
``object`` on ``mocap/<name>/pose``, every named body on ``/tf`` (``world`` -> ``<name>``). Bodies
whose tracking-valid flag is clear are not published (PoseStamped cannot say "lost"), so the
consumers see a gap, which their pose buffers refuse to bridge. A packet that does not decode, or
whose own timestamp (``stamp_source: natnet``) is not a stamp a ROS message can carry (NaN, inf,
negative, past builtin_interfaces/Time), is logged, counted and dropped.
"""

from __future__ import annotations

import math
import socket
import struct
import time
from collections import Counter
from dataclasses import dataclass
from typing import Any

import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.sensors.natnet import NAT_FRAMEOFDATA, NatNetError, decode_frame_of_data
from tactile_field_ros.types import PoseSample
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_msg_adapters.convert.stamps import MAX_STAMP_NS
from tactile_field_ros_nodes.component import Component, Out, param
from tactile_field_ros_nodes.param_specs import INT64_MAX, INT64_MIN
from tactile_field_ros_nodes.rclpy_host import run_component

PORTED_BODIES = ("camera", "gelsight", "object")


@dataclass(frozen=True)
class MocapRelayParams:
    """Parameters of the mocap relay."""

    local_address: str = param("0.0.0.0", "address to bind the data socket to")
    data_port: int = param(1511, "NatNet data port", low=1, high=65535)
    use_multicast: bool = param(False, "join the multicast group instead of receiving unicast")
    multicast_address: str = param("239.255.42.99", "NatNet multicast group")
    bodies: list[str] = param(["1:camera", "2:gelsight", "3:object"], "rigid bodies to relay, as '<id>:<name>'")
    frame_id: str = param("world", "the mocap world frame")
    stamp_source: str = param("receive", "receive: host clock at arrival; natnet: the frame's own timestamp",
                              choices=("receive", "natnet"), live=True)
    clock_offset_ns: int = param(0, "added to NatNet timestamps (stamp_source: natnet)", low=INT64_MIN,
                                 high=INT64_MAX, live=True)  # what a ROS integer parameter holds
    poll_period_s: float = param(0.002, "how often the socket is drained", low=1e-4, high=1.0)


def parse_bodies(entries: list) -> dict[int, str]:
    """'<id>:<name>' entries -> {id: name}, refusing malformed or duplicate entries."""
    out: dict[int, str] = {}
    for entry in entries:
        try:
            body_id, name = str(entry).split(":", 1)
            body_id = int(body_id)
        except ValueError:
            raise ValidationError(f"parameter 'bodies': {entry!r} is not '<natnet id>:<name>'") from None
        if not name or body_id in out:
            raise ValidationError(f"parameter 'bodies': empty or duplicate entry {entry!r}")
        out[body_id] = name
    return out


def natnet_stamp_ns(timestamp_s: float, clock_offset_ns: int) -> int:
    """A frame's float64 seconds + offset -> integer ns, refusing what no ROS stamp can hold.

    The timestamp comes off the network: NaN or inf (or a finite value whose nanoseconds overflow
    a float) would raise in ``round()``, and a huge finite one would only fail later, when a message
    is built, so both are refused here by name.
    """
    ns = timestamp_s * 1e9
    if not math.isfinite(ns):
        raise ValidationError(f"NatNet timestamp {timestamp_s!r} s is not a finite number of nanoseconds")
    stamp = round(ns) + clock_offset_ns
    if not 0 <= stamp <= MAX_STAMP_NS:
        raise ValidationError(f"NatNet timestamp {timestamp_s!r} s + offset {clock_offset_ns} ns is outside "
                              f"[0, {MAX_STAMP_NS}] ns")
    return stamp


class MocapRelayNode(Component):
    """See the module docstring."""

    name = "mocap_relay"
    Params = MocapRelayParams
    camera_pose = Out("mocap/camera/pose", PoseSample, qos="sensor")
    gelsight_pose = Out("mocap/gelsight/pose", PoseSample, qos="sensor")
    object_pose = Out("mocap/object/pose", PoseSample, qos="sensor")
    tf = Out("/tf", list, ros_type="tf2_msgs/msg/TFMessage")

    def __init__(self, params: MocapRelayParams | None = None, **kwargs: Any) -> None:
        super().__init__(params, **kwargs)
        self.bodies = parse_bodies(self.params.bodies)
        self.sock: socket.socket | None = None
        self.counts: Counter[str] = Counter()

    @property
    def timer_period_s(self) -> float:  # type: ignore[override]
        """Drain the socket at this period."""
        return self.params.poll_period_s

    def on_start(self) -> None:
        """Bind the UDP data socket (and join the multicast group)."""
        p = self.params
        sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM, socket.IPPROTO_UDP)
        sock.setsockopt(socket.SOL_SOCKET, socket.SO_REUSEADDR, 1)
        sock.bind((p.local_address, p.data_port))
        if p.use_multicast:
            mreq = struct.pack("4s4s", socket.inet_aton(p.multicast_address), socket.inet_aton(
                p.local_address if p.local_address != "0.0.0.0" else "0.0.0.0"))
            sock.setsockopt(socket.IPPROTO_IP, socket.IP_ADD_MEMBERSHIP, mreq)
        sock.setblocking(False)
        self.sock = sock

    def on_timer(self, now_ns: int) -> None:
        """Handle every packet waiting on the socket."""
        while self.sock is not None:
            try:
                data, _ = self.sock.recvfrom(65536)
            except (BlockingIOError, InterruptedError):
                return
            self.handle_packet(data, time.time_ns() if self.params.stamp_source == "receive" else now_ns)

    def handle_packet(self, data: bytes, receive_ns: int) -> None:
        """Decode one NatNet packet and publish its named rigid bodies."""
        if len(data) < 4:
            self.counts["short"] += 1
            self.log.warning("mocap_relay: dropped a %d-byte packet (shorter than the NatNet header)", len(data))
            return
        (message_id,) = struct.unpack_from("<H", data, 0)
        if message_id != NAT_FRAMEOFDATA:
            self.counts[f"message_{message_id}"] += 1
            return
        try:
            frame = decode_frame_of_data(data)
        except NatNetError as exc:
            self.counts["undecodable"] += 1
            self.log.warning("mocap_relay: dropped an undecodable FrameOfData: %s", exc)
            return
        self.counts["frames"] += 1
        if self.params.stamp_source == "natnet":
            try:
                stamp = natnet_stamp_ns(frame.timestamp, self.params.clock_offset_ns)
            except ValidationError as exc:
                self.counts["bad_stamp"] += 1
                self.log.warning("mocap_relay: dropped frame %d: %s", frame.frame_number, exc)
                return
        else:
            stamp = receive_ns
        tf = []
        for rb in frame.rigid_bodies:
            name = self.bodies.get(rb.body_id)
            if name is None:
                self.counts["unknown_body"] += 1
                continue
            if not rb.tracking_valid:
                self.counts["tracking_lost"] += 1
                continue
            try:
                pose = Pose(np.asarray(rb.position, float), np.asarray(rb.orientation, float))
            except ValidationError as exc:
                self.counts["bad_pose"] += 1
                self.log.warning("mocap_relay: body %s: %s", name, exc)
                continue
            sample = PoseSample(stamp, self.params.frame_id, name, pose)
            if name in PORTED_BODIES:
                getattr(self, f"{name}_pose").publish(sample)
            tf.append(sample)
        if tf:
            self.tf.publish(tf)

    def on_shutdown(self) -> None:
        """Close the socket."""
        if self.sock is not None:
            self.sock.close()
            self.sock = None


def main() -> int:
    """``ros2 run tactile_field_ros mocap_relay``."""
    return run_component(MocapRelayNode)
