# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Inference graph: camera -> field_predictor -> planner (tactile/predicted_field, planner/path).

``ros2 launch tactile_field_ros inference.launch.py params:=...``; other planners can subscribe to
``tactile/predicted_field`` (sensor_msgs/PointCloud2, latched) directly. ``rviz:=true`` opens RViz 2.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument
from launch.substitutions import LaunchConfiguration

from tactile_field_ros_nodes.launch_nodes import PACKAGE, component_node, rviz_argument, viewers

NODES = ("camera", "field_predictor", "planner")


def generate_launch_description() -> LaunchDescription:
    """Declare the arguments, one node per inference component and the viewers."""
    share = get_package_share_directory(PACKAGE)
    params = LaunchConfiguration("params")
    return LaunchDescription([
        DeclareLaunchArgument("params", default_value=os.path.join(share, "params", "inference.yaml"),
                              description="ROS 2 parameter YAML"),
        rviz_argument(),
        *(component_node(name, [params]) for name in NODES),
        viewers(share),
    ])
