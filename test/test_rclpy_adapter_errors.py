# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What the adapters raise for hostile rclpy messages is what the handler policy calls bad input.

The rclpy host drops a message whose conversion raises an input error (``tactile_field_ros_nodes.handler_policy``)
and counts anything else as a bug. So every conversion from a real rclpy message, fed seeded
mutations of a valid one (sizes, steps, encodings, field layouts, truncated or padded data), must
either succeed or raise an input error: never IndexError, TypeError, struct.error and the like.
"""

from __future__ import annotations

import random

import numpy as np
import pytest

from tactile_field_ros.types import ImageFrame, PressureMap, TactileCloud, VoxelGrid
from tactile_field_ros_msg_adapters import registry

MUTATIONS_PER_TYPE = 400

VALID = {
    "ImageFrame": lambda: ImageFrame(1, "camera_color_optical_frame", "rgb8", np.zeros((4, 6, 3), np.uint8)),
    "PressureMap": lambda: PressureMap(1, "gelsight_skin", np.zeros((4, 6), np.float32)),
    "TactileCloud": lambda: TactileCloud(1, "gelsight_skin", np.zeros((5, 3), np.float32), np.zeros(5, np.float32)),
    "VoxelGrid": lambda: VoxelGrid.unit_cube(np.zeros((4, 4, 4), np.float32)),
}
INTS = (0, 1, 3, 7, 4095, 2**31 - 1)
FLOATS = (float("nan"), float("inf"), 1e300, -1.0)
STRINGS = ("", "mono8", "32FC1", "rgb8", "bgr8", "16UC1", "x" * 300)


def mutate(msg, rng: random.Random) -> None:
    """Change some fields of a rclpy message in place (recursing into nested messages)."""
    for name in msg.get_fields_and_field_types():
        value = getattr(msg, name)
        if rng.random() > 0.3:
            continue
        if hasattr(value, "get_fields_and_field_types"):
            mutate(value, rng)
        elif isinstance(value, list) and value and hasattr(value[0], "get_fields_and_field_types"):
            for item in value:
                mutate(item, rng)
            if rng.random() < 0.3:
                setattr(msg, name, value[:-1])
        elif isinstance(value, bool):
            setattr(msg, name, not value)
        elif isinstance(value, int):
            setattr(msg, name, rng.choice(INTS) % 256 if name in ("datatype", "is_bigendian") else rng.choice(INTS))
        elif isinstance(value, float):
            setattr(msg, name, rng.choice(FLOATS))
        elif isinstance(value, str):
            setattr(msg, name, rng.choice(STRINGS))
        else:  # a byte array
            data = bytes(value)
            cut = rng.randrange(len(data) + 1)
            setattr(msg, name, data[:cut] if rng.random() < 0.5 else data + b"\x01" * rng.randrange(1, 9))


@pytest.mark.parametrize("core_name", sorted(VALID))
def test_mutated_rclpy_messages_convert_or_raise_an_input_error(ros2: dict[str, str], core_name: str) -> None:
    from rclpy.serialization import deserialize_message, serialize_message

    from tactile_field_ros_msg_adapters.typestore import msg_class
    from tactile_field_ros_nodes.handler_policy import is_input_error

    core = VALID[core_name]()
    typename = registry.typename_of(core)
    data = serialize_message(registry.to_msg(core, typename))
    rng = random.Random(f"{core_name}-7")
    refused = 0
    for _ in range(MUTATIONS_PER_TYPE):
        msg = deserialize_message(data, msg_class(typename))
        mutate(msg, rng)
        try:
            registry.from_msg(msg, typename, type(core))
        except Exception as exc:  # noqa: BLE001 - the point: which exceptions come out
            assert is_input_error(exc), f"{core_name}: {type(exc).__name__}: {exc}"
            refused += 1
    assert 0 < refused < MUTATIONS_PER_TYPE  # the mutations hit both outcomes
