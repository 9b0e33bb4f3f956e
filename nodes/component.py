# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The component interface: a node's science with typed ports, validated parameters and handlers.

A component never knows which host runs it. It declares ``In`` and ``Out`` ports as class attributes
(topic name + core type), a parameter dataclass, and a handler ``on_<port>`` per input port that
takes a core object. A host (the local host or the rclpy host) creates subscriptions and publishers
from the ports, converts messages with ``msg_adapters`` and calls the handlers.

Example::

    class Doubler(Component):
        name = "doubler"
        Params = DoublerParams
        values = In("values", PressureMap)
        doubled = Out("doubled", PressureMap)

        def on_values(self, pm: PressureMap) -> None:
            self.doubled.publish(PressureMap(pm.stamp, pm.frame_id, pm.values * 0.5))
"""

from __future__ import annotations

import array
import dataclasses
import logging
import math
import reprlib
import sys
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any, ClassVar

from tactile_field_ros.validation import ValidationError

#: QoS classes a port may ask for; hosts map them to real profiles (DESIGN §3).
QOS_CLASSES = ("sensor", "reliable", "latched")


@dataclass(frozen=True)
class Port:
    """A typed topic endpoint. ``ros_type`` overrides the default ROS message type of ``msg_type``."""

    topic: str
    msg_type: type
    qos: str = "reliable"
    ros_type: str | None = None
    name: str = ""

    def __post_init__(self) -> None:
        if self.qos not in QOS_CLASSES:
            raise ValueError(f"port {self.topic!r}: qos must be one of {QOS_CLASSES}, got {self.qos!r}")
        if not self.topic or " " in self.topic:
            raise ValueError(f"port topic must be a non-empty name without spaces, got {self.topic!r}")

    def __set_name__(self, owner: type, attr: str) -> None:
        object.__setattr__(self, "name", attr)


@dataclass(frozen=True)
class In(Port):
    """An input port; the host calls the component's ``on_<attribute name>`` with each message."""


class _BoundOut:
    """An output port bound to one component instance: ``component.port.publish(msg)``."""

    def __init__(self, port: Out, component: Component) -> None:
        self.port = port
        self._component = component

    def publish(self, msg: Any) -> None:
        """Hand ``msg`` (a core object of the port's type) to the host."""
        if not isinstance(msg, self.port.msg_type):
            raise TypeError(
                f"{self._component.name}.{self.port.name}: expected {self.port.msg_type.__name__}, "
                f"got {type(msg).__name__}"
            )
        publisher = self._component._publishers.get(self.port.name)
        if publisher is None:
            raise RuntimeError(f"{self._component.name}.{self.port.name}: not connected to a host")
        publisher(msg)


@dataclass(frozen=True)
class Out(Port):
    """An output port. ``latched`` outputs (fields) use reliable + transient-local QoS."""

    latched: bool = False

    def __post_init__(self) -> None:
        if self.latched:
            object.__setattr__(self, "qos", "latched")
        super().__post_init__()

    def __get__(self, instance: Component | None, owner: type) -> Any:
        if instance is None:
            return self
        return _BoundOut(self, instance)


# ----------------------------------------------------------------------------------------------
# Parameters


def param(default: Any, description: str, *, low: float | None = None, high: float | None = None,
          choices: tuple[Any, ...] | None = None, live: bool = False) -> Any:
    """Declare a parameter field: its description and range travel to ROS parameter descriptors.

    ``live=True`` says the component reads the value each time it uses it (not once at start), so
    ``ros2 param set`` may change it while the node runs; every other parameter is read-only under
    ROS and needs a restart.
    """
    meta = {"description": description, "low": low, "high": high, "choices": choices, "live": live}
    if isinstance(default, list | dict):
        return dataclasses.field(default_factory=lambda: type(default)(default), metadata=meta)
    return dataclasses.field(default=default, metadata=meta)


#: Field-metadata key of a float parameter that takes NaN or inf (e.g. inf for "no limit"). Without it a
#: non-finite value is refused: NaN passes every range test (``nan < low`` is False).
NONFINITE_OK = "nonfinite_ok"

#: The containers a list parameter arrives in: YAML gives lists, rclpy gives tuples or ``array.array``.
_SEQUENCES = (list, tuple, array.array)

#: Integers beyond this do not convert to a float (float(10**309) raises OverflowError).
_FLOAT_MAX_INT = int(sys.float_info.max)


