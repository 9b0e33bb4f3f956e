# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Inference graph: camera -> field_predictor -> planner (tactile/predicted_field, planner/path).

``ros2 launch tactile_field_ros inference.launch.py params:=...``; other planners can subscribe to
``tactile/predicted_field`` (sensor_msgs/PointCloud2, latched) directly. ``rviz:=true`` opens RViz 2.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = "tactile_field_ros"
NODES = ("camera", "field_predictor", "planner")
#: Seconds a node may take to exit after SIGINT before launch escalates to SIGTERM (launch's default: 5).
#: The predictor's interpreter takes seconds to unload torch after it has stopped cleanly, more on a
#: loaded machine; escalating would report a clean stop as "process has died".
SIGTERM_TIMEOUT_S = {"field_predictor": "20"}


def generate_launch_description() -> LaunchDescription:
    """Declare the arguments, one Node per inference component and the viewers."""
    share = get_package_share_directory(PACKAGE)
    params = LaunchConfiguration("params")
    actions = [
        DeclareLaunchArgument("params", default_value=os.path.join(share, "params", "inference.yaml"),
                              description="ROS 2 parameter YAML"),
        DeclareLaunchArgument("rviz", default_value="false", description="start RViz 2 with the package's config"),
    ]
    actions += [Node(package=PACKAGE, executable=name, name=name, parameters=[params], output="screen",
                     sigterm_timeout=SIGTERM_TIMEOUT_S.get(name, "5"))
                for name in NODES]
    actions.append(IncludeLaunchDescription(
        PythonLaunchDescriptionSource(os.path.join(share, "launch", "viewers.launch.py")),
        launch_arguments={"rviz": LaunchConfiguration("rviz")}.items()))
    return LaunchDescription(actions)
