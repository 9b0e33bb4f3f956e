# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""launch_test: ``replay.launch.py`` plays a synthetic capture into gelsight + tactile_fusion: a fused field.

Run by ``test/test_launch_graphs.py`` with the ``launch_test`` command from the colcon install (pytest
does not collect this file). Inputs come from the folder ``TACTILE_LAUNCH_INPUTS`` names: the capture
``capture.mcap`` (``tactile-field synth``), a GelSight calibration and the object's density grid.
"""

import os
import time
import unittest
from pathlib import Path
from typing import Any

import launch_testing
import launch_testing.asserts
import numpy as np
import rclpy
import yaml
from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource

from tactile_field_ros.types import VoxelGrid
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.typestore import msg_class
from tactile_field_ros_nodes.rclpy_host import qos_profile
from tactile_field_ros_nodes.tactile_fusion import TactileFusionNode

INPUTS = Path(os.environ.get("TACTILE_LAUNCH_INPUTS", "."))
FIELD_DEADLINE_S = 90.0


def generate_test_description() -> LaunchDescription:
    """The package's replay launch file on the test's capture, calibration and density."""
    share = get_package_share_directory("tactile_field_ros")
    replay = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(os.path.join(share, "launch", "replay.launch.py")),
        launch_arguments={"bag": str(INPUTS / "capture.mcap"),
                          "calibration": str(INPUTS / "gelsight_calibration.safetensors"),
                          "density": str(INPUTS / "object_density.npz")}.items())
    return LaunchDescription([replay, launch_testing.actions.ReadyToTest()])


def replay_params() -> dict:
    """The installed params/replay.yaml the launch file reads by default."""
    share = get_package_share_directory("tactile_field_ros")
    return yaml.safe_load(Path(share, "params", "replay.yaml").read_text())


class TestReplayFusesAField(unittest.TestCase):
    """The fused field arrives on the fusion node's latched field topic."""

    def test_fused_field(self) -> None:
        rclpy.init()
        node = rclpy.create_node("replay_probe")
        try:
            port = TactileFusionNode.outputs()["field"]
            typename = registry.default_typename(port.msg_type)
            fields: list[VoxelGrid] = []
            node.create_subscription(msg_class(typename), port.topic,
                                     lambda m: fields.append(registry.from_msg(m, typename, VoxelGrid)),
                                     qos_profile(port.qos))
            end = time.monotonic() + FIELD_DEADLINE_S
            while not fields and time.monotonic() < end:
                rclpy.spin_once(node, timeout_sec=0.1)
            self.assertTrue(fields, f"no field on {port.topic} within {FIELD_DEADLINE_S} s")
            grid = fields[-1]
            self.assertEqual(grid.frame_id, "object")
            size = replay_params()["tactile_fusion"]["ros__parameters"]["grid_size"]
            self.assertEqual(grid.values.shape, (size,) * 3)
            self.assertGreater(float(np.max(grid.values)), 0.05, "the fused field holds no pressure")
            self.assertGreater(int(np.count_nonzero(grid.values)), 0)
        finally:
            node.destroy_node()
            rclpy.shutdown()


@launch_testing.post_shutdown_test()
class TestStopsCleanly(unittest.TestCase):
    """Every process of the launch (bag play and both nodes) exits 0 when the launch stops."""

    def test_exit_codes(self, proc_info: Any) -> None:
        launch_testing.asserts.assertExitCodes(proc_info)
