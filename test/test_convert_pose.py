# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""PoseSample <-> PoseStamped / TransformStamped / TFMessage through CDR."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tactile_field_ros.geometry import Pose
from tactile_field_ros.types import PoseSample, ValidationError
from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.convert import pose as conv
from tactile_field_ros_msg_adapters.convert._backend import make


def _sample(seed: int, child: str = "gelsight") -> PoseSample:
    rng = np.random.default_rng(seed)
    q = Rotation.random(random_state=seed).as_quat()
    return PoseSample(1_000_000_007 + seed, "world", child, Pose(rng.normal(size=3), q))


def _cdr(msg, typename):
    return ts.deserialize(ts.serialize(msg, typename), typename)


def test_pose_stamped_round_trip():
    s = _sample(1)
    msg = _cdr(conv.pose_stamped_to_msg(s), conv.POSE_STAMPED_TYPE)
    back = conv.pose_stamped_from_msg(msg, child_frame_id="gelsight")
    assert (back.stamp, back.frame_id, back.child_frame_id, back.tracking_valid) == (s.stamp, "world", "gelsight", True)
    np.testing.assert_array_equal(back.pose.position, s.pose.position)
    np.testing.assert_allclose(back.pose.orientation, s.pose.orientation, atol=1e-15)
    default = conv.pose_stamped_from_msg(conv.pose_stamped_to_msg(s))
    assert default.child_frame_id == conv.DEFAULT_CHILD_FRAME


def test_transform_stamped_and_tf_message_round_trip():
    samples = [_sample(i, child=f"body{i}") for i in range(3)]
    one = conv.transform_stamped_from_msg(_cdr(conv.transform_stamped_to_msg(samples[0]), conv.TRANSFORM_STAMPED_TYPE))
    assert (one.frame_id, one.child_frame_id) == ("world", "body0")
    back = conv.tf_message_from_msg(_cdr(conv.tf_message_to_msg(samples), conv.TF_MESSAGE_TYPE))
    assert [b.child_frame_id for b in back] == ["body0", "body1", "body2"]
    for b, s in zip(back, samples):
        assert b.stamp == s.stamp
        assert b.pose.approx_equal(s.pose, atol=1e-12)
    assert len(conv.tf_message_to_msg(samples[0]).transforms) == 1


def test_invalid_tracking_is_refused_not_published():
    s = _sample(2)
    bad = PoseSample(s.stamp, s.frame_id, s.child_frame_id, s.pose, tracking_valid=False)
    for fn in (conv.pose_stamped_to_msg, conv.transform_stamped_to_msg, conv.tf_message_to_msg):
        with pytest.raises(ValidationError, match="tracking_valid"):
            fn(bad)


def test_non_unit_quaternion_names_the_message_field():
    msg = conv.pose_stamped_to_msg(_sample(3))
    msg.pose.orientation = make("geometry_msgs/msg/Quaternion", x=0.0, y=0.0, z=0.0, w=0.0)
    with pytest.raises(ValidationError, match="PoseStamped.pose"):
        conv.pose_stamped_from_msg(msg)


def test_negative_rosbag_quaternion_sign_is_kept():
    # evo's Nav2 recording has w < 0 quaternions; q and -q are the same rotation and must both read.
    s = PoseSample(5, "odom", "base_link",
                   Pose(np.zeros(3), np.array([-0.0, 0.0, 0.08457359616958599, -0.9964172353140746])))
    back = conv.transform_stamped_from_msg(conv.transform_stamped_to_msg(s))
    assert back.pose.orientation[3] < 0
