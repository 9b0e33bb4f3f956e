# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The one place where rosbags dataclasses and rclpy message classes differ.

Why: rosbags dataclasses have no defaults and want numpy arrays for numeric array fields, while
rclpy classes fill defaults themselves and want ``array.array`` for numeric sequences (numpy only for
fixed-size arrays). Converters call :func:`make` with numpy arrays and never look at the backend;
readers call :func:`as_numpy`, which accepts numpy arrays, ``array.array``, bytes and lists alike.
"""

from __future__ import annotations

import array
import dataclasses
import functools
from typing import Any

import numpy as np

from msg_adapters.typestore import TYPESTORE, msg_class, normalize_typename

__all__ = ["as_numpy", "make", "plain_factory"]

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


def _default(nodetype: int, spec: Any) -> Any:
    """The zero value rosidl gives a field (rclpy does this itself; rosbags has no defaults)."""
    if nodetype == _BASE:
        return _ZERO_BASE.get(spec[0], 0.0 if spec[0].startswith("float") else 0)
    if nodetype == _NAME:
        return make(spec)
    (inner_type, inner_spec), size = spec
    if int(inner_type) == _BASE and inner_spec[0] in _NUMPY_DTYPES:
        return np.zeros(size if nodetype == _ARRAY else 0, dtype=_NUMPY_DTYPES[inner_spec[0]])
    if nodetype == _ARRAY:
        return [_default(int(inner_type), inner_spec) for _ in range(size)]
    return []


def _numeric(value: Any, base: str, nodetype: int, rosbags: bool) -> Any:
    dtype = _NUMPY_DTYPES[base]
    arr = np.ascontiguousarray(np.asarray(value, dtype=dtype).reshape(-1))
    if rosbags or nodetype == _ARRAY or base == "bool":
        return arr  # rclpy takes numpy for fixed-size arrays; bool sequences stay a list below
    return array.array(_ARRAY_TYPECODES[base], arr.tobytes())


def make(typename: str, **values: Any) -> Any:
    """Build a ``typename`` message from keyword arguments; omitted fields get rosidl's zero values.

    Numeric array fields may be given as any array-like: they are converted to what the backend's
    class expects (numpy for rosbags and fixed-size rclpy arrays, ``array.array`` for rclpy sequences).
    """
    name = normalize_typename(typename)
    cls = _class(name)
    rosbags = _is_rosbags(cls)
    _, fields = TYPESTORE.fielddefs[name]
    known = {fname for fname, _ in fields}
    unknown = set(values) - known
    if unknown:
        raise TypeError(f"{name}: no field(s) {sorted(unknown)}; fields are {sorted(known)}")
    kwargs: dict[str, Any] = {}
    for fname, (nodetype, spec) in fields:
        nodetype = int(nodetype)
        if fname not in values:
            if rosbags:
                kwargs[fname] = _default(nodetype, spec)
            continue
        value = values[fname]
        if nodetype in (_ARRAY, _SEQUENCE):
            (inner_type, inner_spec), _ = spec
            if int(inner_type) == _BASE and inner_spec[0] in _NUMPY_DTYPES:
                value = _numeric(value, inner_spec[0], nodetype, rosbags)
                if not rosbags and inner_spec[0] == "bool" and nodetype == _SEQUENCE:
                    value = [bool(v) for v in value]
        kwargs[fname] = value
    return cls(**kwargs)


def as_numpy(value: Any, dtype: np.dtype | type) -> np.ndarray:
    """A 1-D numpy view (no copy where possible) of a numeric array field from either backend."""
    if isinstance(value, np.ndarray):
        return value.reshape(-1) if value.dtype == dtype else value.reshape(-1).astype(dtype)
    if isinstance(value, array.array):
        return np.frombuffer(value, dtype=np.dtype(value.typecode)).astype(dtype, copy=False)
    if isinstance(value, bytes | bytearray | memoryview):
        return np.frombuffer(value, dtype=dtype)
    return np.asarray(value, dtype=dtype).reshape(-1)
