# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""launch_test: the planner and tactile_fusion executables under real rclpy and DDS.

Run by ``test/test_launch_nodes.py`` with the ``launch_test`` command from the colcon install (pytest
does not collect this file). The planner, started with parameters, answers a latched field on
``tactile/predicted_field`` with a collision-free ``planner/path``; tactile_fusion declares its
parameters with descriptions and ranges.
"""

import time
import unittest
from typing import Any

import launch_testing
import launch_testing.asserts
import numpy as np
import rclpy
from launch import LaunchDescription
from launch_ros.actions import Node
from rcl_interfaces.srv import DescribeParameters

from tactile_field_ros.types import PlannedPath, VoxelGrid
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.typestore import msg_class
from tactile_field_ros_nodes.planner import PlannerNode
from tactile_field_ros_nodes.rclpy_host import qos_profile

TAU = 0.09
DEADLINE_S = 60.0


def generate_test_description() -> LaunchDescription:
    """The two installed executables, as ``ros2 run`` would start them."""
    planner = Node(package="tactile_field_ros", executable="planner", name="planner",
                   parameters=[{"tau": TAU, "time_limit": 0.5}])
    fusion = Node(package="tactile_field_ros", executable="tactile_fusion", name="tactile_fusion")
    return LaunchDescription([planner, fusion, launch_testing.actions.ReadyToTest()])


class TestNodes(unittest.TestCase):
    """Real nodes answering a probe node over DDS."""

    @classmethod
    def setUpClass(cls) -> None:
        rclpy.init()
        cls.node = rclpy.create_node("launch_test_probe")

    @classmethod
    def tearDownClass(cls) -> None:
        cls.node.destroy_node()
        rclpy.shutdown()

    def test_path_for_a_field(self) -> None:
        values = np.zeros((20, 20, 20), np.float32)
        values[7:13, 7:13, 7:13] = 1.0
        grid = VoxelGrid.unit_cube(values)
        field_port, path_port = PlannerNode.inputs()["field"], PlannerNode.outputs()["path"]
        field_type = registry.default_typename(VoxelGrid)
        path_type = registry.default_typename(PlannedPath)
        pub = self.node.create_publisher(msg_class(field_type), field_port.topic, qos_profile(field_port.qos))
        paths: list[PlannedPath] = []
        self.node.create_subscription(msg_class(path_type), path_port.topic,
                                      lambda m: paths.append(registry.from_msg(m, path_type, PlannedPath)),
                                      qos_profile(path_port.qos))
        pub.publish(registry.to_msg(grid, field_type))
        end = time.monotonic() + DEADLINE_S
        while not paths and time.monotonic() < end:
            rclpy.spin_once(self.node, timeout_sec=0.1)
        self.assertTrue(paths, f"no path on {path_port.topic} within {DEADLINE_S} s")
        self.assertTrue(np.all(grid.sample_nearest(paths[0].points) <= TAU))

    def test_parameters_are_described_with_ranges(self) -> None:
        client = self.node.create_client(DescribeParameters, "/tactile_fusion/describe_parameters")
        self.assertTrue(client.wait_for_service(timeout_sec=DEADLINE_S))
        future = client.call_async(DescribeParameters.Request(names=["radius"]))
        rclpy.spin_until_future_complete(self.node, future, timeout_sec=DEADLINE_S)
        desc = future.result().descriptors[0]
        self.assertIn("radius", desc.description)
        self.assertEqual(len(desc.floating_point_range), 1)


@launch_testing.post_shutdown_test()
class TestStopsCleanly(unittest.TestCase):
    """Both nodes exit 0 on the SIGINT that ends the launch."""

    def test_exit_codes(self, proc_info: Any) -> None:
        launch_testing.asserts.assertExitCodes(proc_info)
