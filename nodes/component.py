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

import dataclasses
import logging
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


def validate_params(params: Any) -> None:
    """Check each field against its declared type, range and choices; name the offending parameter."""
    cls_name = type(params).__name__
    for f in dataclasses.fields(params):
        value = getattr(params, f.name)
        default = f.default if f.default is not dataclasses.MISSING else None
        if isinstance(default, bool) and not isinstance(value, bool):
            raise ValidationError(f"parameter {f.name!r} of {cls_name}: expected a bool, got {value!r}")
        if isinstance(default, float) and (isinstance(value, bool) or not isinstance(value, int | float)):
            raise ValidationError(f"parameter {f.name!r} of {cls_name}: expected a number, got {value!r}")
        if isinstance(default, int) and not isinstance(default, bool) and (
            isinstance(value, bool) or not isinstance(value, int)
        ):
            raise ValidationError(f"parameter {f.name!r} of {cls_name}: expected an integer, got {value!r}")
        if isinstance(default, str) and not isinstance(value, str):
            raise ValidationError(f"parameter {f.name!r} of {cls_name}: expected a string, got {value!r}")
        low, high, choices = f.metadata.get("low"), f.metadata.get("high"), f.metadata.get("choices")
        if low is not None and value < low or high is not None and value > high:
            raise ValidationError(
                f"parameter {f.name!r} of {cls_name}: {value!r} is outside [{low}, {high}]"
            )
        if choices is not None and value not in choices:
            raise ValidationError(f"parameter {f.name!r} of {cls_name}: {value!r} is not one of {list(choices)}")


def params_from_mapping(params_cls: type, values: Mapping[str, Any] | None) -> Any:
    """Build and validate a parameter dataclass from a mapping (e.g. a YAML ``ros__parameters`` block).

    Integers are accepted for float parameters (YAML writes ``1`` for ``1.0``); unknown keys are
    refused so a typo in a parameter file does not silently keep the default.
    """
    values = dict(values or {})
    known = {f.name: f for f in dataclasses.fields(params_cls)}
    unknown = sorted(set(values) - set(known))
    if unknown:
        raise ValidationError(f"{params_cls.__name__}: unknown parameter(s) {unknown}; known: {sorted(known)}")
    for key, value in list(values.items()):
        default = known[key].default
        if isinstance(default, float) and isinstance(value, int) and not isinstance(value, bool):
            values[key] = float(value)
        if isinstance(default, tuple) and isinstance(value, list):
            values[key] = tuple(value)
    instance = params_cls(**values)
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
