# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Replay a capture recording into the fusion graph: ``ros2 bag play`` + gelsight + tactile_fusion.

``ros2 launch tactile_field_ros replay.launch.py bag:=capture.mcap calibration:=gelsight.safetensors
density:=object_density.npz``. The gelsight node estimates pressure for ``gelsight/image_raw`` from the
bag (parameter ``source: topic``), tactile_fusion publishes the field on ``tactile/field`` (latched).
``calibration`` and ``density``, when given, replace the parameter file's ``calibration_file`` and
``density_file``; a node whose file does not exist stops at start with one line naming it.
"""

import os

from ament_index_python.packages import get_package_share_directory
from launch import LaunchContext, LaunchDescription
from launch.actions import DeclareLaunchArgument, ExecuteProcess, OpaqueFunction
from launch.substitutions import LaunchConfiguration

from tactile_field_ros_nodes.launch_nodes import PACKAGE, component_node, rviz_argument, viewers

#: Launch argument -> (node, parameter) it sets when not empty.
FILE_ARGUMENTS = {
    "calibration": ("gelsight", "calibration_file"),
    "density": ("tactile_fusion", "density_file"),
}


def _nodes(context: LaunchContext) -> list:
    """The gelsight and tactile_fusion nodes with the parameter file and the file arguments given."""
    params = LaunchConfiguration("params").perform(context)
    overrides: dict[str, dict[str, str]] = {"gelsight": {}, "tactile_fusion": {}}
    for argument, (node, parameter) in FILE_ARGUMENTS.items():
        value = LaunchConfiguration(argument).perform(context)
        if value:
            overrides[node][parameter] = os.path.abspath(value)
    return [component_node(name, [params, extra]) for name, extra in overrides.items()]


def generate_launch_description() -> LaunchDescription:
    """ros2 bag play of the recording, the nodes that consume it and the viewers."""
    share = get_package_share_directory(PACKAGE)
    return LaunchDescription([
        DeclareLaunchArgument("bag", description="MCAP recording (or rosbag2 directory) to play"),
        DeclareLaunchArgument("params", default_value=os.path.join(share, "params", "replay.yaml"),
                              description="ROS 2 parameter YAML"),
        DeclareLaunchArgument("calibration", default_value="",
                              description="GelSight calibration (tactile-field calibrate-gelsight); "
                                          "empty: the parameter file's calibration_file"),
        DeclareLaunchArgument("density", default_value="",
                              description="geometry density grid .npz; empty: the parameter file's density_file"),
        DeclareLaunchArgument("rate", default_value="1.0", description="ros2 bag play rate"),
        rviz_argument(),
        OpaqueFunction(function=_nodes),
        ExecuteProcess(cmd=["ros2", "bag", "play", LaunchConfiguration("bag"), "--rate", LaunchConfiguration("rate")],
                       output="screen"),
        viewers(share),
    ])
