# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The registry: every core type encodes to CDR and decodes back to an equal core object."""

from __future__ import annotations

import numpy as np
import pytest
from core_equality import assert_same_core

from tactile_field_ros.geometry import Pose
from tactile_field_ros.types import (
    CameraIntrinsics,
    ImageFrame,
    PlannedPath,
    PoseSample,
    PressureMap,
    TactileCloud,
    VoxelGrid,
)
from tactile_field_ros_msg_adapters import registry, typestore

_RNG = np.random.default_rng(0)
_POSE = PoseSample(11, "world", "gelsight", Pose(np.array([0.1, 0.2, 0.3]), np.array([0, 0, np.sin(0.3), np.cos(0.3)])))
SAMPLES = {
    "image": ImageFrame(1, "camera_color_optical_frame", "rgb8", _RNG.integers(0, 255, (4, 5, 3), dtype=np.uint8)),
    "pressure": PressureMap(2, "gelsight_skin", _RNG.random((3, 4), dtype=np.float32)),
    "camera": CameraIntrinsics.from_fov(640, 480, 600.0, stamp=3),
    "pose": _POSE,
    "cloud": TactileCloud(4, "object", _RNG.normal(size=(9, 3)), _RNG.random(9)),
    "field": VoxelGrid.unit_cube(_RNG.random((3, 4, 5), dtype=np.float32), stamp=5),
    "path": PlannedPath.from_points(_RNG.normal(size=(4, 3)), stamp=6),
}


@pytest.mark.parametrize("key", sorted(SAMPLES))
def test_encode_decode_every_core_type(key):
    obj = SAMPLES[key]
    typename = registry.default_typename(type(obj))
    data = registry.encode(obj)
    assert data == typestore.serialize(registry.to_msg(obj), typename)
    options = {"child_frame_id": "gelsight"} if key == "pose" else {}
    assert_same_core(registry.decode(data, typename, type(obj), **options), obj)


def test_every_registered_pair_round_trips():
    by_type = {type(v): v for v in SAMPLES.values()}
    for conv in filter(lambda c: c.readable, registry.conversions()):
        obj = by_type[conv.core_type]
        data = registry.encode(obj, conv.typename)
        back = registry.decode(data, conv.typename, conv.core_type)
        back = back[0] if isinstance(back, list) else back
        if conv.typename == "geometry_msgs/msg/PoseStamped":
            assert back.child_frame_id == "body"  # PoseStamped does not carry it
        else:
            assert_same_core(back, obj)


def test_lists_of_poses_go_to_tf_and_legacy_names_work():
    msg = registry.to_msg([_POSE, _POSE])
    assert len(msg.transforms) == 2
    back = registry.decode(registry.encode([_POSE]), "tf2_msgs/TFMessage", PoseSample)
    assert [b.child_frame_id for b in back] == ["gelsight"]


def test_unregistered_pairs_are_refused_clearly():
    with pytest.raises(TypeError, match="does not carry ImageFrame"):
        registry.to_msg(SAMPLES["image"], "nav_msgs/msg/Path")
    with pytest.raises(TypeError, match="no ROS message is registered for str"):
        registry.to_msg("hello")
    with pytest.raises(TypeError, match="only a list of PoseSample"):
        registry.to_msg([SAMPLES["image"]])
