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

from nodes.component import Component, params_from_mapping
from tactile_field_ros.validation import ValidationError

#: Node name -> "module:Class". Imported lazily so a graph only loads what it runs (torch is heavy).
COMPONENTS: dict[str, str] = {
    "camera": "nodes.camera:CameraNode",
    "gelsight": "nodes.gelsight:GelSightNode",
    "mocap_relay": "nodes.mocap_relay:MocapRelayNode",
    "tactile_fusion": "nodes.tactile_fusion:TactileFusionNode",
    "field_predictor": "nodes.field_predictor:FieldPredictorNode",
    "planner": "nodes.planner:PlannerNode",
}


def component_class(name: str) -> type[Component]:
    """The component class registered under a node name."""
    try:
        module_name, cls_name = COMPONENTS[name].split(":")
    except KeyError:
        raise ValidationError(f"unknown node {name!r}; known nodes: {sorted(COMPONENTS)}") from None
    return getattr(importlib.import_module(module_name), cls_name)


def load_parameter_file(path: str | os.PathLike[str]) -> dict[str, dict[str, Any]]:
    """Read a ROS 2 parameter YAML into {node name: parameters}, with ``/**`` merged into each node."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"parameter file not found: {path}")
    try:
        data = yaml.safe_load(path.read_text()) or {}
    except yaml.YAMLError as exc:
        raise ValidationError(f"{path}: not valid YAML: {exc}") from exc
    if not isinstance(data, dict):
        raise ValidationError(f"{path}: expected a mapping of node names, got {type(data).__name__}")
    shared = (data.get("/**") or {}).get("ros__parameters", {}) or {}
    nodes: dict[str, dict[str, Any]] = {}
    for name, block in data.items():
        if name == "/**":
            continue
        if not isinstance(block, dict) or "ros__parameters" not in block:
            raise ValidationError(f"{path}: node {name!r} has no 'ros__parameters' block")
        nodes[name.lstrip("/")] = {**shared, **(block["ros__parameters"] or {})}
    return nodes


def build_components(path: str | os.PathLike[str], overrides: dict[str, dict[str, Any]] | None = None,
                     only: list[str] | None = None) -> list[Component]:
    """Components for every node of a parameter file (or the ``only`` subset), parameters validated."""
    nodes = load_parameter_file(path)
    for name, extra in (overrides or {}).items():
        nodes.setdefault(name, {}).update(extra)
    comps = []
    for name, values in nodes.items():
        if only is not None and name not in only:
            continue
        cls = component_class(name)
        try:
            params = params_from_mapping(cls.Params, values)
        except ValidationError as exc:
            raise ValidationError(f"{path}: node {name!r}: {exc}") from exc
        comps.append(cls(params))
    return comps
