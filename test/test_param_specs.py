# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""ROS parameter specs from a parameter dataclass: the type from the annotation, never from the default."""

from __future__ import annotations

from dataclasses import dataclass

import pytest

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.component import param
from tactile_field_ros_nodes.param_specs import (
    DOUBLE,
    DOUBLE_ARRAY,
    INT64_MAX,
    INT64_MIN,
    INTEGER,
    INTEGER_ARRAY,
    NOT_SET,
    READ_ONLY_NOTE,
    STRING,
    STRING_ARRAY,
    coerce,
    param_specs,
)


@dataclass(frozen=True)
class Example:
    gain: float = param(0.5, "a gain", low=0.0, high=1.0, live=True)
    offset_ns: int = param(0, "an offset", low=-10**19, high=10**19)
    box: list[float] = param([], "x y z, or empty")
    names: list = param(["a:b"], "names")
    mode: str = param("x", "a mode", choices=("x", "y"))


def test_types_come_from_annotations_and_ranges_fit_ros() -> None:
    specs = {s.name: s for s in param_specs(Example)}
    assert [specs[n].type_id for n in ("gain", "offset_ns", "box", "names", "mode")] == [
        DOUBLE, INTEGER, DOUBLE_ARRAY, STRING_ARRAY, STRING]
    assert specs["box"].type_name == "double array"  # an empty default would make rclpy say BYTE_ARRAY
    assert specs["offset_ns"].ros_range == (INT64_MIN, INT64_MAX)  # IntegerRange holds int64 only
    assert specs["gain"].ros_range == (0.0, 1.0) and specs["mode"].ros_range is None
    assert specs["gain"].ros_description == "a gain" and specs["gain"].live
    assert specs["mode"].ros_description == f"a mode {READ_ONLY_NOTE}"


def test_an_empty_list_default_without_an_element_type_is_a_programming_error() -> None:
    @dataclass(frozen=True)
    class Vague:
        box: list = param([], "x y z")

    with pytest.raises(TypeError, match=r"Vague.box: .*list\[T\]"):
        param_specs(Vague)


def test_coerce_widens_like_the_local_host_and_names_other_mismatches() -> None:
    specs = {s.name: s for s in param_specs(Example)}
    assert coerce(specs["gain"], INTEGER, 1) == 1.0 and isinstance(coerce(specs["gain"], INTEGER, 1), float)
    assert coerce(specs["box"], INTEGER_ARRAY, [1, 2, 3]) == [1.0, 2.0, 3.0]
    assert coerce(specs["box"], NOT_SET, None) == []  # YAML's [] reaches ROS as "not set"
    with pytest.raises(ValidationError, match=r"'gain': expected double, got string 'high'"):
        coerce(specs["gain"], STRING, "high")
    with pytest.raises(ValidationError, match=r"'offset_ns': expected integer, got double 1.5"):
        coerce(specs["offset_ns"], DOUBLE, 1.5)
    with pytest.raises(ValidationError, match=r"'mode': expected string, got no value"):
        coerce(specs["mode"], NOT_SET, None)
