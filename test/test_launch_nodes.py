# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The planner and tactile_fusion executables under real rclpy: ``test/launch/nodes_launch_test.py``.

The launch test runs with the ``launch_test`` command against a ``colcon build`` install (see
``launch_runner``): collected by pytest's launch_testing plugin instead, in the source tree, its
``Node(package="tactile_field_ros")`` actions cannot find the package (no install on the ament
index) and that plugin aborts pytest 9. Skipped with the reason where no ROS 2 Jazzy is found.
"""

from __future__ import annotations

from pathlib import Path

from launch_runner import run_launch_test


def test_planner_and_fusion_nodes(ros2_install: dict[str, str], tmp_path: Path) -> None:
    """A latched field in, a collision-free path out; parameters described with ranges; clean exits."""
    run_launch_test("nodes_launch_test.py", ros2_install, tmp_path, timeout_s=180)