def takes_nonfinite(spec: Any) -> Any:
    """Mark a ``param(...)`` field as one that takes NaN and inf, e.g. inf meaning "no limit".

    Usage: ``limit_s: float = takes_nonfinite(param(math.inf, "give up after this long"))``.
    """
    return dataclasses.field(default=spec.default, default_factory=spec.default_factory,
                             metadata={**spec.metadata, NONFINITE_OK: True})


def _default_of(f: dataclasses.Field) -> Any:
    """A field's default value (list and dict defaults come from their factory), None when it has none."""
    if f.default is not dataclasses.MISSING:
        return f.default
    if f.default_factory is not dataclasses.MISSING:
        return f.default_factory()
    return None


def _short_repr() -> reprlib.Repr:
    shortened = reprlib.Repr()
    shortened.maxstring = shortened.maxother = 60
    shortened.maxlong = 40
    return shortened


_SHORT_REPR = _short_repr()


def _show(value: Any) -> str:
    """``repr`` cut to one short line: a message quotes untrusted values, which may be huge."""
    return _SHORT_REPR.repr(value)


def _is_number(value: Any) -> bool:
    return isinstance(value, int | float) and not isinstance(value, bool)


def _scalar_problem(default: Any, value: Any, nonfinite_ok: bool) -> str | None:
    """What is wrong with ``value`` for a scalar parameter whose default is ``default`` (None: nothing)."""
    if isinstance(default, bool):
        return None if isinstance(value, bool) else f"expected a bool, got {_show(value)}"
    if isinstance(default, float):
        if not _is_number(value):
            return f"expected a number, got {_show(value)}"
        if isinstance(value, int) and abs(value) > _FLOAT_MAX_INT:
            return f"{_show(value)} is too large for a float"
        if not nonfinite_ok and not math.isfinite(value):
            return f"expected a finite number, got {_show(value)}"
        return None
    if isinstance(default, int):
        is_int = isinstance(value, int) and not isinstance(value, bool)
        return None if is_int else f"expected an integer, got {_show(value)}"
    if isinstance(default, str):
        return None if isinstance(value, str) else f"expected a string, got {_show(value)}"
    return None


def _list_problem(default: list | tuple, value: Any, nonfinite_ok: bool) -> str | None:
    """What is wrong with a list parameter's value: ROS 2 arrays hold one scalar type (bool, int, double, string)."""
    if not isinstance(value, _SEQUENCES):
        return f"expected a list, got {_show(value)}"
    if default:  # the default's elements fix the element type
        for i, item in enumerate(value):
            problem = _scalar_problem(default[0], item, nonfinite_ok)
            if problem:
                return f"element {i}: {problem}"
        return None
    kinds = {bool if isinstance(v, bool) else float if _is_number(v) else str if isinstance(v, str) else None
             for v in value}
    if None in kinds or len(kinds) > 1:
        return f"expected a list of numbers, of strings or of bools, got {_show(value)}"
    if float in kinds and not nonfinite_ok and any(isinstance(v, float) and not math.isfinite(v) for v in value):
        return f"expected finite numbers, got {_show(value)}"
    return None


def _range_problem(value: Any, low: float | None, high: float | None) -> str | None:
    items = value if isinstance(value, _SEQUENCES) else (value,)
    for item in items:
        if _is_number(item) and (low is not None and item < low or high is not None and item > high):
            return f"{_show(item)} is outside [{low}, {high}]"
    return None


def field_problem(f: dataclasses.Field, value: Any) -> str | None:
    """What is wrong with ``value`` for parameter field ``f`` (type, finiteness, range, choices), or None."""
    default = _default_of(f)
    nonfinite_ok = bool(f.metadata.get(NONFINITE_OK, False))
    if isinstance(default, _SEQUENCES):
        problem = _list_problem(default, value, nonfinite_ok)
    elif isinstance(default, dict):
        problem = None if isinstance(value, dict) and all(isinstance(k, str) for k in value) else (
            f"expected a mapping with string keys, got {_show(value)}")
    else:
        problem = _scalar_problem(default, value, nonfinite_ok)
    if problem:
        return problem
    problem = _range_problem(value, f.metadata.get("low"), f.metadata.get("high"))
    if problem:
        return problem
    choices = f.metadata.get("choices")
    if choices is not None and value not in choices:
        return f"{_show(value)} is not one of {list(choices)}"
    return None


def validate_params(params: Any) -> None:
    """Check each field against its declared type, finiteness, range and choices; name the offending parameter."""
    for f in dataclasses.fields(params):
        problem = field_problem(f, getattr(params, f.name))
        if problem:
            raise ValidationError(f"parameter {f.name!r} of {type(params).__name__}: {problem}")


