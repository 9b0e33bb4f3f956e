# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Capture graph on a robot workstation: camera, GelSight, mocap relay and tactile fusion.

``ros2 launch tactile_field_ros capture.launch.py params:=/path/to/capture.yaml`` starts the four
nodes with one parameter file (the same file ``tactile-field run`` reads without ROS). Record with
``ros2 bag record -s mcap -a`` alongside.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

NODES = ("camera", "gelsight", "mocap_relay", "tactile_fusion")


def generate_launch_description() -> LaunchDescription:
    """Declare the params argument and one Node per capture component."""
    default = os.path.join(get_package_share_directory("tactile_field_ros"), "params", "capture.yaml")
    params = LaunchConfiguration("params")
    actions = [DeclareLaunchArgument("params", default_value=default, description="ROS 2 parameter YAML")]
    actions += [Node(package="tactile_field_ros", executable=name, name=name, parameters=[params], output="screen")
                for name in NODES]
    return LaunchDescription(actions)
