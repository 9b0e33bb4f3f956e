# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""PlannedPath <-> nav_msgs/Path, orientations along the path."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tactile_field_ros.types import PlannedPath, ValidationError
from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.convert.path import PATH_TYPE, path_from_msg, path_to_msg, tangent_orientations


def test_round_trip_keeps_points_stamps_and_frame():
    pts = np.random.default_rng(0).normal(size=(6, 3))
    path = PlannedPath(pts, np.array([0, 10, 10, 25, 30, 31], dtype=np.int64), "object")
    msg = path_to_msg(path)
    assert (msg.header.frame_id, msg.header.stamp.sec, msg.header.stamp.nanosec) == ("object", 0, 0)
    back = path_from_msg(ts.deserialize(ts.serialize(msg, PATH_TYPE), PATH_TYPE))
    np.testing.assert_array_equal(back.points, pts)
    np.testing.assert_array_equal(back.stamps, path.stamps)
    assert back.frame_id == "object"


def test_pose_x_axis_points_to_the_next_waypoint():
    pts = np.array([[0, 0, 0], [1, 0, 0], [1, 0, 0], [1, 2, 2], [0, 2, 2]], dtype=float)
    x_axes = Rotation.from_quat(tangent_orientations(pts)).apply([1.0, 0.0, 0.0])
    want = np.array([[1, 0, 0], [1, 0, 0], [0, 1, 1], [-1, 0, 0], [-1, 0, 0]], dtype=float)
    want /= np.linalg.norm(want, axis=1, keepdims=True)
    np.testing.assert_allclose(x_axes, want, atol=1e-12)
    # Zero roll: the y axis stays horizontal.
    y_axes = Rotation.from_quat(tangent_orientations(pts)).apply([0.0, 1.0, 0.0])
    np.testing.assert_allclose(y_axes[:, 2], 0.0, atol=1e-12)
    np.testing.assert_array_equal(tangent_orientations(np.zeros((3, 3))), np.tile([0, 0, 0, 1.0], (3, 1)))
    np.testing.assert_array_equal(tangent_orientations(np.zeros((1, 3))), [[0, 0, 0, 1.0]])


def test_pose_in_another_frame_is_refused():
    msg = path_to_msg(PlannedPath.from_points(np.zeros((2, 3)), frame_id="object"))
    msg.poses[1].header.frame_id = "world"
    with pytest.raises(ValidationError, match=r"Path.poses\[1\].header.frame_id"):
        path_from_msg(msg)
    msg.poses = []
    with pytest.raises(ValidationError, match="at least one waypoint"):
        path_from_msg(msg)