def _as_declared(default: Any, value: Any) -> Any:
    """Widen what a parameter file writes to the declared type: ``1`` for ``1.0``, a list for a tuple.

    An integer too large for a float stays an integer so that validation names it, not ``float()``.
    """
    def widen(item: Any) -> Any:
        if isinstance(item, int) and not isinstance(item, bool) and abs(item) <= _FLOAT_MAX_INT:
            return float(item)
        return item

    if isinstance(default, float):
        return widen(value)
    if isinstance(default, _SEQUENCES) and isinstance(value, _SEQUENCES):
        items = [widen(v) for v in value] if default and isinstance(default[0], float) else list(value)
        return tuple(items) if isinstance(default, tuple) else items
    return value


def params_from_mapping(params_cls: type, values: Mapping[str, Any] | None) -> Any:
    """Build and validate a parameter dataclass from a mapping (e.g. a YAML ``ros__parameters`` block).

    Integers are accepted for float parameters (YAML writes ``1`` for ``1.0``); unknown keys are
    refused so a typo in a parameter file does not silently keep the default. The mapping comes from
    a file, so its shape is checked too: a list instead of a mapping, or a non-string name, is a
    :class:`ValidationError` naming it, never a TypeError.
    """
    cls_name = params_cls.__name__
    if values is None:
        values = {}
    if not isinstance(values, Mapping):
        raise ValidationError(f"{cls_name}: parameters must be a mapping of names to values, "
                              f"got {type(values).__name__}")
    bad_names = [k for k in values if not isinstance(k, str)]
    if bad_names:
        raise ValidationError(f"{cls_name}: parameter names must be strings, got {_show(bad_names[0])}")
    known = {f.name: f for f in dataclasses.fields(params_cls)}
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise ValidationError(f"{cls_name}: unknown parameter(s) {unknown}; known: {sorted(known)}")
    converted = {key: _as_declared(_default_of(known[key]), value) for key, value in values.items()}
    for key, value in converted.items():  # before construction: a __post_init__ must not meet a wrong type
        problem = field_problem(known[key], value)
        if problem:
            raise ValidationError(f"parameter {key!r} of {cls_name}: {problem}")
    instance = params_cls(**converted)
    validate_params(instance)
    return instance


@dataclass(frozen=True)
class NoParams:
    """For components without parameters."""


# ----------------------------------------------------------------------------------------------
# Components


class Component:
    """Base class of every node component (see the module docstring)."""

    #: Default node name (the key in parameter YAML files).
    name: ClassVar[str] = "component"
    #: The parameter dataclass; validated at start.
    Params: ClassVar[type] = NoParams
    #: Seconds between ``on_timer`` calls, or None for purely reactive components.
    timer_period_s: ClassVar[float | None] = None

    def __init__(self, params: Any = None, *, logger: logging.Logger | None = None) -> None:
        self.params = params if params is not None else self.Params()
        if not isinstance(self.params, self.Params):
            raise TypeError(f"{self.name}: params must be {self.Params.__name__}, got {type(self.params).__name__}")
        validate_params(self.params)
        self.log = logger or logging.getLogger(f"tactile_field_ros.{self.name}")
        self._publishers: dict[str, Callable[[Any], None]] = {}

    @classmethod
    def inputs(cls) -> dict[str, In]:
        """Input ports by attribute name."""
        return {k: v for klass in reversed(cls.__mro__) for k, v in vars(klass).items() if isinstance(v, In)}

    @classmethod
    def outputs(cls) -> dict[str, Out]:
        """Output ports by attribute name."""
        return {k: v for klass in reversed(cls.__mro__) for k, v in vars(klass).items() if isinstance(v, Out)}

    def handler(self, port_name: str) -> Callable[[Any], None]:
        """The ``on_<port>`` method for an input port."""
        fn = getattr(self, f"on_{port_name}", None)
        if fn is None:
            raise TypeError(f"{type(self).__name__}: input port {port_name!r} has no handler on_{port_name}")
        return fn

    def connect(self, port_name: str, publisher: Callable[[Any], None]) -> None:
        """Called by a host: route an output port's messages to ``publisher``."""
        if port_name not in self.outputs():
            raise KeyError(f"{self.name}: no output port {port_name!r}")
        self._publishers[port_name] = publisher

    def on_start(self) -> None:
        """Called once after the host has connected the ports."""

    def on_timer(self, now_ns: int) -> None:
        """Called every ``timer_period_s`` with the host's clock (simulated in the local host)."""

    def on_shutdown(self) -> None:
        """Called once when the host stops; flush what must not be lost."""
