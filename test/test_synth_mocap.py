# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Mocap simulator (rate, clock, noise, dropouts) and the NatNet 3 FrameOfData codec."""

from __future__ import annotations

import json
import socket

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tactile_field_ros.geometry import Pose
from tactile_field_ros.synth.mocap_sim import MocapBody, MocapConfig, simulate_mocap
from tactile_field_ros.synth.natnet import (
    NatNetFrame,
    NatNetLabeledMarker,
    NatNetRigidBody,
    decode_frame_of_data,
    encode_frame_of_data,
    mocap_packets,
)
from tactile_field_ros.synth.trajectory import Trajectory

T0 = 1_767_225_600 * 10**9


def _still_body(position=(0.1, 0.2, 0.3)) -> MocapBody:
    traj = Trajectory()
    traj.add(T0, Pose(np.asarray(position), Rotation.from_euler("z", 0.4).as_quat()))
    return MocapBody(1, "camera", "camera_color_optical_frame", traj)


def test_rate_clock_offset_latency_and_noise():
    cfg = MocapConfig(dropout_rate=0.0)
    stream = simulate_mocap([_still_body()], T0, T0 + 10**10, cfg, np.random.default_rng(0))
    assert stream.frame_numbers.size == 1201  # 10 s at 120 Hz, both ends included
    periods = np.diff(stream.true_ns)
    assert np.all(np.abs(periods - 1e9 / 120) <= 1)
    np.testing.assert_array_equal(stream.stamp_ns - stream.true_ns, cfg.clock_offset_ns)
    lag = stream.arrival_ns - stream.true_ns
    assert np.all(np.abs(lag - cfg.latency_ns) <= cfg.latency_jitter_ns)
    assert np.all(np.diff(stream.arrival_ns) >= 0)
    err = stream.positions[0] - np.array([0.1, 0.2, 0.3])
    assert np.std(err) == pytest.approx(cfg.position_noise_m, rel=0.1)
    truth = Rotation.from_euler("z", 0.4)
    ang = np.degrees((truth.inv() * Rotation.from_quat(stream.orientations[0])).magnitude())
    # the magnitude of a 3-D Gaussian rotation vector has mean sigma * sqrt(8 / pi)
    assert ang.mean() == pytest.approx(cfg.orientation_noise_deg * np.sqrt(8 / np.pi), rel=0.1)
    assert stream.valid.all()


def test_dropouts_are_flagged_and_hold_the_last_pose():
    cfg = MocapConfig(dropout_rate=0.02, dropout_mean_frames=5)
    stream = simulate_mocap([_still_body()], T0, T0 + 10**10, cfg, np.random.default_rng(1))
    lost = ~stream.valid[0]
    assert 0.03 < lost.mean() < 0.3
    i = np.flatnonzero(lost)
    np.testing.assert_array_equal(stream.positions[0, i], stream.positions[0, i - 1])


def test_trajectory_interpolates_and_holds():
    traj = Trajectory()
    traj.add(0, Pose(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0])))
    traj.add(100, Pose(np.array([1.0, 0.0, 0.0]), Rotation.from_euler("z", 1.0).as_quat()))
    pos, quat = traj.sample(np.array([-5, 25, 100, 200]))
    np.testing.assert_allclose(pos[:, 0], [0.0, 0.25, 1.0, 1.0])
    np.testing.assert_allclose(Rotation.from_quat(quat[1]).as_euler("xyz")[2], 0.25)
    with pytest.raises(ValueError, match="before the last keyframe"):
        traj.add(50, Pose.identity())


def _expected_v3(external_dir):
    data = json.loads((external_dir / "natnet" / "expected.json").read_text())
    return data["python_natnet"]["files"]["mocapframe_packet_v3.bin"]["expected"]


