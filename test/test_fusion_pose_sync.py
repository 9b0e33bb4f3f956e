# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""PoseBuffer: interpolation at sensor stamps, gap / tracking-lost / outside rejection, clock offset."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tactile_field_ros.fusion import PoseBuffer, PoseBufferParams
from tactile_field_ros.geometry import Pose
from tactile_field_ros.types import PoseSample, ValidationError

MS = 1_000_000


def sample(t_ms, x, yaw_deg, valid=True):
    q = Rotation.from_euler("z", yaw_deg, degrees=True).as_quat()
    return PoseSample(int(t_ms * MS), "world", "gelsight", Pose(np.array([x, 0.0, 0.0]), q), valid)


def test_interpolates_position_linearly_and_rotation_by_slerp():
    buf = PoseBuffer(max_gap_ns=20 * MS)
    buf.insert(sample(10, 0.0, 0.0))
    buf.insert(sample(20, 1.0, 90.0))
    pose = buf.at(int(12.5 * MS))
    np.testing.assert_allclose(pose.position, [0.25, 0.0, 0.0], atol=1e-12)
    assert Rotation.from_quat(pose.orientation).as_euler("xyz", degrees=True)[2] == pytest.approx(22.5)
    assert buf.at(20 * MS).approx_equal(sample(20, 1.0, 90.0).pose)  # exact stamp


def test_out_of_order_inserts_are_sorted():
    buf = PoseBuffer()
    for t in (30, 10, 20):
        buf.insert(sample(t, t / 10.0, 0.0))
    np.testing.assert_allclose(buf.at(15 * MS).position, [1.5, 0, 0])


def test_rejects_gaps_lost_tracking_and_stamps_outside():
    buf = PoseBuffer(max_gap_ns=15 * MS)
    buf.insert(sample(0, 0.0, 0.0))
    buf.insert(sample(10, 1.0, 0.0))
    buf.insert(sample(40, 2.0, 0.0))  # 30 ms dropout before this one
    buf.insert(sample(50, 3.0, 0.0, valid=False))
    buf.insert(sample(60, 4.0, 0.0))
    assert buf.at(5 * MS) is not None
    assert buf.at(25 * MS) is None  # across the dropout
    assert buf.at(45 * MS) is None  # next to a lost-tracking sample
    assert buf.at(50 * MS) is None  # at it
    assert buf.at(70 * MS) is None  # no extrapolation
    assert buf.rejected == {"outside": 1, "gap": 1, "tracking_lost": 2}


def test_clock_offset_shifts_queries_onto_the_mocap_clock():
    buf = PoseBuffer(clock_offset_ns=5 * MS)
    buf.insert(sample(10, 0.0, 0.0))
    buf.insert(sample(20, 1.0, 0.0))
    np.testing.assert_allclose(buf.at(10 * MS).position, [0.5, 0, 0])


def test_length_is_bounded_dropping_the_oldest():
    buf = PoseBuffer(max_length=3)
    for t in range(5):
        buf.insert(sample(t, float(t), 0.0))
    assert len(buf) == 3
    assert buf.at(int(0.5 * MS)) is None and buf.at(int(3.5 * MS)) is not None


def test_bad_parameters_and_samples_are_refused():
    with pytest.raises(ValidationError, match="max_gap_ns"):
        PoseBufferParams(max_gap_ns=0)
    with pytest.raises(ValidationError, match="max_length"):
        PoseBufferParams(max_length=1)
    with pytest.raises(ValidationError, match="sample"):
        PoseBuffer().insert("not a pose")
    with pytest.raises(ValidationError, match="stamp"):
        PoseBuffer().at(1.5)


def test_oldest_and_newest_stamps_bound_the_window_on_the_sensor_clock():
    buf = PoseBuffer(clock_offset_ns=5 * MS, max_length=3)
    assert buf.oldest_stamp() is None and buf.newest_stamp() is None
    for t in (40, 10, 20, 30):
        buf.insert(sample(t, 0.0, 0.0))
    assert (buf.oldest_stamp(), buf.newest_stamp()) == (15 * MS, 35 * MS)


def test_a_lone_sample_far_ahead_is_dropped_when_the_stream_goes_on():
    buf = PoseBuffer(max_jump_ns=1000 * MS)
    for t in range(0, 101, 10):
        buf.insert(sample(t, t / 100.0, 0.0))
    buf.insert(sample(10_000, 99.0, 0.0))  # a corrupted stamp, 10 s ahead
    assert buf.newest_stamp() == 100 * MS  # held, not believed yet
    for t in range(110, 201, 10):
        buf.insert(sample(t, t / 100.0, 0.0))
    assert buf.newest_stamp() == 200 * MS and buf.outliers == 1 and len(buf) == 21
    np.testing.assert_allclose(buf.at(155 * MS).position, [1.55, 0, 0])


def test_a_jump_that_the_next_sample_confirms_is_kept():
    buf = PoseBuffer(max_jump_ns=1000 * MS)
    for t in (0, 10, 20):
        buf.insert(sample(t, 0.0, 0.0))
    buf.insert(sample(5000, 1.0, 0.0))  # tracking resumed after 5 s
    buf.insert(sample(5010, 2.0, 0.0))
    assert buf.newest_stamp() == 5010 * MS and buf.outliers == 0 and len(buf) == 5
    np.testing.assert_allclose(buf.at(5005 * MS).position, [1.5, 0, 0])


def test_without_max_jump_every_sample_is_believed():
    buf = PoseBuffer()
    buf.insert(sample(0, 0.0, 0.0))
    buf.insert(sample(10_000, 1.0, 0.0))
    assert buf.newest_stamp() == 10_000 * MS and buf.outliers == 0
    with pytest.raises(ValidationError, match="max_jump_ns"):
        PoseBufferParams(max_jump_ns=-1)
