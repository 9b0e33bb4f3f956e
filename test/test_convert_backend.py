# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The backend helper: defaults for rosbags classes, array forms for both backends, array reading."""

from __future__ import annotations

import array

import numpy as np
import pytest

from msg_adapters import typestore as ts
from msg_adapters.convert import _backend


def test_make_fills_rosidl_zero_values_and_serialises():
    marker = _backend.make("visualization_msgs/msg/Marker", ns="a")
    assert (marker.ns, marker.id, marker.header.frame_id, marker.pose.orientation.w, marker.text) == ("a", 0, "", 0, "")
    assert marker.points == [] and marker.texture.data.dtype == np.uint8
    back = ts.deserialize(ts.serialize(marker, "visualization_msgs/msg/Marker"), "visualization_msgs/msg/Marker")
    assert back.ns == "a"
    info = _backend.make("sensor_msgs/msg/CameraInfo")
    assert info.k.shape == (9,) and info.d.shape == (0,)


def test_make_converts_array_likes_and_refuses_unknown_fields():
    img = _backend.make("sensor_msgs/msg/Image", data=[1, 2, 3])
    assert img.data.dtype == np.uint8 and img.data.tolist() == [1, 2, 3]
    with pytest.raises(TypeError, match="no field"):
        _backend.make("sensor_msgs/msg/Image", pixels=[1])


def test_rclpy_forms_of_numeric_arrays():
    # What rclpy's generated setters accept: array.array for sequences, numpy for fixed arrays.
    seq = _backend._numeric([1.5, 2.5], "float64", _backend._SEQUENCE, rosbags=False)
    assert isinstance(seq, array.array) and seq.typecode == "d" and seq.tolist() == [1.5, 2.5]
    fixed = _backend._numeric(range(9), "float64", _backend._ARRAY, rosbags=False)
    assert isinstance(fixed, np.ndarray) and fixed.dtype == np.float64


def test_as_numpy_reads_every_backend_form():
    for value in (np.arange(4, dtype=np.uint8), array.array("B", [0, 1, 2, 3]), bytes([0, 1, 2, 3]), [0, 1, 2, 3]):
        np.testing.assert_array_equal(_backend.as_numpy(value, np.uint8), [0, 1, 2, 3])
    np.testing.assert_array_equal(_backend.as_numpy(array.array("f", [0.5]), np.float64), [0.5])
