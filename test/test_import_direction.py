# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Imports point one way (DESIGN §2): ``nodes`` -> ``msg_adapters`` -> ``tactile_field_ros`` (the core).

The three rooms are the repository's three source folders; ``msg_adapters/`` and ``nodes/`` install as
``tactile_field_ros_msg_adapters`` and ``tactile_field_ros_nodes`` (setup.py), which is how code imports
them. The core never imports ROS, message types or an outer room; ``msg_adapters`` never imports
``nodes``. Inside ``nodes``, the command line sits on top of the offline jobs, and the jobs on top of
the components and hosts: ``nodes.cli`` -> ``nodes.jobs`` -> the rest of ``nodes``. Checked over every
import statement, function-level ones included (a lazy import breaks the rule as much as one at the top).
"""

from __future__ import annotations

import ast
from pathlib import Path

import pytest

from tactile_field_ros_nodes.share import PYTHON_PACKAGES

REPO_ROOT = Path(__file__).resolve().parents[1]
#: Room -> (source folder, installed module prefix), innermost first: each room may import those before
#: it, never those after it.
ROOMS = {
    "core": ("tactile_field_ros", "tactile_field_ros"),
    "msg_adapters": ("msg_adapters", "tactile_field_ros_msg_adapters"),
    "nodes": ("nodes", "tactile_field_ros_nodes"),
    "nodes.jobs": ("nodes/jobs", "tactile_field_ros_nodes.jobs"),
    "nodes.cli": ("nodes/cli", "tactile_field_ros_nodes.cli"),
}
ORDER = list(ROOMS)
#: ROS itself and the libraries that speak its formats: never imported by the core.
ROS_MODULES = {"rclpy", "rosbags", "rosidl_runtime_py", "rosbag2_py", "launch", "launch_ros", "ament_index_python",
               "builtin_interfaces", "std_msgs", "sensor_msgs", "geometry_msgs", "nav_msgs", "visualization_msgs",
               "tf2_msgs", "rcl_interfaces", "mcap", "mcap_ros2"}
#: The folders' own names: importable from a checkout's root, but a second copy of every module under
#: another name (two ``Component`` classes that are not the same class). Code uses the installed names.
FOLDER_NAMES = {"nodes", "msg_adapters"}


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
    """The innermost room whose installed prefix ``module`` starts with; None outside the package."""
    best = None
    for room, (_, prefix) in ROOMS.items():
        if module == prefix or module.startswith(prefix + "."):
            best = room  # later rooms are nested deeper (nodes.jobs inside nodes)
    return best


def forbidden(importer_room: str, module: str) -> bool:
    """Whether code in ``importer_room`` may not import ``module``."""
    if module.split(".")[0] in FOLDER_NAMES:
        return True
    if importer_room == "core" and module.split(".")[0] in ROS_MODULES:
        return True
    target = room_of(module)
    return target is not None and ORDER.index(target) > ORDER.index(importer_room)


def files_of(room: str) -> list[Path]:
    """The room's own files: its folder minus the rooms nested in it."""
    folder = REPO_ROOT / ROOMS[room][0]
    nested = [REPO_ROOT / f for r, (f, _) in ROOMS.items() if r != room and Path(f).is_relative_to(ROOMS[room][0])]
    return sorted(p for p in folder.rglob("*.py") if not any(p.is_relative_to(n) for n in nested))


def test_the_checker_sees_lazy_and_from_imports() -> None:
    tree = ast.parse("import os\ndef f():\n    from tactile_field_ros_nodes.share import PACKAGE\n"
                     "    import rclpy.node\n")
    assert imported_modules(tree) == [(1, "os"), (3, "tactile_field_ros_nodes.share"), (4, "rclpy.node")]


def test_the_rule_itself() -> None:
    assert forbidden("core", "rclpy.node") and forbidden("core", "tactile_field_ros_msg_adapters.registry")
    assert not forbidden("core", "tactile_field_ros.fusion.field")
    assert forbidden("msg_adapters", "tactile_field_ros_nodes.component")
    assert not forbidden("nodes", "tactile_field_ros_msg_adapters.registry") and not forbidden("nodes", "rclpy")
    assert forbidden("nodes", "tactile_field_ros_nodes.jobs.fuse")
    assert forbidden("nodes.jobs", "tactile_field_ros_nodes.cli")
    assert not forbidden("nodes.cli", "tactile_field_ros_nodes.jobs.demo")
    assert not forbidden("nodes.jobs", "tactile_field_ros_nodes.local_host")
    assert forbidden("nodes", "nodes.component") and forbidden("nodes.cli", "msg_adapters.registry")


def test_rooms_are_the_installed_packages() -> None:
    assert sorted({prefix.split(".")[0] for _, prefix in ROOMS.values()}) == sorted(PYTHON_PACKAGES)
    assert all((REPO_ROOT / folder / "__init__.py").is_file() for folder, _ in ROOMS.values())


@pytest.mark.parametrize("room", ORDER)
def test_imports_point_one_way(room: str) -> None:
    files = files_of(room)
    assert files, f"no Python files in the {room} room"
    wrong = [f"{path.relative_to(REPO_ROOT)}:{line}: imports {name}"
             for path in files
             for line, name in imported_modules(ast.parse(path.read_text(), str(path)))
             if forbidden(room, name)]
    assert not wrong, "\n".join(wrong)


@pytest.mark.parametrize("folder", ("launch", "test", "bench", "scripts"))
def test_nothing_imports_a_folder_name(folder: str) -> None:
    """Launch files, tests and benches use the installed names too (one copy of each module)."""
    wrong = [f"{path.relative_to(REPO_ROOT)}:{line}: imports {name}"
             for path in sorted((REPO_ROOT / folder).rglob("*.py"))
             for line, name in imported_modules(ast.parse(path.read_text(), str(path)))
             if name.split(".")[0] in FOLDER_NAMES]
    assert not wrong, "\n".join(wrong)
