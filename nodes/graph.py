# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Node graphs from ROS 2 parameter files, shared by both hosts.

A parameter YAML maps node names to ``ros__parameters`` blocks, exactly as ``ros2 launch`` reads it
(``/**`` applies to every node). The local host builds one component per node name found in
:data:`COMPONENTS`; the launch files start the same executables with the same file.
"""

from __future__ import annotations

import importlib
import os
from pathlib import Path
from typing import Any

import yaml

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.component import Component, params_from_mapping
from tactile_field_ros_nodes.param_specs import ROS_OWN_PARAMETERS, is_ros_own

#: Node name -> "module:Class". Imported lazily so a graph only loads what it runs (torch is heavy).
COMPONENTS: dict[str, str] = {
    "camera": "tactile_field_ros_nodes.camera:CameraNode",
    "gelsight": "tactile_field_ros_nodes.gelsight:GelSightNode",
    "mocap_relay": "tactile_field_ros_nodes.mocap_relay:MocapRelayNode",
    "tactile_fusion": "tactile_field_ros_nodes.tactile_fusion:TactileFusionNode",
    "field_predictor": "tactile_field_ros_nodes.field_predictor:FieldPredictorNode",
    "planner": "tactile_field_ros_nodes.planner:PlannerNode",
}


def component_class(name: str) -> type[Component]:
    """The component class registered under a node name."""
    try:
        module_name, cls_name = COMPONENTS[name].split(":")
    except KeyError:
        raise ValidationError(f"unknown node {name!r}; known nodes: {sorted(COMPONENTS)}") from None
    return getattr(importlib.import_module(module_name), cls_name)


def load_parameter_file(path: str | os.PathLike[str]) -> dict[str, dict[str, Any]]:
    """Read a ROS 2 parameter YAML into {node name: parameters}, with ``/**`` merged into each node.

    The file is untrusted: its structure (a mapping of node names to ``ros__parameters`` mappings of
    parameter names) is checked here, so a wrong shape is one error naming the file and the key.
    """
    path = Path(path)
    if path.is_dir():
        raise IsADirectoryError(f"parameter file is a directory: {path}")
    if not path.is_file():
        raise FileNotFoundError(f"parameter file not found: {path}")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8")) or {}
    except UnicodeDecodeError as exc:
        raise ValidationError(f"{path}: not a text file (byte {exc.start} is not UTF-8)") from exc
    except yaml.YAMLError as exc:
        raise ValidationError(f"{path}: not valid YAML: {' '.join(str(exc).split())}") from exc
    except RecursionError:  # the parser recurses once per nesting level
        raise ValidationError(f"{path}: not valid YAML: nested too deeply to parse") from None
    if not isinstance(data, dict):
        raise ValidationError(f"{path}: expected a mapping of node names, got {type(data).__name__}")
    shared = _node_parameters(path, "/**", data["/**"]) if "/**" in data else {}
    nodes: dict[str, dict[str, Any]] = {}
    for name, block in data.items():
        if name == "/**":
            continue
        if not isinstance(name, str) or not name.strip("/"):
            raise ValidationError(f"{path}: node names must be non-empty strings, got {name!r}")
        node = name.lstrip("/")
        if node in nodes:
            raise ValidationError(f"{path}: node {node!r} is given twice")
        nodes[node] = {**shared, **_node_parameters(path, name, block)}
    return nodes


def _node_parameters(path: Path, name: str, block: Any) -> dict[str, Any]:
    """The ``ros__parameters`` mapping of one node's block, its shape checked."""
    if not isinstance(block, dict) or "ros__parameters" not in block:
        raise ValidationError(f"{path}: node {name!r} has no 'ros__parameters' block")
    values = block["ros__parameters"]
    if values is None:
        return {}
    if not isinstance(values, dict):
        raise ValidationError(f"{path}: node {name!r}: 'ros__parameters' must be a mapping of parameter names, "
                              f"got {type(values).__name__}")
    bad = [k for k in values if not isinstance(k, str)]
    if bad:
        raise ValidationError(f"{path}: node {name!r}: parameter names must be strings, got {bad[0]!r}")
    for key, value in values.items():
        if isinstance(value, list) and len({type(v) for v in value}) > 1:
            kinds = sorted({type(v).__name__ for v in value})
            raise ValidationError(f"{path}: node {name!r}: parameter {key!r}: a list mixing {' and '.join(kinds)} "
                                  f"(ROS 2 parameter files need one type per list: write 1.0 for 1)")
    return _without_ros_own(path, name, values)


def _without_ros_own(path: Path, name: str, values: dict[str, Any]) -> dict[str, Any]:
    """The node's own parameters: rclpy's (``use_sim_time`` ...) are checked and left out.

    Why: rclpy declares them on every node, so a file may set them for any node; the local host's
    clock is the recordings' anyway, so they change nothing there, but a wrong type is refused as
    rclpy refuses it.
    """
    for key in ROS_OWN_PARAMETERS:
        if key in values and not isinstance(values[key], bool):
            raise ValidationError(f"{path}: node {name!r}: parameter {key!r}: expected a bool, got {values[key]!r}")
    return {k: v for k, v in values.items() if not is_ros_own(k)}


def build_components(path: str | os.PathLike[str], overrides: dict[str, dict[str, Any]] | None = None,
                     only: list[str] | None = None) -> list[Component]:
    """Components for every node of a parameter file (or the ``only`` subset), parameters validated.

    A graph without nodes is refused: it would run, publish nothing and look like success.
    """
    nodes = load_parameter_file(path)
    for name, extra in (overrides or {}).items():
        nodes.setdefault(name, {}).update(extra)
    if only is not None:
        missing = [name for name in only if name not in nodes]
        if missing:
            raise ValidationError(f"{path}: no node(s) {missing} in the file; it has {sorted(nodes) or 'none'}")
    selected = [name for name in nodes if only is None or name in only]
    if not selected:
        raise ValidationError(f"{path}: selects no node; give at least one of {sorted(COMPONENTS)}")
    comps = []
    for name in selected:
        try:
            cls = component_class(name)
        except ValidationError as exc:
            raise ValidationError(f"{path}: {exc}") from exc
        try:
            comps.append(cls(params_from_mapping(cls.Params, nodes[name])))
        except ValidationError as exc:
            raise ValidationError(f"{path}: node {name!r}: {exc}") from exc
    return comps
