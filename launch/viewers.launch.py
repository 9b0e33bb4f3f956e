# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Viewers shared by the graph launch files: RViz 2 with the package's config, only when asked.

Included by ``capture``, ``inference`` and ``replay`` with their ``rviz`` argument. RViz is not part
of a minimal ROS 2 install, so nothing here looks ``rviz2`` up unless ``rviz:=true``.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.conditions import IfCondition
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

from tactile_field_ros_nodes.launch_nodes import PACKAGE, rviz_argument


def generate_launch_description() -> LaunchDescription:
    """The ``rviz`` argument and an ``rviz2`` node with ``rviz/tactile_field.rviz`` under its condition."""
    config = os.path.join(get_package_share_directory(PACKAGE), "rviz", "tactile_field.rviz")
    return LaunchDescription([
        rviz_argument(),
        Node(package="rviz2", executable="rviz2", name="rviz2", arguments=["-d", config], output="screen",
             condition=IfCondition(LaunchConfiguration("rviz"))),
    ])