def test_encoder_reserializes_the_motive_capture_byte_exactly(external_dir):
    raw = (external_dir / "natnet" / "python_natnet" / "mocapframe_packet_v3.bin").read_bytes()
    exp = _expected_v3(external_dir)
    markers = tuple(NatNetLabeledMarker(m["model_id"], m["marker_id"], tuple(m["position"]), m["size"], m["params"],
                                        m["residual"]) for m in exp["labelled_markers"])
    rb = exp["rigid_bodies"][0]
    frame = NatNetFrame(
        exp["frame_number"],
        (NatNetRigidBody(rb["id"], tuple(rb["position"]), tuple(rb["orientation_xyzw"]), rb["mean_error"],
                         rb["params"]),),
        other_markers=tuple(m.position for m in markers[: exp["unlabelled_other_markers"]]),
        labeled_markers=markers, timecode=exp["timecode"], timecode_sub=exp["timecode_subframe"],
        timestamp=exp["timestamp"], stamp_camera_mid_exposure=exp["camera_mid_exposure_timestamp"],
        stamp_data_received=exp["camera_data_received_timestamp"], stamp_transmit=exp["transmit_timestamp"],
        params=exp["frame_params"])
    assert encode_frame_of_data(frame) == raw


def test_decoder_reads_the_motive_capture(external_dir):
    raw = (external_dir / "natnet" / "python_natnet" / "mocapframe_packet_v3.bin").read_bytes()
    exp = _expected_v3(external_dir)
    frame = decode_frame_of_data(raw)
    assert frame.frame_number == exp["frame_number"]
    (rb,) = frame.rigid_bodies
    assert rb.body_id == 2 and rb.tracking_valid
    np.testing.assert_allclose(rb.position, exp["rigid_bodies"][0]["position"], rtol=0, atol=0)
    np.testing.assert_allclose(rb.orientation, exp["rigid_bodies"][0]["orientation_xyzw"], rtol=0, atol=0)
    assert [(m.model_id, m.marker_id) for m in frame.labeled_markers] == [
        (m["model_id"], m["marker_id"]) for m in exp["labelled_markers"]]
    assert frame.timestamp == exp["timestamp"] and frame.stamp_transmit == exp["transmit_timestamp"]
    assert not frame.is_recording and not frame.tracked_models_changed
    with pytest.raises(ValueError, match="payload"):
        decode_frame_of_data(raw[:-1])
    with pytest.raises(ValueError, match="message id"):
        decode_frame_of_data(b"\x01\x00\x00\x00")


def test_simulated_frames_round_trip_over_a_real_udp_socket():
    traj = Trajectory()
    traj.add(T0, Pose(np.array([0.5, 0.0, 0.2]), np.array([0.0, 0.0, 0.0, 1.0])))
    traj.add(T0 + 10**9, Pose(np.array([0.6, 0.1, 0.2]), Rotation.from_euler("x", 0.3).as_quat()))
    bodies = [MocapBody(1, "camera", "camera_color_optical_frame", traj),
              MocapBody(2, "gelsight", "gelsight_skin", traj)]
    stream = simulate_mocap(bodies, T0, T0 + 10**8, MocapConfig(dropout_rate=0.1), np.random.default_rng(2))
    packets = list(mocap_packets(stream))
    assert len(packets) == stream.frame_numbers.size
    rx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    tx = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    try:
        rx.bind(("127.0.0.1", 0))
        rx.settimeout(2.0)
        for _, packet in packets[:5]:
            tx.sendto(packet, rx.getsockname())
        got = [decode_frame_of_data(rx.recv(65536)) for _ in range(5)]
    finally:
        rx.close()
        tx.close()
    for k, frame in enumerate(got):
        assert frame.frame_number == stream.frame_numbers[k]
        assert frame.timestamp == pytest.approx(stream.stamp_ns[k] / 1e9)
        for b, rb in enumerate(frame.rigid_bodies):
            assert rb.body_id == bodies[b].body_id
            np.testing.assert_allclose(rb.position, stream.positions[b, k], atol=1e-7)
            np.testing.assert_allclose(rb.orientation, stream.orientations[b, k], atol=1e-7)
            assert rb.tracking_valid == stream.valid[b, k]
