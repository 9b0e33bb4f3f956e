# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""One place for ROS 2 message types: classes, CDR, full definitions and type hashes.

Why: recordings, nodes and tests must agree on one definition of every message type.
CDR always goes through rosbags' Jazzy typestore (it runs without a ROS install and
reproduces rclpy's bytes), while message *classes* for building messages come from the
installed ROS 2 Python packages when rclpy is importable, so nodes hand real rclpy
messages to publishers. A type no built rosidl package provides (a custom type registered
from a recording's schema) keeps the typestore's class even then: rclpy can only import
what ``colcon build`` generated. That switch lives in :func:`message_class_source` only.
"""

from __future__ import annotations

import functools
import importlib
import importlib.util
import re
from collections.abc import Callable
from typing import Any

import numpy as np
from rosbags.typesys import Stores, get_types_from_msg, get_typestore
from rosbags.typesys.base import TypesysError
from rosbags.typesys.store import Typestore

__all__ = [
    "TYPESTORE",
    "DEFINITION_SEPARATOR",
    "deserialize",
    "has_type",
    "message_class_source",
    "message_definition",
    "msg_class",
    "normalize_typename",
    "rclpy_available",
    "rosidl_class",
    "register_definition",
    "serialize",
    "to_store_instance",
    "type_hash",
]

TYPESTORE: Typestore = get_typestore(Stores.ROS2_JAZZY)
"""The rosbags ROS 2 Jazzy typestore; custom types are registered into it."""

DEFINITION_SEPARATOR = "=" * 80
"""Line separating the dependencies in a rosbag2 full message definition."""

_MSG_LINE = re.compile(r"^MSG: (\S+)$", re.MULTILINE)


def normalize_typename(typename: str) -> str:
    """Return ``pkg/msg/Type`` for ``pkg/Type`` (legacy rosbag2 names) or ``pkg/msg/Type``.

    Why: old bags (e.g. rosbag2's seek test bag) name types ``test_msgs/BasicTypes``.
    """
    if not isinstance(typename, str) or not typename:
        raise ValueError(f"typename: expected a non-empty 'pkg/msg/Type' string, got {typename!r}")
    parts = typename.split("/")
    if len(parts) == 2:
        return f"{parts[0]}/msg/{parts[1]}"
    if len(parts) == 3 and all(parts):
        return typename
    raise ValueError(f"typename: {typename!r} is not of the form 'pkg/msg/Type' or 'pkg/Type'")


def has_type(typename: str) -> bool:
    """Whether the typestore knows ``typename`` (after normalisation)."""
    return normalize_typename(typename) in TYPESTORE.types


def _require(typename: str) -> str:
    name = normalize_typename(typename)
    if name not in TYPESTORE.types:
        raise ValueError(
            f"typename: {typename!r} is not in the ROS 2 Jazzy typestore; "
            "register its definition first with register_definition()"
        )
    return name


@functools.cache
def rclpy_available() -> bool:
    """Whether rclpy (and so the installed ROS 2 message packages) can be imported here."""
    return importlib.util.find_spec("rclpy") is not None


def rosidl_class(typename: str) -> type | None:
    """The class a built rosidl package generated for ``pkg/msg/Type``, or None where none is installed."""
    package, _, type_name = normalize_typename(typename).split("/")
    if not package.isidentifier() or importlib.util.find_spec(package) is None:
        return None
    try:
        module = importlib.import_module(f"{package}.msg")
    except ModuleNotFoundError:
        return None  # a Python package of that name that is no message package
    return getattr(module, type_name, None)


def message_class_source() -> Callable[[str], type]:
    """Return the function mapping a typename to the class used to *build* messages.

    With rclpy importable, that is the installed ROS 2 package's class (what publishers
    accept), or the rosbags dataclass for a type no installed package provides; without
    rclpy always the rosbags dataclass. CDR never depends on this choice.
    """
    if rclpy_available():
        return lambda name: rosidl_class(name) or TYPESTORE.types[name]
    return lambda name: TYPESTORE.types[name]


def msg_class(typename: str) -> type:
    """Return the message class for ``typename`` (e.g. ``'sensor_msgs/msg/Image'``)."""
    name = _require(typename)
    return message_class_source()(name)


def to_store_instance(msg: Any, typename: str) -> Any:
    """Rebuild a foreign (e.g. rclpy) message as the rosbags dataclass rosbags can serialise.

    Any object with the type's fields as attributes is accepted; a typestore instance is returned as is.
    """
    cls = TYPESTORE.types[typename]
    if isinstance(msg, cls):
        return msg
    _, fields = TYPESTORE.fielddefs[typename]
    values = {}
    for fname, (nodetype, spec) in fields:
        value = getattr(msg, fname)
        values[fname] = _convert_field(value, int(nodetype), spec)
    return cls(**values)


def _convert_field(value: Any, nodetype: int, spec: Any) -> Any:
    # rosbags Nodetype: BASE=1, NAME=2, ARRAY=3, SEQUENCE=4
    if nodetype == 2:
        return to_store_instance(value, spec)
    if nodetype in (3, 4):
        (inner_type, inner_spec), _ = spec
        if int(inner_type) == 1 and inner_spec[0] != "string":
            dtype = _NUMPY_DTYPES.get(inner_spec[0])
            if dtype is not None:
                if isinstance(value, bytes | bytearray | memoryview):
                    return np.frombuffer(value, dtype=dtype)
                return np.asarray(value, dtype=dtype)
        return [_convert_field(v, int(inner_type), inner_spec) for v in value]
    return value


_NUMPY_DTYPES = {
    "bool": np.bool_, "byte": np.uint8, "char": np.uint8, "int8": np.int8, "uint8": np.uint8,
    "int16": np.int16, "uint16": np.uint16, "int32": np.int32, "uint32": np.uint32,
    "int64": np.int64, "uint64": np.uint64, "float32": np.float32, "float64": np.float64,
}


def serialize(msg: Any, typename: str) -> bytes:
    """Serialise ``msg`` to little-endian CDR with the 4-byte encapsulation header (as rclpy)."""
    name = _require(typename)
    try:
        return bytes(TYPESTORE.serialize_cdr(to_store_instance(msg, name), name, little_endian=True))
    except (AttributeError, TypeError, ValueError, KeyError) as exc:
        raise TypeError(f"msg: cannot serialise as {name}: {exc}") from exc


def deserialize(data: bytes | bytearray | memoryview, typename: str) -> Any:
    """Deserialise CDR bytes (either endianness, header included) into a rosbags message."""
    name = _require(typename)
    raw = bytes(data) if not isinstance(data, bytes | memoryview) else data
    if len(raw) < 4 or raw[0] != 0 or raw[1] not in (0, 1):
        raise ValueError(f"data: not CDR for {name} (bad or missing encapsulation header {bytes(raw[:4])!r})")
    try:
        return TYPESTORE.deserialize_cdr(raw, name)
    except Exception as exc:  # rosbags raises assorted errors on short/garbled input
        raise ValueError(f"data: cannot deserialise {len(raw)} bytes as {name}: {exc}") from exc


def message_definition(typename: str) -> str:
    """Full ``ros2msg`` text as rosbag2 writes it into MCAP schemas.

    Top-level definition first, then every dependency after a line of 80 ``=`` and a
    line ``MSG: pkg/msg/Type``.
    """
    name = _require(typename)
    text, _ = TYPESTORE.generate_msgdef(name, ros_version=2)
    return _MSG_LINE.sub(lambda m: f"MSG: {normalize_typename(m.group(1))}", text)


def type_hash(typename: str) -> str:
    """RIHS01 type-description hash, as in rosbag2's ``topic_type_hash`` channel metadata."""
    return TYPESTORE.hash_rihs01(_require(typename))


def parse_definition(typename: str, text: str) -> dict[str, Any]:
    """Parse a full ``ros2msg`` definition (with ``MSG:`` dependency blocks) into rosbags types."""
    name = normalize_typename(typename)
    if not isinstance(text, str) or not text.strip():
        raise ValueError(f"text: empty message definition for {name}")
    try:
        return dict(get_types_from_msg(text, name))
    except Exception as exc:
        raise ValueError(f"text: cannot parse the ros2msg definition of {name}: {exc}") from exc


def register_definition(typename: str, text: str) -> str:
    """Register a custom/foreign type (and its dependencies) from a schema text.

    Returns the normalised typename. Raises ValueError when the text contradicts a type
    already in the store (the caller then decodes with a private store, see recording).
    """
    types = parse_definition(typename, text)
    try:
        TYPESTORE.register(types)
    except TypesysError as exc:
        raise ValueError(f"text: definition of {normalize_typename(typename)} conflicts: {exc}") from exc
    return normalize_typename(typename)
