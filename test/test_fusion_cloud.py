# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Skin grid geometry and frames -> object-frame tactile cloud (eq. 4)."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tactile_field_ros.fusion import PoseBuffer, skin_grid_points, tactile_cloud_from_frames
from tactile_field_ros.geometry import Pose
from tactile_field_ros.types import PoseSample, PressureMap, ValidationError


def test_skin_grid_spans_the_sensing_area_in_row_major_order():
    g = skin_grid_points()
    assert g.shape == (768, 3) and np.all(g[:, 2] == 0)
    np.testing.assert_allclose(g[:, 0].max() - g[:, 0].min(), 0.0186 * 31 / 32)
    np.testing.assert_allclose(g[:, 1].max() - g[:, 1].min(), 0.0143 * 23 / 24)
    np.testing.assert_allclose(g.mean(axis=0), 0, atol=1e-15)
    assert g[1, 0] > g[0, 0] and g[1, 1] == g[0, 1]  # next column first, as values.ravel()
    small = skin_grid_points(2, 3, 0.3, 0.2)
    np.testing.assert_allclose(small[:, :2], [[-0.1, -0.05], [0, -0.05], [0.1, -0.05],
                                              [-0.1, 0.05], [0, 0.05], [0.1, 0.05]])
    with pytest.raises(ValidationError, match="rows"):
        skin_grid_points(0, 3)


def test_cloud_goes_through_sensor_pose_calibration_and_object_pose():
    skin = skin_grid_points(2, 2, 0.02, 0.02)
    values = np.array([[0.1, 0.2], [0.3, 0.4]], np.float32)
    frames = [PressureMap(100, "gelsight_skin", values), PressureMap(200, "gelsight_skin", values * 2)]
    rot = Rotation.from_euler("x", 90, degrees=True)
    world_from_body = [Pose(np.array([1.0, 0.0, 0.0]), rot.as_quat()), None]  # second frame: no pose
    body_from_skin = Pose(np.array([0.0, 0.0, 0.05]), np.array([0, 0, 0, 1.0]))
    world_from_object = Pose(np.array([0.0, 2.0, 0.0]), np.array([0, 0, 0, 1.0]))
    cloud = tactile_cloud_from_frames(frames, world_from_body, skin=skin, body_from_skin=body_from_skin,
                                      world_from_object=world_from_object)
    expected = rot.apply(skin + [0, 0, 0.05]) + [1.0, 0.0, 0.0] - [0.0, 2.0, 0.0]
    np.testing.assert_allclose(cloud.points, expected, atol=1e-6)
    np.testing.assert_array_equal(cloud.pressures, values.ravel())
    assert cloud.frame_id == "object" and cloud.stamp == 200


def test_cloud_from_a_pose_buffer_and_pressure_threshold():
    buf = PoseBuffer(max_gap_ns=10**9)
    buf.insert(PoseSample(0, "world", "gelsight", Pose(np.zeros(3), np.array([0, 0, 0, 1.0]))))
    buf.insert(PoseSample(10**9, "world", "gelsight", Pose(np.array([0, 0, 1.0]), np.array([0, 0, 0, 1.0]))))
    values = np.zeros((24, 32), np.float32)
    values[3, 4] = 0.7
    frames = [PressureMap(5 * 10**8, "gelsight_skin", values), PressureMap(2 * 10**9, "gelsight_skin", values)]
    cloud = tactile_cloud_from_frames(frames, buf, min_pressure=0.0)
    assert len(cloud) == 1  # second frame is after the buffer: refused; zeros dropped
    np.testing.assert_allclose(cloud.points[0], skin_grid_points()[3 * 32 + 4] + [0, 0, 0.5], atol=1e-6)
    assert len(tactile_cloud_from_frames(frames, buf)) == 768


def test_mismatched_inputs_are_refused():
    frames = [PressureMap(0, "gelsight_skin", np.zeros((24, 32), np.float32))]
    with pytest.raises(ValidationError, match="sensor_poses"):
        tactile_cloud_from_frames(frames, [])
    with pytest.raises(ValidationError, match="skin grid"):
        tactile_cloud_from_frames(frames, [Pose.identity()], skin=skin_grid_points(2, 2))
