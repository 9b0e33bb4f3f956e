# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Typestore: CDR against upstream byte strings, rosbag2-style definitions, hashes, custom types."""

from __future__ import annotations

import numpy as np
import pytest
from mcap_ros2._dynamic import generate_dynamic

from tactile_field_ros_msg_adapters import typestore as ts


def test_serialize_matches_rosbags_upstream_vectors(external_dir):
    cdr = external_dir / "cdr" / "rosbags"
    poly = ts.deserialize((cdr / "MSG_POLY.cdr").read_bytes(), "geometry_msgs/msg/Polygon")
    assert [(p.x, p.y, p.z) for p in poly.points] == [(1, 2, 3), (1.25, 2.25, 3.25)]
    assert ts.serialize(poly, "geometry_msgs/msg/Polygon") == (cdr / "MSG_POLY.cdr").read_bytes()

    magn = ts.deserialize((cdr / "MSG_MAGN.cdr").read_bytes(), "sensor_msgs/msg/MagneticField")
    big = ts.deserialize((cdr / "MSG_MAGN_BIG.cdr").read_bytes(), "sensor_msgs/msg/MagneticField")
    for m in (magn, big):
        assert (m.header.stamp.sec, m.header.stamp.nanosec, m.header.frame_id) == (708, 256, "foo42")
        np.testing.assert_array_equal(m.magnetic_field_covariance, np.eye(3).ravel())
    assert ts.serialize(big, "sensor_msgs/msg/MagneticField") == (cdr / "MSG_MAGN.cdr").read_bytes()


def test_deserialize_foxglove_captured_vectors(external_dir):
    cdr = external_dir / "cdr" / "foxglove_rosmsg2"
    tf = ts.deserialize((cdr / "tf2_msgs__TFMessage_turtle1.cdr").read_bytes(), "tf2_msgs/msg/TFMessage")
    (t,) = tf.transforms
    assert (t.header.stamp.sec, t.header.stamp.nanosec) == (1638821672, 836230505)
    assert (t.header.frame_id, t.child_frame_id) == ("turtle1", "turtle1_ahead")
    log_bytes = (cdr / "rcl_interfaces__Log_minimal_publisher.cdr").read_bytes()
    log = ts.deserialize(log_bytes, "rcl_interfaces/msg/Log")
    assert (log.level, log.name, log.line) == (20, "minimal_publisher", 38)
    empty = (cdr / "std_msgs__Empty.cdr").read_bytes()
    assert ts.serialize(ts.deserialize(empty, "std_msgs/msg/Empty"), "std_msgs/msg/Empty") == empty


def test_message_definition_is_rosbag2_full_text_and_parses_in_mcap_ros2():
    text = ts.message_definition("sensor_msgs/msg/Image")
    blocks = text.split("\n" + "=" * 80 + "\n")
    assert blocks[0].splitlines()[0] == "std_msgs/Header header"
    heads = {b.splitlines()[0] for b in blocks[1:]}
    assert heads == {"MSG: std_msgs/msg/Header", "MSG: builtin_interfaces/msg/Time"}
    # An independent parser (Foxglove's) must build a decoder from our text.
    decoders = generate_dynamic("sensor_msgs/msg/Image", text)
    assert "sensor_msgs/msg/Image" in decoders or "sensor_msgs/Image" in decoders


def test_type_hash_matches_rosbag2_recorded_hash(external_dir):
    # rosbag2 (Jazzy-era, libmcap 1.1.0) recorded these RIHS01 hashes in channel metadata.
    from mcap.reader import make_reader

    bag = external_dir / "rosbag2/rosbag2_cpp/test/rosbag2_cpp/bags/only_topics.mcap"
    with bag.open("rb") as f:
        summary = make_reader(f).get_summary()
    checked = 0
    for channel in summary.channels.values():
        name = summary.schemas[channel.schema_id].name
        if name.startswith("rcl_interfaces/"):
            assert ts.type_hash(name) == channel.metadata["topic_type_hash"]
            checked += 1
    assert checked == 2


def test_register_custom_type_roundtrip_and_legacy_name():
    name = ts.register_definition("tf_test_pkg/Thing", "int32 a\nstring b\n")
    assert name == "tf_test_pkg/msg/Thing" and ts.has_type("tf_test_pkg/Thing")
    cls = ts.msg_class(name)
    # No built rosidl package provides it, so even with rclpy the class is the typestore's.
    assert ts.rosidl_class(name) is None and cls is ts.TYPESTORE.types[name]
    data = ts.serialize(cls(a=7, b="x"), name)
    assert data[:4] == b"\x00\x01\x00\x00"
    out = ts.deserialize(data, "tf_test_pkg/Thing")
    assert (out.a, out.b) == (7, "x")


def test_standard_types_use_rclpy_classes_when_rclpy_is_installed():
    cls = ts.msg_class("geometry_msgs/msg/Quaternion")
    if ts.rclpy_available():
        assert cls.__module__.startswith("geometry_msgs.msg") and cls is ts.rosidl_class("geometry_msgs/Quaternion")
    else:
        assert cls is ts.TYPESTORE.types["geometry_msgs/msg/Quaternion"]


def test_foreign_object_with_attributes_is_serialised_like_the_dataclass():
    class Duck:  # stands in for an rclpy message: attributes, array.array-like payload
        pass

    stamp = ts.msg_class("builtin_interfaces/msg/Time")(sec=1, nanosec=2)
    hdr = ts.msg_class("std_msgs/msg/Header")(stamp=stamp, frame_id="cam")
    duck = Duck()
    duck.header, duck.height, duck.width, duck.encoding = hdr, 1, 2, "mono8"
    duck.is_bigendian, duck.step, duck.data = 0, 2, bytes([3, 4])
    img = ts.msg_class("sensor_msgs/msg/Image")(
        header=hdr, height=1, width=2, encoding="mono8", is_bigendian=0, step=2,
        data=np.array([3, 4], np.uint8),
    )
    assert ts.serialize(duck, "sensor_msgs/msg/Image") == ts.serialize(img, "sensor_msgs/msg/Image")


@pytest.mark.parametrize("bad", ["", "Image", "a/b/c/d", None])
def test_bad_typenames_are_named(bad):
    with pytest.raises(ValueError, match="typename"):
        ts.normalize_typename(bad)


def test_unknown_type_and_bad_bytes_raise_clear_errors():
    with pytest.raises(ValueError, match="not in the ROS 2 Jazzy typestore"):
        ts.msg_class("nope_msgs/msg/Nope")
    with pytest.raises(ValueError, match="encapsulation"):
        ts.deserialize(b"\x07\x07", "std_msgs/msg/String")
    with pytest.raises(ValueError, match="cannot deserialise"):
        ts.deserialize(b"\x00\x01\x00\x00\xff\xff\xff\x7f", "std_msgs/msg/String")
    with pytest.raises(ValueError, match="conflicts"):
        ts.register_definition("std_msgs/msg/String", "int32 data\n")
