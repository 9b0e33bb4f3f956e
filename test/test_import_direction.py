# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Imports point one way (DESIGN §2): ``nodes`` -> ``msg_adapters`` -> ``tactile_field_ros``.

The core never imports ROS, message types, the adapters or the nodes, and the adapters never import
the nodes: checked over every import statement of the three packages, function-level ones included
(a lazy import breaks the rule as much as one at the top).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
#: Each package and what it may not import (the rooms above it, and for the core: ROS itself).
FORBIDDEN: dict[str, set[str]] = {
    "tactile_field_ros": {"msg_adapters", "nodes", "rclpy", "rosbags", "rosidl_runtime_py", "rosbag2_py",
                          "launch", "launch_ros", "ament_index_python", "builtin_interfaces", "std_msgs",
                          "sensor_msgs", "geometry_msgs", "nav_msgs", "visualization_msgs", "tf2_msgs",
                          "rcl_interfaces", "mcap", "mcap_ros2"},
    "msg_adapters": {"nodes"},
}


def imported_modules(tree: ast.AST) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in ``tree``; relative imports stay in their package."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module))
    return found


def test_the_checker_sees_lazy_and_from_imports() -> None:
    tree = ast.parse("import os\ndef f():\n    from nodes.share import PACKAGE\n    import rclpy.node\n")
    assert imported_modules(tree) == [(1, "os"), (3, "nodes.share"), (4, "rclpy.node")]


@pytest.mark.parametrize("package", sorted(FORBIDDEN))
def test_imports_point_one_way(package: str) -> None:
    files = sorted((REPO_ROOT / package).rglob("*.py"))
    assert files, f"no Python files under {package}/"
    wrong = [f"{path.relative_to(REPO_ROOT)}:{line}: imports {name}"
             for path in files
             for line, name in imported_modules(ast.parse(path.read_text(), str(path)))
             if name.split(".")[0] in FORBIDDEN[package]]
    assert not wrong, "\n".join(wrong)
