# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""launch_test: ``inference.launch.py`` on the synthetic camera: a latched predicted field and a path.

Run by ``test/test_launch_graphs.py`` with the ``launch_test`` command from the colcon install (pytest
does not collect this file). The graph reads the installed ``params/synthetic_inference.yaml``. A
subscriber created only after the field was published still receives it (transient local).
"""

import os
import time
import unittest
from collections.abc import Callable
from typing import Any

import launch_testing
import launch_testing.asserts
import numpy as np
import rclpy
from ament_index_python.packages import get_package_share_directory
from launch import LaunchDescription
from launch.actions import IncludeLaunchDescription
from launch.launch_description_sources import PythonLaunchDescriptionSource

from tactile_field_ros.types import PlannedPath, VoxelGrid
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.typestore import msg_class
from tactile_field_ros_nodes.field_predictor import FieldPredictorNode
from tactile_field_ros_nodes.planner import PlannerNode
from tactile_field_ros_nodes.rclpy_host import qos_profile

#: torch start-up and one prediction on a loaded 2-core machine, then planning.
DEADLINE_S = 150.0
LATE_DEADLINE_S = 20.0


def generate_test_description() -> LaunchDescription:
    """The package's inference launch file with its synthetic parameter file."""
    share = get_package_share_directory("tactile_field_ros")
    inference = IncludeLaunchDescription(
        PythonLaunchDescriptionSource(os.path.join(share, "launch", "inference.launch.py")),
        launch_arguments={"params": os.path.join(share, "params", "synthetic_inference.yaml")}.items())
    return LaunchDescription([inference, launch_testing.actions.ReadyToTest()])


def _spin_until(node: Any, done: Callable[[], object], deadline_s: float) -> None:
    end = time.monotonic() + deadline_s
    while not done() and time.monotonic() < end:
        rclpy.spin_once(node, timeout_sec=0.1)


class TestInferenceGraph(unittest.TestCase):
    """camera -> field_predictor -> planner over DDS."""

    @classmethod
    def setUpClass(cls) -> None:
        rclpy.init()
        cls.node = rclpy.create_node("inference_probe")

    @classmethod
    def tearDownClass(cls) -> None:
        cls.node.destroy_node()
        rclpy.shutdown()

    def _subscribe(self, port: Any, core_type: type, into: list) -> None:
        typename = port.ros_type or registry.default_typename(port.msg_type)
        self.node.create_subscription(msg_class(typename), port.topic,
                                      lambda m: into.append(registry.from_msg(m, typename, core_type)),
                                      qos_profile(port.qos))

    def test_field_then_path_then_a_late_subscriber(self) -> None:
        field_port = FieldPredictorNode.outputs()["field"]
        path_port = PlannerNode.outputs()["path"]
        fields: list[VoxelGrid] = []
        paths: list[PlannedPath] = []
        self._subscribe(field_port, VoxelGrid, fields)
        self._subscribe(path_port, PlannedPath, paths)
        _spin_until(self.node, lambda: fields and paths, DEADLINE_S)
        self.assertTrue(fields, f"no field on {field_port.topic} within {DEADLINE_S} s")
        self.assertTrue(paths, f"no path on {path_port.topic} within {DEADLINE_S} s")
        grid = fields[-1]
        self.assertEqual(grid.values.shape, (64, 64, 64))  # grid_size of synthetic_inference.yaml
        self.assertTrue(np.all(np.isfinite(grid.values)))
        self.assertGreater(len(paths[-1].points), 1)
        self.assertEqual(paths[-1].frame_id, grid.frame_id)

        late: list[VoxelGrid] = []
        self._subscribe(field_port, VoxelGrid, late)
        _spin_until(self.node, lambda: late, LATE_DEADLINE_S)
        self.assertTrue(late, "a subscriber created after the field was published did not receive it (not latched)")
        np.testing.assert_array_equal(late[-1].values, fields[-1].values)


@launch_testing.post_shutdown_test()
class TestStopsCleanly(unittest.TestCase):
    """camera, field_predictor and planner exit 0 when the launch stops them."""

    def test_exit_codes(self, proc_info: Any) -> None:
        launch_testing.asserts.assertExitCodes(proc_info)
