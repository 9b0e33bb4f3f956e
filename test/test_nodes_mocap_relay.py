# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""mocap_relay: a real Motive capture decodes to the published pose; simulated and hostile packets over loopback UDP."""

from __future__ import annotations

import json
import random
import socket
import time

import numpy as np
import pytest
from natnet_mutation import mutate

from tactile_field_ros.geometry import Pose
from tactile_field_ros.synth.mocap_sim import MocapBody, MocapConfig, simulate_mocap
from tactile_field_ros.synth.natnet import NatNetFrame, NatNetRigidBody, encode_frame_of_data, mocap_packets
from tactile_field_ros.synth.trajectory import Trajectory
from tactile_field_ros.types import ValidationError
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.convert.stamps import MAX_STAMP_NS
from tactile_field_ros_nodes.local_host import LocalHost
from tactile_field_ros_nodes.mocap_relay import MocapRelayNode, MocapRelayParams, natnet_stamp_ns, parse_bodies


class Collect:
    def __init__(self) -> None:
        self.items: list[tuple[str, str, int, object]] = []

    def wants(self, topic: str) -> bool:
        return True

    def write(self, topic: str, typename: str, stamp: int, payload: object) -> None:
        self.items.append((topic, typename, stamp, payload))

    def close(self) -> None:
        pass


def free_udp_port() -> int:
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def test_motive_capture_is_relayed_with_its_pose_and_stamp(external_dir) -> None:
    base = external_dir / "natnet" / "python_natnet"
    expected = json.loads((external_dir / "natnet" / "expected.json").read_text())
    body = expected["python_natnet"]["files"]["mocapframe_packet_v3.bin"]["expected"]["rigid_bodies"][0]
    relay = MocapRelayNode(MocapRelayParams(bodies=[f"{body['id']}:gelsight"], stamp_source="natnet"))
    host = LocalHost([relay])
    sink = Collect()
    host.add_sink(sink)
    relay.handle_packet((base / "mocapframe_packet_v3.bin").read_bytes(), receive_ns=0)
    relay.handle_packet((base / "serverinfo_packet_v3.bin").read_bytes(), receive_ns=0)  # not a frame: ignored
    relay.handle_packet(b"\x07\x00\x10\x00truncated", receive_ns=0)  # a broken frame: counted, dropped
    host.run()
    host.close()
    poses = [p for t, _, _, p in sink.items if t == "/mocap/gelsight/pose"]
    assert len(poses) == 1
    q = np.asarray(body["orientation_xyzw"])
    assert Pose(np.asarray(body["position"]), q / np.linalg.norm(q)).approx_equal(poses[0].pose, atol=1e-6)
    assert poses[0].stamp == round(1356.1166666666666 * 1e9)
    assert relay.counts["frames"] == 1 and relay.counts["undecodable"] == 1 and relay.counts["message_1"] == 1
    tf = [(ty, p) for t, ty, _, p in sink.items if t == "/tf"]
    assert tf[0][0] == "tf2_msgs/msg/TFMessage"
    msg = registry.decode(registry.encode(tf[0][1], tf[0][0]), tf[0][0], type(poses[0]))
    assert msg[0].child_frame_id == "gelsight"


def test_simulated_stream_over_loopback_udp_reaches_the_pose_topics() -> None:
    traj = Trajectory()
    traj.add(0, Pose(np.zeros(3), [0, 0, 0, 1]))
    traj.add(100_000_000, Pose(np.array([0.1, 0.0, 0.0]), [0, 0, 0, 1]))
    bodies = [MocapBody(1, "camera", "camera_link", traj), MocapBody(2, "gelsight", "gelsight_skin", traj)]
    cfg = MocapConfig(rate_hz=120.0, position_noise_m=0.0, orientation_noise_deg=0.0)
    stream = simulate_mocap(bodies, 0, 100_000_000, cfg, np.random.default_rng(0))
    packets = [pkt for _, pkt in mocap_packets(stream)]
    port = free_udp_port()
    relay = MocapRelayNode(MocapRelayParams(local_address="127.0.0.1", data_port=port, stamp_source="natnet",
                                            bodies=["1:camera", "2:gelsight"]))
    host = LocalHost([relay])
    sink = Collect()
    host.add_sink(sink)
    host.start()  # binds the socket
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
        for pkt in packets:
            tx.sendto(pkt, ("127.0.0.1", port))
    host.run(until_ns=10_000_000)
    host.close()
    gel = [p for t, _, _, p in sink.items if t == "/mocap/gelsight/pose"]
    lost = int((~stream.valid[1]).sum())
    assert len(gel) == len(packets) - lost and relay.counts["frames"] == len(packets)
    stamps = [p.stamp for p in gel]
    assert stamps == sorted(stamps)
    assert np.isclose(gel[-1].pose.position[0], stream.positions[1, -1, 0], atol=1e-6)


def test_body_list_is_validated() -> None:
    assert parse_bodies(["1:camera", "12:object"]) == {1: "camera", 12: "object"}
    with pytest.raises(ValidationError, match="'bodies'"):
        MocapRelayNode(MocapRelayParams(bodies=["camera"]))
    with pytest.raises(ValidationError, match="duplicate"):
        parse_bodies(["1:a", "1:b"])


