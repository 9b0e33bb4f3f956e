# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The rclpy host: one generic class that turns any component into an ``rclpy.node.Node``.

It is deliberately small and generic so that little can hide in the part that needs ROS:

- parameters are declared from the component's dataclass with their ROS type, range, description
  and read-only flag (``tactile_field_ros_nodes.param_specs``); the values a parameter file or ``-p`` gives are read
  from the node's overrides and validated by the same ``params_from_mapping`` the local host uses,
  so both hosts accept exactly the same files (an int for a float included);
- ``ros2 param set`` is validated with the same rules and applied to the component when the
  parameter is marked ``live``; the others are read-only and say so;
- each port becomes a publisher or subscription with the QoS its class asks for, messages are
  converted with ``tactile_field_ros_msg_adapters.registry``;
- subscriptions and timers share one guard (``tactile_field_ros_nodes.handler_policy``): bad input is dropped and
  counted, a bug is logged with its traceback, counted, and makes the node exit non-zero;
- SIGINT/SIGTERM (Ctrl-C, ``ros2 launch`` stopping) end the spin, the component's ``on_shutdown``
  still runs with the context alive (a final field can be published, a file flushed), exit 0.

rclpy is imported lazily, so this module can be imported (and its QoS mapping inspected) where ROS
is absent.
"""

from __future__ import annotations

import dataclasses
import signal
import sys
import threading
import traceback
from collections import Counter
from collections.abc import Callable, Sequence
from typing import Any

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.recording.errors import RecordingError
from tactile_field_ros_msg_adapters.typestore import msg_class
from tactile_field_ros_nodes.component import Component, params_from_mapping
from tactile_field_ros_nodes.handler_policy import is_input_error, reason
from tactile_field_ros_nodes.param_specs import ParamSpec, coerce, is_ros_own, param_specs, plain, ros_value

#: QoS of each port class (DESIGN §3): sensor streams are best effort, fields are latched.
QOS_SETTINGS: dict[str, dict[str, Any]] = {
    "sensor": {"depth": 5, "reliability": "best_effort", "durability": "volatile"},
    "reliable": {"depth": 10, "reliability": "reliable", "durability": "volatile"},
    "latched": {"depth": 1, "reliability": "reliable", "durability": "transient_local"},
}

#: How often the spin loop looks at the stop flag: the latency of Ctrl-C, and nothing else.
STOP_POLL_S = 0.1

#: Exit status of a node that refused to start (bad parameter, missing file, port in use).
EXIT_REFUSED = 2
#: Exit status of a node that ran, but in which a handler failed with a programming error.
EXIT_HANDLER_ERRORS = 1

#: What a refusal to start may be: bad parameters or data files, a device or port that cannot be opened.
STARTUP_INPUT_ERRORS: tuple[type[BaseException], ...] = (ValidationError, RecordingError, OSError)


def qos_profile(qos_class: str) -> Any:
    """The rclpy ``QoSProfile`` for a port's QoS class."""
    from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy

    s = QOS_SETTINGS[qos_class]
    return QoSProfile(
        history=HistoryPolicy.KEEP_LAST,
        depth=s["depth"],
        reliability=ReliabilityPolicy.BEST_EFFORT if s["reliability"] == "best_effort" else ReliabilityPolicy.RELIABLE,
        durability=(DurabilityPolicy.TRANSIENT_LOCAL if s["durability"] == "transient_local"
                    else DurabilityPolicy.VOLATILE),
    )


class _LoggerAdapter:
    """Gives a component the ``logging.Logger`` calls it uses, on top of an rclpy logger."""

    def __init__(self, ros_logger: Any) -> None:
        self._log = ros_logger

    def debug(self, msg: str, *args: Any) -> None:
        self._log.debug(msg % args if args else msg)

    def info(self, msg: str, *args: Any) -> None:
        self._log.info(msg % args if args else msg)

    def warning(self, msg: str, *args: Any) -> None:
        self._log.warning(msg % args if args else msg)

    def error(self, msg: str, *args: Any) -> None:
        self._log.error(msg % args if args else msg)


# ----------------------------------------------------------------------------------------------
# Parameters


