# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Every adapter with real rclpy message classes: rclpy's own CDR equals the typestore's, both ways.

For each registered conversion: ``to_msg`` builds an rclpy message, rclpy serialises it, the bytes
equal what the typestore writes for the same message, rclpy deserialises them and ``from_msg`` gives
back an equal core object (and so does the typestore's decoding of rclpy's bytes). Also: every
typestore type an installed rosidl package provides has the same default message in both backends.
Runs under a sourced ROS 2 (``scripts/ros2_env.sh``); skips with the reason elsewhere.
"""

from __future__ import annotations

import numpy as np
import pytest

rclpy_serialization = pytest.importorskip(
    "rclpy.serialization", reason="rclpy not importable: source a ROS 2 Jazzy (scripts/ros2_env.sh) to run these"
)

from core_equality import assert_same_core  # noqa: E402

from tactile_field_ros.geometry import Pose  # noqa: E402
from tactile_field_ros.types import (  # noqa: E402
    CameraIntrinsics,
    ImageFrame,
    PlannedPath,
    PoseSample,
    PressureMap,
    TactileCloud,
    VoxelGrid,
)
from tactile_field_ros_msg_adapters import registry  # noqa: E402
from tactile_field_ros_msg_adapters import typestore as ts  # noqa: E402
from tactile_field_ros_msg_adapters.convert import _backend, markers  # noqa: E402

_RNG = np.random.default_rng(7)
_POSE = PoseSample(1_767_225_600_123_456_789, "world", "gelsight",
                   Pose(np.array([0.1, -0.2, 0.3]), np.array([0.0, np.sin(0.4), 0.0, np.cos(0.4)])))
#: One core object per core type, with awkward values: odd sizes, NaN-free randoms, a big stamp.
SAMPLES = {
    ImageFrame: ImageFrame(3, "camera_color_optical_frame", "rgb8",
                           _RNG.integers(0, 255, (5, 7, 3), dtype=np.uint8)),
    PressureMap: PressureMap(4, "gelsight_skin", _RNG.random((6, 5), dtype=np.float32)),
    CameraIntrinsics: CameraIntrinsics.from_fov(640, 480, 600.0, stamp=5),
    PoseSample: _POSE,
    TactileCloud: TactileCloud(6, "object", _RNG.normal(size=(11, 3)).astype(np.float32),
                               _RNG.random(11).astype(np.float32)),
    VoxelGrid: VoxelGrid.unit_cube(_RNG.random((3, 4, 5), dtype=np.float32), stamp=7),
    PlannedPath: PlannedPath.from_points(_RNG.normal(size=(5, 3)), stamp=8),
}
#: from_msg options: PoseStamped does not carry the child frame.
_OPTIONS = {"geometry_msgs/msg/PoseStamped": {"child_frame_id": "gelsight"}}


def _rclpy_cls(typename: str) -> type:
    cls = ts.rosidl_class(typename)
    assert cls is not None, f"{typename}: no rosidl class in the sourced ROS 2"
    return cls


READABLE = [c for c in registry.conversions() if c.readable]  # markers are drawn one way: tested below


@pytest.mark.parametrize("conv", READABLE, ids=lambda c: f"{c.core_type.__name__}-{c.typename}")
def test_every_adapter_round_trips_through_rclpy_cdr(conv):
    obj = SAMPLES[conv.core_type]
    if conv.typename == "tf2_msgs/msg/TFMessage":
        obj = [obj, PoseSample(obj.stamp + 1, "world", "camera", Pose.identity())]
    msg = conv.to_msg(obj)
    cls = _rclpy_cls(conv.typename)
    assert type(msg) is cls, f"to_msg built {type(msg)}, not rclpy's {cls}"
    data = rclpy_serialization.serialize_message(msg)
    assert data == ts.serialize(msg, conv.typename), "rclpy's CDR differs from the typestore's"
    options = _OPTIONS.get(conv.typename, {})
    assert_same_core(conv.from_msg(rclpy_serialization.deserialize_message(data, cls), **options), obj)
    assert_same_core(conv.from_msg(ts.deserialize(data, conv.typename), **options), obj)
    # And the other way: the typestore's rosbags message, serialised by the typestore, read by rclpy.
    store_msg = ts.deserialize(ts.serialize(msg, conv.typename), conv.typename)
    assert rclpy_serialization.serialize_message(
        rclpy_serialization.deserialize_message(ts.serialize(store_msg, conv.typename), cls)) == data


def test_superlevel_markers_serialise_identically_with_rclpy():
    grid = SAMPLES[VoxelGrid]
    msg = markers.superlevel_markers(grid, 0.5)
    cls = _rclpy_cls(markers.MARKER_ARRAY_TYPE)
    assert type(msg) is cls
    data = rclpy_serialization.serialize_message(msg)
    assert data == ts.serialize(msg, markers.MARKER_ARRAY_TYPE)
    back = ts.deserialize(data, markers.MARKER_ARRAY_TYPE)
    cubes = back.markers[1]
    assert len(cubes.points) == int((grid.values > 0.5).sum()) and cubes.pose.orientation.w == 1.0


def _rosidl_types() -> list[str]:
    return sorted(name for name in ts.TYPESTORE.types if "/msg/" in name and ts.rosidl_class(name) is not None)


def test_default_messages_are_the_same_in_both_backends():
    names = _rosidl_types()
    assert len(names) > 100, f"only {len(names)} typestore types have a rosidl class; is ROS 2 sourced?"
    differ = []
    for name in names:
        rclpy_bytes = rclpy_serialization.serialize_message(ts.rosidl_class(name)())
        store_msg = _backend._build(ts.TYPESTORE.types[name], name, {})
        if ts.serialize(store_msg, name) != rclpy_bytes:
            differ.append(name)
    assert not differ, f"default messages differ between rclpy and the rosbags backend: {differ}"
