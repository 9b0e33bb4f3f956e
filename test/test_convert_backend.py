# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The backend helper: defaults for rosbags classes, array forms for both backends, array reading."""

from __future__ import annotations

import array

import numpy as np
import pytest

from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.convert import _backend
from tactile_field_ros_msg_adapters.convert.stamps import header_msg

#: Whether make() builds rclpy messages here (a sourced ROS 2) or rosbags dataclasses.
RCLPY = ts.rclpy_available()


def _rosbags_make(typename: str, **values):
    """make() with the rosbags backend, whichever backend this environment uses."""
    return _backend._build(ts.TYPESTORE.types[typename], typename, values)


def _assert_sequence_form(value, dtype: type, typecode: str, rclpy: bool) -> None:
    """A numeric sequence is array.array under rclpy and a numpy array under rosbags."""
    if rclpy:
        assert isinstance(value, array.array) and value.typecode == typecode
    else:
        assert isinstance(value, np.ndarray) and value.dtype == dtype


@pytest.mark.parametrize("backend", ["rosbags", "in use"])
def test_make_fills_rosidl_default_values_and_serialises(backend):
    build = _rosbags_make if backend == "rosbags" else _backend.make
    rclpy = RCLPY and backend == "in use"
    marker = build("visualization_msgs/msg/Marker", ns="a")
    # Quaternion declares w = 1 in its .msg: rclpy fills it, the rosbags backend must too.
    got = (marker.ns, marker.id, marker.header.frame_id, marker.pose.orientation.w, marker.text)
    assert got == ("a", 0, "", 1.0, "")
    assert marker.points == [] and len(marker.texture.data) == 0
    _assert_sequence_form(marker.texture.data, np.uint8, "B", rclpy)
    back = ts.deserialize(ts.serialize(marker, "visualization_msgs/msg/Marker"), "visualization_msgs/msg/Marker")
    assert (back.ns, back.pose.orientation.w) == ("a", 1.0)
    assert build("sensor_msgs/msg/NavSatStatus").status == -2  # STATUS_UNKNOWN, the other declared default
    info = build("sensor_msgs/msg/CameraInfo")
    assert isinstance(info.k, np.ndarray) and info.k.shape == (9,)  # fixed-size: numpy in both backends
    assert len(info.d) == 0
    _assert_sequence_form(info.d, np.float64, "d", rclpy)


@pytest.mark.parametrize("backend", ["rosbags", "in use"])
def test_make_converts_array_likes_and_refuses_unknown_fields(backend):
    build = _rosbags_make if backend == "rosbags" else _backend.make
    img = build("sensor_msgs/msg/Image", data=[1, 2, 3])
    _assert_sequence_form(img.data, np.uint8, "B", RCLPY and backend == "in use")
    assert _backend.as_numpy(img.data, np.uint8).tolist() == [1, 2, 3]
    with pytest.raises(TypeError, match="no field"):
        build("sensor_msgs/msg/Image", pixels=[1])


def test_make_of_a_custom_type_nests_standard_messages_of_either_backend():
    # A registered custom type has no rosidl package, so it keeps the rosbags class even under rclpy,
    # while its Header comes from header_msg() in the backend in use (rclpy there).
    name = ts.register_definition("tf_test_pkg/msg/StampedCount",
                                  "std_msgs/Header header\nint32 count\n")
    msg = _backend.make(name, header=header_msg(5_000_000_007, "object"), count=3)
    back = ts.deserialize(ts.serialize(msg, name), name)
    assert (back.header.stamp.sec, back.header.stamp.nanosec, back.header.frame_id, back.count) == (5, 7, "object", 3)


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


def test_byte_buffer_is_the_message_form_and_converters_pack_into_it():
    buf, view = _backend.byte_buffer("sensor_msgs/msg/PointCloud2", 8)
    view[:] = np.arange(8, dtype=np.uint8)
    _assert_sequence_form(buf, np.uint8, "B", RCLPY)
    assert list(buf) == list(range(8))  # the view writes into the value the message keeps
    msg = _backend.make("sensor_msgs/msg/PointCloud2", data=buf)
    assert np.shares_memory(_backend.as_numpy(msg.data, np.uint8), view)  # kept, not copied
    from tactile_field_ros.types import VoxelGrid
    from tactile_field_ros_msg_adapters.convert.field import field_to_msg

    field = field_to_msg(VoxelGrid.unit_cube(np.ones((2, 3, 4), np.float32), stamp=1))
    _assert_sequence_form(field.data, np.uint8, "B", RCLPY)
    assert len(field.data) == 2 * 3 * 4 * 16