def parameter_descriptors(params_cls: type) -> list[tuple[str, Any, dict[str, Any]]]:
    """(name, default, descriptor fields) for each parameter: what the node declares."""
    return [(s.name, s.default, {"description": s.ros_description, "low": s.low, "high": s.high,
                                 "type": s.type_name, "read_only": not s.live}) for s in param_specs(params_cls)]


def _descriptor(spec: ParamSpec) -> Any:
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor

    desc = ParameterDescriptor(type=spec.type_id, description=spec.ros_description, read_only=not spec.live)
    rng = spec.ros_range
    if rng is not None and isinstance(rng[0], float):
        desc.floating_point_range = [FloatingPointRange(from_value=rng[0], to_value=rng[1])]
    elif rng is not None:
        desc.integer_range = [IntegerRange(from_value=rng[0], to_value=rng[1])]
    if spec.choices:
        desc.additional_constraints = "one of: " + ", ".join(map(str, spec.choices))
    return desc


def _ros_parameter(spec: ParamSpec, value: Any) -> Any:
    from rclpy.parameter import Parameter

    return Parameter(spec.name, Parameter.Type(spec.type_id), ros_value(spec, value))


class ParameterBinding:
    """A parameter dataclass bound to one rclpy node: declared, validated, and changed live.

    Why not ``declare_parameter(name, default)``: rclpy infers the type from the default (an empty
    list becomes BYTE_ARRAY) and refuses an int for a double, which the local host takes. So the
    overrides are read first, widened and validated as the local host does, and each parameter is
    declared with its type from the dataclass.
    """

    def __init__(self, node: Any, params_cls: type) -> None:
        self.node = node
        self.params_cls = params_cls
        self.specs = {s.name: s for s in param_specs(params_cls)}
        self.params = self._from_overrides()
        self._pending: Any = None
        self._on_change: Callable[[Any], None] = lambda params: None

    def _from_overrides(self) -> Any:
        # rclpy keeps what the parameter files and -p gave for this node in _parameter_overrides
        # (node.py, Jazzy); there is no public getter, and reading them is what declare_parameter does.
        overrides = self.node._parameter_overrides
        values = {}
        for name, override in overrides.items():
            if is_ros_own(name):
                continue
            spec = self.specs.get(name)
            value = override.value if spec is None else _widen(spec, override.type_.value, override.value)
            values[name] = value
        params = params_from_mapping(self.params_cls, values)  # same refusals, same words as the local host
        for name, override in overrides.items():  # what the mapping cannot see: the ROS type itself
            if name in self.specs:
                coerce(self.specs[name], override.type_.value, override.value)
        return params

    def declare(self, on_change: Callable[[Any], None]) -> None:
        """Declare every parameter with its type and value, then take ``ros2 param set``.

        ``on_change(params)`` is called with the new parameters after each accepted change.
        """
        from rclpy.parameter import Parameter

        self._on_change = on_change

        specs = list(self.specs.values())
        for spec in specs:  # type first (a value would decide the type), writable while the values go in
            desc = _descriptor(spec)
            desc.read_only = False
            self.node.declare_parameter(spec.name, Parameter.Type(spec.type_id), desc, ignore_override=True)
        self.node.set_parameters([_ros_parameter(s, getattr(self.params, s.name)) for s in specs])
        for spec in specs:
            if not spec.live:
                self.node.set_descriptor(spec.name, _descriptor(spec))
        self.node.add_pre_set_parameters_callback(self._widen_request)
        self.node.add_on_set_parameters_callback(self._validate_request)
        self.node.add_post_set_parameters_callback(self._apply_request)

    def _widen_request(self, parameters: list[Any]) -> list[Any]:
        """``ros2 param set x 1`` for a double: make it 1.0, as a parameter file may write it."""
        out = []
        for p in parameters:
            spec = self.specs.get(p.name)
            if spec is not None and p.type_.value != spec.type_id:
                try:
                    p = _ros_parameter(spec, coerce(spec, p.type_.value, p.value))
                except ValidationError:
                    pass  # left as it is: the descriptor check refuses it with both types named
            out.append(p)
        return out

    def _validate_request(self, parameters: list[Any]) -> Any:
        from rcl_interfaces.msg import SetParametersResult

        ours = {p.name: p.value for p in parameters if p.name in self.specs}
        if not ours:
            return SetParametersResult(successful=True)
        current = {name: getattr(self.params, name) for name in self.specs}
        try:
            self._pending = params_from_mapping(self.params_cls, {**current, **{k: plain(v) for k, v in ours.items()}})
        except ValidationError as exc:
            return SetParametersResult(successful=False, reason=str(exc))
        return SetParametersResult(successful=True)

    def _apply_request(self, parameters: list[Any]) -> None:
        if self._pending is not None and any(p.name in self.specs for p in parameters):
            self.params, self._pending = self._pending, None
            self._on_change(self.params)