def _gelsight_frame(timestamp_s: float, frame_number: int) -> bytes:
    body = NatNetRigidBody(2, (0.1, 0.2, 0.3), (0.0, 0.0, 0.0, 1.0))
    return encode_frame_of_data(NatNetFrame(frame_number, (body,), timestamp=timestamp_s))


BAD_TIMESTAMPS = (float("nan"), float("inf"), float("-inf"), 1e300, 3e9, -5.0)  # 3e9 s: past int32 seconds


def test_frames_with_unusable_natnet_timestamps_over_udp_are_dropped_and_counted() -> None:
    port = free_udp_port()
    relay = MocapRelayNode(MocapRelayParams(local_address="127.0.0.1", data_port=port, stamp_source="natnet"))
    host = LocalHost([relay])
    sink = Collect()
    host.add_sink(sink)
    host.start()
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
        for k, bad in enumerate(BAD_TIMESTAMPS):
            tx.sendto(_gelsight_frame(bad, 2 * k), ("127.0.0.1", port))
            tx.sendto(_gelsight_frame(1.0 + k, 2 * k + 1), ("127.0.0.1", port))
    stats = host.run(until_ns=20_000_000)
    host.close()
    stamps = [p.stamp for t, _, _, p in sink.items if t == "/mocap/gelsight/pose"]
    assert stamps == [(1 + k) * 10**9 for k in range(len(BAD_TIMESTAMPS))]
    assert relay.counts["bad_stamp"] == len(BAD_TIMESTAMPS) and relay.counts["frames"] == 2 * len(BAD_TIMESTAMPS)
    assert not stats.dropped  # refused by the relay itself, never an exception out of its timer


def test_natnet_stamp_limits_are_those_of_a_ros_time() -> None:
    assert natnet_stamp_ns(1356.1166666666666, 0) == 1_356_116_666_667
    assert natnet_stamp_ns(0.0, MAX_STAMP_NS) == MAX_STAMP_NS
    with pytest.raises(ValidationError, match="outside"):
        natnet_stamp_ns(0.0, MAX_STAMP_NS + 1)
    with pytest.raises(ValidationError, match="outside"):
        natnet_stamp_ns(1.0, -2 * 10**9)
    with pytest.raises(ValidationError, match="not a finite"):
        natnet_stamp_ns(float("nan"), 0)


def test_rclpy_relay_survives_a_nan_timestamp_over_udp(ros2_install: dict[str, str], tmp_path) -> None:
    from ros2_support import RosProcess

    port = free_udp_port()
    relay_cmd = ["ros2", "run", "tactile_field_ros", "mocap_relay", "--ros-args", "-p", "local_address:=127.0.0.1",
                 "-p", f"data_port:={port}", "-p", "stamp_source:=natnet"]
    echo_cmd = ["ros2", "topic", "echo", "--once", "--qos-reliability", "best_effort", "/mocap/gelsight/pose",
                "geometry_msgs/msg/PoseStamped"]
    with RosProcess(relay_cmd, ros2_install, log_path=tmp_path / "relay.log") as relay, \
            RosProcess(echo_cmd, ros2_install, log_path=tmp_path / "echo.log") as echo, \
            socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as tx:
        deadline = time.monotonic() + 90  # discovery on a loaded machine can take a while
        k = 0
        while time.monotonic() < deadline and echo.proc.poll() is None and relay.proc.poll() is None:
            tx.sendto(_gelsight_frame(float("nan"), 2 * k), ("127.0.0.1", port))
            tx.sendto(_gelsight_frame(7.0, 2 * k + 1), ("127.0.0.1", port))
            k += 1
            time.sleep(0.1)
        alive = relay.proc.poll() is None
        got = echo.wait(timeout_s=10)
        log = relay.stop()
    assert alive, f"mocap_relay died after a NaN timestamp:\n{log.output[-3000:]}"
    assert "frame_id: world" in got.output and "sec: 7" in got.output, got.output[-2000:]
    assert "NatNet timestamp nan s is not a finite number" in log.output


def test_mutated_motive_captures_never_raise_out_of_the_relay(external_dir) -> None:
    captures = [p.read_bytes() for p in sorted((external_dir / "natnet").rglob("*.bin"))]
    frames = [c for c in captures if c[:2] == b"\x07\x00"]
    relay = MocapRelayNode(MocapRelayParams(stamp_source="natnet", bodies=[f"{i}:body{i}" for i in range(1, 9)]))
    host = LocalHost([relay])
    rng = random.Random(7)
    n = 5000
    for _ in range(n):
        relay.handle_packet(mutate(rng.choice(frames), rng), receive_ns=0)  # any exception fails the test
    stats = host.run()
    host.close()
    c = relay.counts
    per_packet = c["short"] + c["undecodable"] + c["frames"] + sum(v for k, v in c.items() if k.startswith("message_"))
    assert per_packet == n and c["frames"] > 100 and c["undecodable"] > 1000
    assert not stats.dropped and stats.published["/tf"] > 0
