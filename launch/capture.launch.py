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
from launch.actions import DeclareLaunchArgument
from launch.conditions import LaunchConfigurationNotEquals
from launch.substitutions import LaunchConfiguration

from tactile_field_ros_nodes.launch_nodes import PACKAGE, component_node, rviz_argument, viewers

NODES = ("camera", "gelsight", "mocap_relay", "tactile_fusion")


def generate_launch_description() -> LaunchDescription:
    """Declare the arguments, one node per capture component, the optional recorder and the viewers."""
    share = get_package_share_directory(PACKAGE)
    params = LaunchConfiguration("params")
    recorder = component_node("recorder", [{"path": LaunchConfiguration("record")}],
                              condition=LaunchConfigurationNotEquals("record", ""))
    return LaunchDescription([
        DeclareLaunchArgument("params", default_value=os.path.join(share, "params", "capture.yaml"),
                              description="ROS 2 parameter YAML"),
        DeclareLaunchArgument("record", default_value="",
                              description="MCAP file to record every topic to (empty: no recorder)"),
        rviz_argument(),
        *(component_node(name, [params]) for name in NODES),
        recorder,
        viewers(share),
    ])