def _widen(spec: ParamSpec, type_id: int, value: Any) -> Any:
    """An override's value widened to the declared type where lossless, else as it came.

    A value left as it came is then refused by ``params_from_mapping``, in the local host's words.
    """
    try:
        return coerce(spec, type_id, value)
    except ValidationError:
        return plain(value)


# ----------------------------------------------------------------------------------------------
# Handlers


class HandlerGuard:
    """Runs handler and timer calls under the handler policy and counts what failed."""

    def __init__(self, logger: Any) -> None:
        self._log = logger
        self.dropped: Counter[tuple[str, str]] = Counter()
        self.errors: Counter[tuple[str, str]] = Counter()

    def call(self, where: str, fn: Callable[..., None], *args: Any) -> None:
        """``fn(*args)``; an exception is a drop (bad input) or an error (bug, traceback logged)."""
        try:
            fn(*args)
        except Exception as exc:  # noqa: BLE001 - classified below; a bug is logged with its traceback
            if is_input_error(exc):
                self.dropped[(where, reason(exc))] += 1
                self._log.warning(f"dropped message on {where}: {reason(exc)}: {exc}")
            else:
                self.errors[(where, reason(exc))] += 1
                self._log.error(f"bug in the handler of {where}: {reason(exc)}: {exc}\n"
                                + "".join(traceback.format_exception(exc)).rstrip())

    def summary(self) -> str:
        """One line: what was dropped and what failed."""
        return (f"dropped {sum(self.dropped.values())} message(s) {dict(self.dropped)}, "
                f"{sum(self.errors.values())} handler error(s) {dict(self.errors)}")


def make_node(component_cls: type[Component], node_name: str | None = None, **node_kwargs: Any) -> Any:
    """Build the rclpy node hosting ``component_cls`` (rclpy must be initialized).

    ``node_kwargs`` go to ``rclpy.node.Node`` (``context``, ``cli_args``, ``namespace`` ...).
    Raises ValidationError (bad parameters, missing files) before anything is published.
    """
    from rclpy.node import Node

    class ComponentNode(Node):
        """An rclpy node around one component."""

        def __init__(self) -> None:
            super().__init__(node_name or component_cls.name, **node_kwargs)
            self.parameters = ParameterBinding(self, component_cls.Params)
            self.component = component_cls(self.parameters.params, logger=_LoggerAdapter(self.get_logger()))
            self.parameters.declare(on_change=self._set_component_params)
            self.guard = HandlerGuard(self.get_logger())
            self._pubs = []
            for attr, port in component_cls.outputs().items():
                typename = port.ros_type or registry.default_typename(port.msg_type)
                pub = self.create_publisher(msg_class(typename), port.topic, qos_profile(port.qos))
                self._pubs.append(pub)
                self.component.connect(attr, lambda m, p=pub, t=typename: p.publish(registry.to_msg(m, t)))
            # Started before it subscribes: on_start may take seconds (fusion compiles its loops), and
            # a subscription seen in the graph tells publishers and bag players the node is listening.
            self.component.on_start()
            for attr, port in component_cls.inputs().items():
                typename = port.ros_type or registry.default_typename(port.msg_type)
                self.create_subscription(msg_class(typename), port.topic,
                                         self._callback(attr, port, typename), qos_profile(port.qos))
            period = self.component.timer_period_s  # may depend on parameters (a property)
            if period:
                self.create_timer(period, self._on_timer)
            self.get_logger().info(f"{component_cls.name} ready: {len(component_cls.inputs())} subscription(s), "
                                   f"{len(self._pubs)} publisher(s), timer {period or 'none'}")

        def _set_component_params(self, params: Any) -> None:
            old, self.component.params = self.component.params, params
            self.get_logger().info("parameters changed: " + ", ".join(
                f"{f.name}={getattr(params, f.name)!r}" for f in dataclasses.fields(params)
                if getattr(params, f.name) != getattr(old, f.name)))

        def _on_timer(self) -> None:
            self.guard.call("<timer>", self.component.on_timer, self.get_clock().now().nanoseconds)

        def _callback(self, attr: str, port: Any, typename: str) -> Callable[[Any], None]:
            handler = self.component.handler(attr)
            where = self.resolve_topic_name(port.topic)

            def convert_and_handle(msg: Any) -> None:
                handler(registry.from_msg(msg, typename, port.msg_type))

            return lambda msg: self.guard.call(where, convert_and_handle, msg)

        @property
        def handler_errors(self) -> int:
            """Handler and timer calls that failed with a programming error."""
            return sum(self.guard.errors.values())

        def shutdown(self) -> None:
            """Let the component flush (it may still publish, under the same guard), then report."""
            self.guard.call("<shutdown>", self.component.on_shutdown)
            level = self.get_logger().error if self.handler_errors else self.get_logger().info
            level(f"{component_cls.name} stopped: {self.guard.summary()}")

    return ComponentNode()


