# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What the package's launch files share: component nodes stopped patiently, and the viewers.

Imported by ``launch/*.launch.py`` from the installed package, so the three graphs start their nodes
the same way and the stop timeout has one home.
"""

from __future__ import annotations

import os
from typing import Any

from tactile_field_ros_nodes.share import PACKAGE

__all__ = ["PACKAGE", "SIGTERM_TIMEOUT_S", "component_node", "rviz_argument", "viewers"]

#: Seconds a node may take to exit after SIGINT before launch escalates to SIGTERM (launch's default
#: is 5). A node first finishes the callback it is in, and a synthetic 640x480 render or a CPU
#: prediction takes seconds; torch then takes seconds to unload, more on a loaded machine.
#: Escalating would turn a clean stop into "process has died".
SIGTERM_TIMEOUT_S = 20


def component_node(name: str, parameters: list[Any], **options: Any) -> Any:
    """A launch_ros Node running the executable ``name`` under its own name (``options``: e.g. a condition)."""
    from launch_ros.actions import Node

    return Node(package=PACKAGE, executable=name, name=name, parameters=parameters, output="screen",
                sigterm_timeout=str(SIGTERM_TIMEOUT_S), **options)


def rviz_argument() -> Any:
    """The ``rviz`` argument every graph launch file declares (forwarded to viewers.launch.py)."""
    from launch.actions import DeclareLaunchArgument

    return DeclareLaunchArgument("rviz", default_value="false", description="start RViz 2 with the package's config")


def viewers(share: str) -> Any:
    """viewers.launch.py with this launch's ``rviz`` argument."""
    from launch.actions import IncludeLaunchDescription
    from launch.launch_description_sources import PythonLaunchDescriptionSource
    from launch.substitutions import LaunchConfiguration

    return IncludeLaunchDescription(PythonLaunchDescriptionSource(os.path.join(share, "launch", "viewers.launch.py")),
                                    launch_arguments={"rviz": LaunchConfiguration("rviz")}.items())
