# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The rclpy host: one generic class that turns any component into an ``rclpy.node.Node``.

It is deliberately small and generic so that little can hide in the part that cannot be tested
without ROS: parameters are declared from the component's dataclass (description and range go into
the ``ParameterDescriptor``), each port becomes a publisher or subscription with the QoS its class
asks for, and messages are converted with ``msg_adapters.registry``. rclpy is imported lazily, so
this module can be imported (and its QoS/parameter mapping inspected) where ROS is absent.
"""

from __future__ import annotations

import dataclasses
import sys
from collections.abc import Sequence
from typing import Any

from msg_adapters import registry
from msg_adapters.typestore import msg_class
from nodes.component import Component, params_from_mapping

#: QoS of each port class (DESIGN §3): sensor streams are best effort, fields are latched.
QOS_SETTINGS: dict[str, dict[str, Any]] = {
    "sensor": {"depth": 5, "reliability": "best_effort", "durability": "volatile"},
    "reliable": {"depth": 10, "reliability": "reliable", "durability": "volatile"},
    "latched": {"depth": 1, "reliability": "reliable", "durability": "transient_local"},
}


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


def parameter_descriptors(params_cls: type) -> list[tuple[str, Any, dict[str, Any]]]:
    """(name, default, descriptor fields) for each parameter: what the node declares."""
    out = []
    for f in dataclasses.fields(params_cls):
        default = f.default if f.default is not dataclasses.MISSING else f.default_factory()  # type: ignore[misc]
        if isinstance(default, tuple):
            default = list(default)
        meta = {"description": f.metadata.get("description", ""), "low": f.metadata.get("low"),
                "high": f.metadata.get("high")}
        out.append((f.name, default, meta))
    return out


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


def make_node(component_cls: type[Component], node_name: str | None = None) -> Any:
    """Build the rclpy node hosting ``component_cls`` (rclpy must be initialized)."""
    from rcl_interfaces.msg import FloatingPointRange, IntegerRange, ParameterDescriptor
    from rclpy.node import Node

    class ComponentNode(Node):
        """An rclpy node around one component."""

        def __init__(self) -> None:
            super().__init__(node_name or component_cls.name)
            values = {}
            for name, default, meta in parameter_descriptors(component_cls.Params):
                desc = ParameterDescriptor(description=meta["description"])
                if meta["low"] is not None and meta["high"] is not None:
                    if isinstance(default, float):
                        desc.floating_point_range = [FloatingPointRange(from_value=float(meta["low"]),
                                                                        to_value=float(meta["high"]))]
                    elif isinstance(default, int) and not isinstance(default, bool):
                        desc.integer_range = [IntegerRange(from_value=int(meta["low"]), to_value=int(meta["high"]))]
                values[name] = self.declare_parameter(name, default, desc).value
            params = params_from_mapping(component_cls.Params, values)
            self.component = component_cls(params, logger=_LoggerAdapter(self.get_logger()))
            self.dropped = 0
            self._pubs = []
            for attr, port in component_cls.outputs().items():
                typename = port.ros_type or registry.default_typename(port.msg_type)
                pub = self.create_publisher(msg_class(typename), port.topic, qos_profile(port.qos))
                self._pubs.append(pub)
                self.component.connect(attr, lambda m, p=pub, t=typename: p.publish(registry.to_msg(m, t)))
            for attr, port in component_cls.inputs().items():
                typename = port.ros_type or registry.default_typename(port.msg_type)
                self.create_subscription(msg_class(typename), port.topic,
                                         self._callback(attr, port, typename), qos_profile(port.qos))
            period = self.component.timer_period_s  # may depend on parameters (a property)
            if period:
                self.create_timer(period,
                                  lambda: self.component.on_timer(self.get_clock().now().nanoseconds))
            self.component.on_start()

        def _callback(self, attr: str, port: Any, typename: str) -> Any:
            handler = self.component.handler(attr)

            def callback(msg: Any) -> None:
                try:
                    handler(registry.from_msg(msg, typename, port.msg_type))
                except Exception as exc:  # noqa: BLE001 - drop, count, log one line, keep running
                    self.dropped += 1
                    self.get_logger().warning(f"dropped message on {port.topic}: {type(exc).__name__}: {exc}")

            return callback

    return ComponentNode()


def run_component(component_cls: type[Component], argv: Sequence[str] | None = None) -> int:
    """``main()`` of a node executable: init rclpy, spin the component's node, shut down cleanly."""
    try:
        import rclpy
    except ImportError:
        print(f"{component_cls.name}: rclpy is not available. Source a ROS 2 Jazzy installation, "
              f"or run the pipeline without ROS via `tactile-field run`.", file=sys.stderr)
        return 1
    rclpy.init(args=list(argv) if argv is not None else sys.argv)
    node = None
    try:
        node = make_node(component_cls)
        rclpy.spin(node)
    except KeyboardInterrupt:
        pass
    finally:
        if node is not None:
            node.component.on_shutdown()
            node.destroy_node()
        if rclpy.ok():
            rclpy.shutdown()
    return 0
