# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Third-party CDR vectors in shared/external/cdr: decoding against expected.json, and writer checks.

The writer checks build messages from values and compare their CDR with the upstream bytes.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from tactile_field_ros.types import PoseSample
from tactile_field_ros_msg_adapters import registry, typestore
from tactile_field_ros_msg_adapters.convert._backend import make
from tactile_field_ros_msg_adapters.convert.stamps import header_msg, stamp_msg


def _as_plain(msg):
    """A rosbags message as nested dicts/lists, like expected.json."""
    if hasattr(msg, "__dataclass_fields__"):
        names = [k for k in msg.__dataclass_fields__ if not (k.isupper() or k.startswith("__"))]
        return {k: _as_plain(getattr(msg, k)) for k in names}
    if isinstance(msg, np.ndarray):
        return msg.tolist()
    if isinstance(msg, list):
        return [_as_plain(m) for m in msg]
    return msg


def _load(external_dir: Path, kind: str) -> dict:
    return json.loads((external_dir / "cdr" / kind / "expected.json").read_text())


def _drop_empty_marker(d):
    """Drop rosbags' placeholder field of Empty (upstream writes Empty as {})."""
    if isinstance(d, dict):
        return {k: _drop_empty_marker(v) for k, v in d.items() if k != "structure_needs_at_least_one_member"}
    return d


def test_every_rosbags_vector_decodes_to_expected(external_dir):
    spec = _load(external_dir, "rosbags")
    for key, entry in spec["messages"].items():
        raw = (external_dir / "cdr" / "rosbags" / entry["file"]).read_bytes()
        assert len(raw) == entry["nbytes"] and raw.hex() == entry["hex"], key
        decoded = _as_plain(typestore.deserialize(raw, entry["msgtype"]))
        assert decoded == entry["decoded_by_rosbags_0.11.9"], key
    # Big-endian + 3 trailing garbage bytes decodes to the same message as the little-endian one.
    cdr = external_dir / "cdr" / "rosbags"
    little = typestore.deserialize((cdr / "MSG_MAGN.cdr").read_bytes(), "sensor_msgs/msg/MagneticField")
    big = typestore.deserialize((cdr / "MSG_MAGN_BIG.cdr").read_bytes(), "sensor_msgs/msg/MagneticField")
    assert _as_plain(little) == _as_plain(big)


def test_writer_reproduces_upstream_bytes_from_values(external_dir):
    cdr = external_dir / "cdr" / "rosbags"
    point = "geometry_msgs/msg/Point32"
    poly = make("geometry_msgs/msg/Polygon", points=[make(point, x=1.0, y=2.0, z=3.0),
                                                     make(point, x=1.25, y=2.25, z=3.25)])
    assert typestore.serialize(poly, "geometry_msgs/msg/Polygon") == (cdr / "MSG_POLY.cdr").read_bytes()

    vec = make("geometry_msgs/msg/Vector3", x=128.0, y=128.0, z=128.0)
    header = make("std_msgs/msg/Header", stamp=stamp_msg(708 * 10**9 + 256), frame_id="foo42")
    magn = make("sensor_msgs/msg/MagneticField", header=header, magnetic_field=vec,
                magnetic_field_covariance=np.eye(3).ravel())
    assert typestore.serialize(magn, "sensor_msgs/msg/MagneticField") == (cdr / "MSG_MAGN.cdr").read_bytes()
    big = bytes(typestore.TYPESTORE.serialize_cdr(magn, "sensor_msgs/msg/MagneticField", little_endian=False))
    assert big == (cdr / "MSG_MAGN_BIG.cdr").read_bytes()[:-3]

    joint = make("trajectory_msgs/msg/JointTrajectory", header=header_msg(708 * 10**9 + 256, "bar"),
                 joint_names=["a", "b"], points=[])
    want = (cdr / "MSG_JOINT.cdr").read_bytes()[:-3]
    assert typestore.serialize(joint, "trajectory_msgs/msg/JointTrajectory") == want


def test_every_foxglove_vector_decodes_to_upstream_assertions(external_dir):
    spec = _load(external_dir, "foxglove_rosmsg2")
    checked = 0
    for key, entry in spec["messages"].items():
        raw = (external_dir / "cdr" / "foxglove_rosmsg2" / entry["file"]).read_bytes()
        assert len(raw) == entry["nbytes"], key
        typename = entry.get("msgtype")
        if typename is None:  # a custom definition shipped with the vector
            typename = typestore.register_definition("tactile_test_msgs/msg/EmptyThenInt32", entry["msgdef"])
        decoded = _drop_empty_marker(_as_plain(typestore.deserialize(raw, typename)))
        assert decoded == spec["upstream_assertions"][key], key
        # Our writer gives the captured bytes back, except that rclcpp left a stale byte in the Log
        # message's alignment padding after "operator()\0" (offset 171); writers emit zeros there.
        again = typestore.serialize(typestore.deserialize(raw, typename), typename)
        diff = [i for i in range(len(raw)) if raw[i] != again[i]] if len(again) == len(raw) else None
        assert diff == ([171] if key == "rcl_interfaces__Log_minimal_publisher" else []), key
        assert again[171:172] == b"\x00" or key != "rcl_interfaces__Log_minimal_publisher"
        checked += 1
    assert checked == len(spec["upstream_assertions"]) == 4


def test_captured_turtlesim_tf_through_the_pose_converters(external_dir):
    raw = (external_dir / "cdr" / "foxglove_rosmsg2" / "tf2_msgs__TFMessage_turtle1.cdr").read_bytes()
    (sample,) = registry.decode(raw, "tf2_msgs/msg/TFMessage", PoseSample)
    assert sample.stamp == 1638821672_836230505
    assert (sample.frame_id, sample.child_frame_id, sample.tracking_valid) == ("turtle1", "turtle1_ahead", True)
    np.testing.assert_array_equal(sample.pose.position, [1, 0, 0])
    np.testing.assert_array_equal(sample.pose.orientation, [0, 0, 0, 1])
    assert registry.encode([sample]) == raw


def test_truncated_vector_is_a_clear_error(external_dir):
    raw = (external_dir / "cdr" / "foxglove_rosmsg2" / "tf2_msgs__TFMessage_turtle1.cdr").read_bytes()
    with pytest.raises(ValueError, match="cannot deserialise"):
        registry.decode(raw[:40], "tf2_msgs/msg/TFMessage", PoseSample)
