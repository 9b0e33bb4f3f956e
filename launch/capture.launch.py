# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Capture graph on a robot workstation: camera, GelSight, mocap relay and tactile fusion.

``ros2 launch tactile_field_ros capture.launch.py params:=/path/to/capture.yaml`` starts the four
nodes with one parameter file (the same file ``tactile-field run`` reads without ROS).
``record:=capture.mcap`` adds the package's recorder (every topic, as ``ros2 bag record -s mcap -a``
writes it); ``rviz:=true`` opens RViz 2 on the graph.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import DeclareLaunchArgument, IncludeLaunchDescription
from launch.conditions import LaunchConfigurationNotEquals
from launch.launch_description_sources import PythonLaunchDescriptionSource
from launch.substitutions import LaunchConfiguration
from launch_ros.actions import Node

PACKAGE = "tactile_field_ros"
NODES = ("camera", "gelsight", "mocap_relay", "tactile_fusion")


def generate_launch_description() -> LaunchDescription:
    """Declare the arguments, one Node per capture component, the optional recorder and viewers."""
    share = get_package_share_directory(PACKAGE)
    params = LaunchConfiguration("params")
    record = LaunchConfiguration("record")
    actions = [
        DeclareLaunchArgument("params", default_value=os.path.join(share, "params", "capture.yaml"),
                              description="ROS 2 parameter YAML"),
        DeclareLaunchArgument("record", default_value="", description="MCAP file to record every topic to "
                                                                      "(empty: no recorder)"),
        DeclareLaunchArgument("rviz", default_value="false", description="start RViz 2 with the package's config"),
    ]
    actions += [Node(package=PACKAGE, executable=name, name=name, parameters=[params], output="screen")
                for name in NODES]
    actions.append(Node(package=PACKAGE, executable="recorder", name="recorder", parameters=[{"path": record}],
                        output="screen", condition=LaunchConfigurationNotEquals("record", "")))
    actions.append(IncludeLaunchDescription(
        PythonLaunchDescriptionSource(os.path.join(share, "launch", "viewers.launch.py")),
        launch_arguments={"rviz": LaunchConfiguration("rviz")}.items()))
    return LaunchDescription(actions)
