# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Inference graph: camera -> field_predictor -> planner (tactile/predicted_field, planner/path).

``ros2 launch tactile_field_ros inference.launch.py params:=...``; other planners can subscribe to
``tactile/predicted_field`` (sensor_msgs/PointCloud2, latched) directly.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

NODES = ("camera", "field_predictor", "planner")


def generate_launch_description() -> LaunchDescription:
    """Declare the params argument and one Node per inference component."""
    default = os.path.join(get_package_share_directory("tactile_field_ros"), "params", "inference.yaml")
    params = LaunchConfiguration("params")
    actions = [DeclareLaunchArgument("params", default_value=default, description="ROS 2 parameter YAML")]
    actions += [Node(package="tactile_field_ros", executable=name, name=name, parameters=[params], output="screen")
                for name in NODES]
    return LaunchDescription(actions)