# ----------------------------------------------------------------------------------------------
# main()


def _refusal_line(exc: BaseException) -> str:
    """The first line of an error, without rcl's trailing source locations."""
    text = str(exc).strip().splitlines()[0] if str(exc).strip() else type(exc).__name__
    return text.split(", at /")[0]


def run_node(name: str, build: Callable[[], Any], argv: Sequence[str] | None = None) -> int:
    """``main()`` of a node executable: init, build, spin until SIGINT/SIGTERM, shut down, exit status.

    rclpy's own signal handlers would shut the context down on SIGINT before ``on_shutdown`` could
    publish a final message (and make ``spin`` raise ExternalShutdownException, exit 1), so they are
    not installed: the signal sets a flag that the spin loop checks every ``STOP_POLL_S``.
    ``build()`` returns a node with ``shutdown()`` and ``handler_errors``. Exit 0 when stopped
    cleanly, EXIT_REFUSED with one line on stderr when the node cannot start (bad parameter, missing
    file, busy port), EXIT_HANDLER_ERRORS when a handler failed with a bug while it ran.
    """
    try:
        import rclpy
        from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
        from rclpy.impl.implementation_singleton import rclpy_implementation
        from rclpy.signals import SignalHandlerOptions
    except ImportError:
        print(f"{name}: rclpy is not available. Source a ROS 2 Jazzy installation, "
              f"or run the pipeline without ROS via `tactile-field run`.", file=sys.stderr)
        return 1
    stop = threading.Event()
    for sig in (signal.SIGINT, signal.SIGTERM):
        signal.signal(sig, lambda *_: stop.set())
    try:
        rclpy.init(args=list(argv) if argv is not None else sys.argv,
                   signal_handler_options=SignalHandlerOptions.NO)
    except rclpy_implementation.RCLError as exc:  # bad --ros-args: a parameter file rcl cannot find or parse
        print(f"{name}: {_refusal_line(exc)}", file=sys.stderr)
        return EXIT_REFUSED
    node = None
    try:
        # what rclpy itself refuses in the command line or parameter files: a wrong type for one of
        # its own parameters (use_sim_time: 5), an invalid node name or namespace from a remap
        from rclpy.exceptions import (
            InvalidParameterTypeException,
            InvalidParameterValueException,
            NameValidationException,
        )

        refused = (*STARTUP_INPUT_ERRORS, InvalidParameterTypeException, InvalidParameterValueException,
                   NameValidationException)
        try:
            node = build()
        except refused as exc:
            print(f"{name}: {_refusal_line(exc)}", file=sys.stderr)
            return EXIT_REFUSED
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        try:
            while not stop.is_set() and rclpy.ok():
                executor.spin_once(timeout_sec=STOP_POLL_S)
        except ExternalShutdownException:
            pass  # the context was shut down from elsewhere: stop as for a signal
        finally:
            node.shutdown()
        return EXIT_HANDLER_ERRORS if node.handler_errors else 0
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()


def run_component(component_cls: type[Component], argv: Sequence[str] | None = None) -> int:
    """``main()`` of a component's executable (see :func:`run_node`)."""
    return run_node(component_cls.name, lambda: make_node(component_cls), argv)
