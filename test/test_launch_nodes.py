# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Launch tests of the rclpy host: real nodes, real DDS, run by ``colcon test`` on a ROS 2 Jazzy machine.

They start the ``planner`` executable with a parameter file, publish a field on
``tactile/predicted_field`` (latched) and wait for ``planner/path``; and start ``tactile_fusion`` and
check its declared parameters carry descriptions and ranges. Without rclpy the module is skipped
with the reason shown in the pytest summary.
"""

from __future__ import annotations

import pytest

rclpy = pytest.importorskip("rclpy", reason="rclpy is not installed: these launch tests need ROS 2 Jazzy "
                                            "(colcon test on a workstation)")
launch = pytest.importorskip("launch")
launch_ros = pytest.importorskip("launch_ros")
launch_testing = pytest.importorskip("launch_testing")

import time  # noqa: E402
import unittest  # noqa: E402

import numpy as np  # noqa: E402
from launch_ros.actions import Node  # noqa: E402

from msg_adapters import registry  # noqa: E402
from msg_adapters.typestore import msg_class  # noqa: E402
from nodes.rclpy_host import qos_profile  # noqa: E402
from tactile_field_ros.types import PlannedPath, VoxelGrid  # noqa: E402


@pytest.mark.launch_test
def generate_test_description():  # noqa: D103
    planner = Node(package="tactile_field_ros", executable="planner", name="planner",
                   parameters=[{"tau": 0.09, "time_limit": 0.5}])
    fusion = Node(package="tactile_field_ros", executable="tactile_fusion", name="tactile_fusion")
    return launch.LaunchDescription([planner, fusion, launch_testing.actions.ReadyToTest()])


class TestPlannerNode(unittest.TestCase):
    """The planner answers a latched field with a collision-free path."""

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
        typename = registry.default_typename(VoxelGrid)
        pub = self.node.create_publisher(msg_class(typename), "tactile/predicted_field", qos_profile("latched"))
        paths = []
        self.node.create_subscription(msg_class("nav_msgs/msg/Path"), "planner/path",
                                      lambda m: paths.append(registry.from_msg(m, "nav_msgs/msg/Path", PlannedPath)),
                                      qos_profile("reliable"))
        pub.publish(registry.to_msg(grid, typename))
        end = time.time() + 20
        while not paths and time.time() < end:
            rclpy.spin_once(self.node, timeout_sec=0.1)
        self.assertTrue(paths, "no path on planner/path within 20 s")
        self.assertTrue(np.all(grid.sample_nearest(paths[0].points) <= 0.09))

    def test_parameters_are_described_with_ranges(self) -> None:
        from rcl_interfaces.srv import DescribeParameters

        client = self.node.create_client(DescribeParameters, "/tactile_fusion/describe_parameters")
        self.assertTrue(client.wait_for_service(timeout_sec=20))
        future = client.call_async(DescribeParameters.Request(names=["radius"]))
        rclpy.spin_until_future_complete(self.node, future, timeout_sec=10)
        desc = future.result().descriptors[0]
        self.assertIn("radius", desc.description)
        self.assertEqual(len(desc.floating_point_range), 1)
