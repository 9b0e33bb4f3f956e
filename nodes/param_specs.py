# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""ROS 2 parameter specs of a component's parameter dataclass: type, range, description, live or read-only.

Why a module of its own: the rclpy host declares parameters from these specs, ``tactile_field_ros_nodes.describe``
documents them, and the tests compare both with what ``ros2 param describe`` prints, so the ROS
type of a field is decided in exactly one place. The type comes from the field's annotation
(``float`` -> double, ``list[float]`` -> double array ...), never from its default: an empty list
default says nothing about its elements, which is how rclpy ends up declaring ``BYTE_ARRAY``.
ROS-free: the type ids are the numbers of ``rcl_interfaces/msg/ParameterType``.
"""

from __future__ import annotations

import dataclasses
import typing
from dataclasses import dataclass
from typing import Any

from tactile_field_ros.validation import ValidationError

# rcl_interfaces/msg/ParameterType (the numbers are part of the message definition).
NOT_SET, BOOL, INTEGER, DOUBLE, STRING = 0, 1, 2, 3, 4
BOOL_ARRAY, INTEGER_ARRAY, DOUBLE_ARRAY, STRING_ARRAY = 6, 7, 8, 9

#: What ``ros2 param describe`` prints for each type id (ros2param's own wording).
TYPE_NAMES = {NOT_SET: "not set", BOOL: "boolean", INTEGER: "integer", DOUBLE: "double", STRING: "string",
              BOOL_ARRAY: "boolean array", INTEGER_ARRAY: "integer array", DOUBLE_ARRAY: "double array",
              STRING_ARRAY: "string array"}

_SCALAR_TYPES = {bool: BOOL, int: INTEGER, float: DOUBLE, str: STRING}
_ARRAY_TYPES = {bool: BOOL_ARRAY, int: INTEGER_ARRAY, float: DOUBLE_ARRAY, str: STRING_ARRAY}

#: int64, the range of a ROS integer parameter (and of ``IntegerRange``).
INT64_MIN, INT64_MAX = -(2**63), 2**63 - 1

#: Appended to the description of a parameter that ``ros2 param set`` cannot change.
READ_ONLY_NOTE = "(read-only: restart the node to change it)"

#: Parameters rclpy declares on every node itself; they are ROS's, not the component's.
ROS_OWN_PARAMETERS = ("use_sim_time", "start_type_description_service")
ROS_OWN_PREFIXES = ("qos_overrides.",)


@dataclass(frozen=True)
class ParamSpec:
    """One parameter as ROS sees it."""

    name: str
    type_id: int
    default: Any
    description: str
    low: float | None
    high: float | None
    choices: tuple[Any, ...] | None
    live: bool

    @property
    def type_name(self) -> str:
        """The type as ``ros2 param describe`` prints it."""
        return TYPE_NAMES[self.type_id]

    @property
    def ros_description(self) -> str:
        """The descriptor's description: the field's, plus the read-only note where it applies."""
        return self.description if self.live else f"{self.description} {READ_ONLY_NOTE}".strip()

    @property
    def ros_range(self) -> tuple[float, float] | None:
        """(min, max) of the descriptor's range, clamped to int64 for integers; None without a range."""
        if self.low is None or self.high is None or self.type_id not in (INTEGER, DOUBLE):
            return None
        if self.type_id == INTEGER:
            return max(int(self.low), INT64_MIN), min(int(self.high), INT64_MAX)
        return float(self.low), float(self.high)


def is_ros_own(name: str) -> bool:
    """Whether ``name`` is one of rclpy's own parameters (not handed to the component)."""
    return name in ROS_OWN_PARAMETERS or name.startswith(ROS_OWN_PREFIXES)


def _default(f: dataclasses.Field) -> Any:
    return f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[misc]


def _type_id(params_cls: type, f: dataclasses.Field, hint: Any, default: Any) -> int:
    """The ROS type of a field from its annotation (list element type from ``list[T]`` or the default)."""
    if hint in _SCALAR_TYPES:
        return _SCALAR_TYPES[hint]
    origin = typing.get_origin(hint) or hint
    if origin in (list, tuple):
        args = [a for a in typing.get_args(hint) if a is not Ellipsis]
        element = args[0] if args else (type(default[0]) if default else None)
        if element in _ARRAY_TYPES:
            return _ARRAY_TYPES[element]
    # A programming error in the dataclass, not bad input: say how to fix it.
    raise TypeError(f"{params_cls.__name__}.{f.name}: annotate it as bool, int, float, str or list[T] of those "
                    f"(got {hint!r}); an empty list default needs list[T]")


def param_specs(params_cls: type) -> list[ParamSpec]:
    """The spec of every field of a parameter dataclass, in declaration order."""
    hints = typing.get_type_hints(params_cls)
    specs = []
    for f in dataclasses.fields(params_cls):
        default = _default(f)
        meta = f.metadata
        specs.append(ParamSpec(
            name=f.name, type_id=_type_id(params_cls, f, hints[f.name], default),
            default=list(default) if isinstance(default, tuple) else default,
            description=meta.get("description", ""), low=meta.get("low"), high=meta.get("high"),
            choices=meta.get("choices"), live=bool(meta.get("live", False)),
        ))
    return specs


def coerce(spec: ParamSpec, type_id: int, value: Any) -> Any:
    """A ROS parameter value as the component's mapping wants it, or ValidationError naming it.

    Integers are taken for doubles (and integer arrays for double arrays), as the local host's
    ``params_from_mapping`` takes YAML's ``1`` for ``1.0``; an empty YAML list reaches ROS as "not
    set" and is an empty list here. Any other type mismatch is refused with both types named.
    """
    if type_id == NOT_SET and spec.type_id in _ARRAY_TYPES.values():
        return []
    if spec.type_id == DOUBLE and type_id == INTEGER:
        return float(value)
    if spec.type_id == DOUBLE_ARRAY and type_id == INTEGER_ARRAY:
        return [float(v) for v in value]
    if type_id != spec.type_id:
        shown = "no value" if type_id == NOT_SET else f"{TYPE_NAMES.get(type_id, type_id)} {plain(value)!r}"
        raise ValidationError(f"parameter {spec.name!r}: expected {spec.type_name}, got {shown}")
    return plain(value)


def plain(value: Any) -> Any:
    """array.array / tuple values (as rclpy hands out arrays) as plain lists; scalars as they are."""
    if isinstance(value, str | bytes) or not hasattr(value, "__iter__"):
        return value
    return list(value)


def ros_value(spec: ParamSpec, value: Any) -> Any:
    """A validated parameter value in the exact Python type of its ROS type (floats for doubles)."""
    if spec.type_id == DOUBLE:
        return float(value)
    if spec.type_id == DOUBLE_ARRAY:
        return [float(v) for v in value]
    if spec.type_id in (BOOL_ARRAY, INTEGER_ARRAY, STRING_ARRAY):
        return list(value)
    return value
