# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""CameraIntrinsics <-> CameraInfo through CDR."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.types import CameraIntrinsics, ValidationError
from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.convert._backend import make
from tactile_field_ros_msg_adapters.convert.camera_info import (
    CAMERA_INFO_TYPE,
    camera_info_from_msg,
    camera_info_to_msg,
)
from tactile_field_ros_msg_adapters.convert.stamps import header_msg


def test_round_trip_keeps_k_d_model_and_size_and_derives_r_p():
    k = np.array([[615.2, 0.0, 320.5], [0.0, 614.9, 240.25], [0.0, 0.0, 1.0]])
    d = np.array([0.1, -0.25, 0.001, 0.002, 0.05])
    cam = CameraIntrinsics(99, "camera_color_optical_frame", 640, 480, k, "plumb_bob", d)
    msg = camera_info_to_msg(cam)
    np.testing.assert_array_equal(np.asarray(msg.r).reshape(3, 3), np.eye(3))
    np.testing.assert_array_equal(np.asarray(msg.p).reshape(3, 4), np.hstack([k, np.zeros((3, 1))]))
    back = camera_info_from_msg(ts.deserialize(ts.serialize(msg, CAMERA_INFO_TYPE), CAMERA_INFO_TYPE))
    assert (back.stamp, back.frame_id, back.width, back.height, back.distortion_model) == (
        99, "camera_color_optical_frame", 640, 480, "plumb_bob")
    np.testing.assert_array_equal(back.k, k)
    np.testing.assert_array_equal(back.d, d)


def test_equidistant_model_with_four_coefficients():
    cam = CameraIntrinsics.from_fov(320, 240, 200.0)
    cam = CameraIntrinsics(1, cam.frame_id, 320, 240, cam.k, "equidistant", np.array([0.1, 0.2, 0.3, 0.4]))
    back = camera_info_from_msg(ts.deserialize(ts.serialize(camera_info_to_msg(cam), CAMERA_INFO_TYPE),
                                               CAMERA_INFO_TYPE))
    assert back.distortion_model == "equidistant"
    np.testing.assert_array_equal(back.d, [0.1, 0.2, 0.3, 0.4])


def test_uncalibrated_camera_info_is_refused():
    msg = make(CAMERA_INFO_TYPE, header=header_msg(0, "cam"), width=640, height=480)
    with pytest.raises(ValidationError, match="CameraInfo.k: all zero"):
        camera_info_from_msg(msg)
