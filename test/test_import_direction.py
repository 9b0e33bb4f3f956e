# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Imports point one way (DESIGN §2): ``cli`` -> ``jobs`` -> ``nodes`` -> ``msg_adapters`` -> the core.

All rooms live inside the one ``tactile_field_ros`` package (so nothing generic is installed at the top
level); the core is everything else in it. The core never imports ROS, message types or an outer
room; each room imports only the rooms below it. Checked over every import statement, function-level
ones included (a lazy import breaks the rule as much as one at the top).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

PACKAGE_DIR = Path(__file__).resolve().parents[1] / "tactile_field_ros"
#: The outer rooms, innermost first: each may import those before it, never those after it.
ROOMS = ("msg_adapters", "nodes", "jobs", "cli")
#: ROS itself and the libraries that speak its formats: never imported by the core.
ROS_MODULES = {"rclpy", "rosbags", "rosidl_runtime_py", "rosbag2_py", "launch", "launch_ros", "ament_index_python",
               "builtin_interfaces", "std_msgs", "sensor_msgs", "geometry_msgs", "nav_msgs", "visualization_msgs",
               "tf2_msgs", "rcl_interfaces", "mcap", "mcap_ros2"}


def imported_modules(tree: ast.AST) -> list[tuple[int, str]]:
    """(line, absolute module name) of every import in ``tree``; relative imports stay in their package."""
    found = []
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found += [(node.lineno, alias.name) for alias in node.names]
        elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
            found.append((node.lineno, node.module))
    return found


def room_of(module: str) -> str | None:
    """The room a ``tactile_field_ros.*`` module belongs to ("core" for the rest); None outside the package."""
    parts = module.split(".")
    if parts[0] != "tactile_field_ros":
        return None
    return parts[1] if len(parts) > 1 and parts[1] in ROOMS else "core"


def forbidden(importer_room: str, module: str) -> bool:
    """Whether code in ``importer_room`` may not import ``module``."""
    target = room_of(module)
    if importer_room == "core":
        return module.split(".")[0] in ROS_MODULES or target not in (None, "core")
    if target is None or target == "core":
        return False
    return ROOMS.index(target) > ROOMS.index(importer_room)


def files_of(room: str) -> list[Path]:
    if room != "core":
        return sorted((PACKAGE_DIR / room).rglob("*.py"))
    return sorted(p for p in PACKAGE_DIR.rglob("*.py") if p.relative_to(PACKAGE_DIR).parts[0] not in ROOMS)


def test_the_checker_sees_lazy_and_from_imports() -> None:
    tree = ast.parse("import os\ndef f():\n    from tactile_field_ros.nodes.share import PACKAGE\n"
                     "    import rclpy.node\n")
    assert imported_modules(tree) == [(1, "os"), (3, "tactile_field_ros.nodes.share"), (4, "rclpy.node")]


def test_the_rule_itself() -> None:
    assert forbidden("core", "rclpy.node") and forbidden("core", "tactile_field_ros.msg_adapters.registry")
    assert not forbidden("core", "tactile_field_ros.fusion.field")
    assert forbidden("msg_adapters", "tactile_field_ros.nodes.component")
    assert not forbidden("nodes", "tactile_field_ros.msg_adapters.registry") and not forbidden("nodes", "rclpy")
    assert forbidden("nodes", "tactile_field_ros.jobs.fuse") and forbidden("jobs", "tactile_field_ros.cli")
    assert not forbidden("cli", "tactile_field_ros.jobs.demo")


@pytest.mark.parametrize("room", ("core", *ROOMS))
def test_imports_point_one_way(room: str) -> None:
    files = files_of(room)
    assert files, f"no Python files in the {room} room"
    wrong = [f"{path.relative_to(PACKAGE_DIR.parent)}:{line}: imports {name}"
             for path in files
             for line, name in imported_modules(ast.parse(path.read_text(), str(path)))
             if forbidden(room, name)]
    assert not wrong, "\n".join(wrong)


def test_nothing_generic_at_the_top_level() -> None:
    """The repository root holds one Python package; the rooms are its subpackages."""
    top = sorted(p.name for p in PACKAGE_DIR.parent.iterdir() if (p / "__init__.py").is_file())
    assert top == ["tactile_field_ros"], top
