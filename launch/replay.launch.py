# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Replay a capture recording into the fusion graph: ``ros2 bag play`` + gelsight + tactile_fusion.

``ros2 launch tactile_field_ros replay.launch.py bag:=capture.mcap``. The gelsight node listens to
``gelsight/image_raw`` from the bag (parameter ``source: topic``).
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node


def generate_launch_description() -> LaunchDescription:
    """ros2 bag play of the recording plus the nodes that consume it."""
    default = os.path.join(get_package_share_directory("tactile_field_ros"), "params", "replay.yaml")
    params = LaunchConfiguration("params")
    return LaunchDescription([
        DeclareLaunchArgument("bag", description="MCAP recording to play"),
        DeclareLaunchArgument("params", default_value=default, description="ROS 2 parameter YAML"),
        ExecuteProcess(cmd=["ros2", "bag", "play", LaunchConfiguration("bag")], output="screen"),
        Node(package="tactile_field_ros", executable="gelsight", name="gelsight", parameters=[params]),
        Node(package="tactile_field_ros", executable="tactile_fusion", name="tactile_fusion", parameters=[params]),
    ])
