# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The one place where rosbags dataclasses and rclpy message classes differ.

Why: rosbags dataclasses have no defaults and want numpy arrays for numeric array fields, while
rclpy classes fill rosidl's defaults themselves (``Quaternion.w`` is 1) and hold numeric sequences as
``array.array`` (numpy only for fixed-size arrays). Converters call :func:`make` with numpy arrays and
never look at the backend; readers call :func:`as_numpy`, which accepts numpy arrays, ``array.array``,
bytes and lists alike. Either way a message built here serialises to the same CDR bytes.
"""

from __future__ import annotations

import array
import dataclasses
import functools
from typing import Any

import numpy as np

from tactile_field_ros_msg_adapters.typestore import (
    TYPESTORE,
    msg_class,
    normalize_typename,
    rclpy_available,
    to_store_instance,
)

__all__ = ["ROSIDL_DEFAULTS", "as_numpy", "byte_buffer", "make", "plain_factory"]

# rosbags Nodetype values: BASE=1, NAME=2, ARRAY=3 (fixed size), SEQUENCE=4 (variable size).
_BASE, _NAME, _ARRAY, _SEQUENCE = 1, 2, 3, 4

_NUMPY_DTYPES = {
    "bool": np.bool_, "byte": np.uint8, "char": np.uint8, "int8": np.int8, "uint8": np.uint8,
    "int16": np.int16, "uint16": np.uint16, "int32": np.int32, "uint32": np.uint32,
    "int64": np.int64, "uint64": np.uint64, "float32": np.float32, "float64": np.float64,
}
# array.array typecodes rclpy's generated setters check for numeric sequences.
_ARRAY_TYPECODES = {
    "byte": "B", "char": "B", "int8": "b", "uint8": "B", "int16": "h", "uint16": "H", "int32": "i",
    "uint32": "I", "int64": "q", "uint64": "Q", "float32": "f", "float64": "d",
}
_ZERO_BASE = {"string": "", "bool": False}
#: The non-zero defaults Jazzy's message definitions declare (``float64 w 1``). rclpy's classes fill
#: them themselves; rosbags keeps no defaults, so its messages take them from here. A test builds every
#: type's default message with both backends and compares the CDR, so a missing entry shows there.
ROSIDL_DEFAULTS: dict[str, dict[str, Any]] = {
    "geometry_msgs/msg/Quaternion": {"w": 1.0},
    "sensor_msgs/msg/NavSatStatus": {"status": -2},
}


def _is_rosbags(cls: type) -> bool:
    return dataclasses.is_dataclass(cls)


@functools.cache
def _class(name: str) -> type:
    # Cached: typestore.msg_class looks for rclpy on every call, far too slow for per-point messages.
    return msg_class(name)


def plain_factory(typename: str) -> type:
    """The class itself, for bulk construction of small all-scalar messages (Point, ColorRGBA).

    Callers must pass every field as a keyword; no conversion or defaulting happens.
    """
    return _class(normalize_typename(typename))


def byte_buffer(typename: str, nbytes: int) -> tuple[Any, np.ndarray]:
    """A zeroed ``uint8[]`` value of ``nbytes`` in the form ``typename``'s class keeps, and a numpy view of it.

    Why: a converter packing a large payload (a 100^3 field is 16 MB) writes straight into the buffer
    the message will hold. rclpy keeps ``array.array``, which cannot wrap numpy memory, so packing
    into numpy first and converting costs a second pass over the bytes.
    """
    if _is_rosbags(_class(normalize_typename(typename))):
        arr = np.zeros(nbytes, dtype=np.uint8)
        return arr, arr
    buf = array.array("B", b"\0") * nbytes
    return buf, np.frombuffer(buf, dtype=np.uint8)


def _default(nodetype: int, spec: Any) -> Any:
    """The zero value rosidl gives a rosbags field (rclpy does this itself; rosbags has no defaults)."""
    if nodetype == _BASE:
        return _ZERO_BASE.get(spec[0], 0.0 if spec[0].startswith("float") else 0)
    if nodetype == _NAME:
        return _build(TYPESTORE.types[spec], spec, {})
    (inner_type, inner_spec), size = spec
    if int(inner_type) == _BASE and inner_spec[0] in _NUMPY_DTYPES:
        return np.zeros(size if nodetype == _ARRAY else 0, dtype=_NUMPY_DTYPES[inner_spec[0]])
    if nodetype == _ARRAY:
        return [_default(int(inner_type), inner_spec) for _ in range(size)]
    return []


def _numeric(value: Any, base: str, nodetype: int, rosbags: bool) -> Any:
    if (not rosbags and nodetype == _SEQUENCE and isinstance(value, array.array)
            and value.typecode == _ARRAY_TYPECODES.get(base)):
        return value  # already rclpy's form (e.g. from byte_buffer): kept, not copied
    dtype = _NUMPY_DTYPES[base]
    arr = np.ascontiguousarray(np.asarray(value, dtype=dtype).reshape(-1))
    if rosbags or nodetype == _ARRAY or base == "bool":
        return arr  # rclpy takes numpy for fixed-size arrays; bool sequences stay a list below
    out = array.array(_ARRAY_TYPECODES[base])
    out.frombytes(arr.view(np.uint8))  # one copy straight from the buffer (tobytes() first would make two)
    return out


def _as_store(value: Any, nodetype: int, spec: Any) -> Any:
    """A message-typed value for a rosbags parent: rclpy messages become typestore instances.

    Only a type no rosidl package provides (a registered custom type) has a rosbags class while
    rclpy is in use; its nested standard messages, built with rclpy, are converted here.
    """
    if nodetype == _NAME:
        return value if isinstance(value, TYPESTORE.types[spec]) else to_store_instance(value, spec)
    (inner_type, inner_spec), _ = spec
    if int(inner_type) != _NAME:
        return value
    cls = TYPESTORE.types[inner_spec]
    return [v if isinstance(v, cls) else to_store_instance(v, inner_spec) for v in value]


def _build(cls: type, name: str, values: dict[str, Any]) -> Any:
    """A ``name`` message of class ``cls`` (either backend) from keyword values."""
    rosbags = _is_rosbags(cls)
    _, fields = TYPESTORE.fielddefs[name]
    known = {fname for fname, _ in fields}
    unknown = set(values) - known
    if unknown:
        raise TypeError(f"{name}: no field(s) {sorted(unknown)}; fields are {sorted(known)}")
    declared = ROSIDL_DEFAULTS.get(name, {}) if rosbags else {}
    foreign_possible = rosbags and rclpy_available()  # nested values may be rclpy messages
    kwargs: dict[str, Any] = {}
    # rclpy's __init__ copies a numeric sequence into a new array.array, and so do its setters unless
    # the message checks its fields (rosidl's check_fields): then a setter keeps the array it is given.
    after_init: dict[str, Any] = {}
    for fname, (nodetype, spec) in fields:
        nodetype = int(nodetype)
        if fname not in values:
            if rosbags:
                kwargs[fname] = declared[fname] if fname in declared else _default(nodetype, spec)
            continue
        value = values[fname]
        if nodetype in (_ARRAY, _SEQUENCE):
            (inner_type, inner_spec), _ = spec
            if int(inner_type) == _BASE and inner_spec[0] in _NUMPY_DTYPES:
                value = _numeric(value, inner_spec[0], nodetype, rosbags)
                if not rosbags and inner_spec[0] == "bool" and nodetype == _SEQUENCE:
                    value = [bool(v) for v in value]
                elif isinstance(value, array.array):
                    after_init[fname] = value
                    continue
            elif foreign_possible:
                value = _as_store(value, nodetype, spec)
        elif nodetype == _NAME and foreign_possible:
            value = _as_store(value, nodetype, spec)
        kwargs[fname] = value
    if after_init and "_check_fields" in getattr(cls, "__slots__", ()):
        msg = cls(check_fields=True, **kwargs)
        for fname, value in after_init.items():
            setattr(msg, fname, value)
        return msg
    return cls(**kwargs, **after_init)


def make(typename: str, **values: Any) -> Any:
    """Build a ``typename`` message from keyword arguments; omitted fields get rosidl's default values.

    Numeric array fields may be given as any array-like: they are converted to what the backend's
    class expects (numpy for rosbags and fixed-size rclpy arrays, ``array.array`` for rclpy sequences).
    """
    name = normalize_typename(typename)
    return _build(_class(name), name, values)


def as_numpy(value: Any, dtype: np.dtype | type) -> np.ndarray:
    """A 1-D numpy view (no copy where possible) of a numeric array field from either backend."""
    if isinstance(value, np.ndarray):
        return value.reshape(-1) if value.dtype == dtype else value.reshape(-1).astype(dtype)
    if isinstance(value, array.array):
        return np.frombuffer(value, dtype=np.dtype(value.typecode)).astype(dtype, copy=False)
    if isinstance(value, bytes | bytearray | memoryview):
        return np.frombuffer(value, dtype=dtype)
    return np.asarray(value, dtype=dtype).reshape(-1)
