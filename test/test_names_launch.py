# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Launch's namespace and remappings: the installed planner under ``ros2 launch`` and the local host agree.

``launch_ros`` hands a Node's ``namespace`` and ``remappings`` to the process as ``--ros-args -r``
rules; rcl resolves them. The local host, given the same rules, must wire the same topics.
"""

from __future__ import annotations

import time

from ros2_support import RosProcess, run_bounded

from tactile_field_ros_nodes.local_host import LocalHost
from tactile_field_ros_nodes.planner import PlannerNode

LAUNCH = '''
from launch import LaunchDescription
from launch_ros.actions import Node


def generate_launch_description():
    return LaunchDescription([Node(package="tactile_field_ros", executable="planner", namespace="robot",
                                   remappings=[("tactile/predicted_field", "/tactile/field"),
                                               ("planner/path", "~/plan")])])
'''
#: The same graph as rules for the local host (launch's namespace is an __ns rule).
RULES = ["__ns:=/robot", "tactile/predicted_field:=/tactile/field", "planner/path:=~/plan"]
_INFRA = ("/parameter_events", "/rosout")


def _node_topics(env: dict[str, str], node: str) -> set[str]:
    """Publisher and subscriber topics ``ros2 node info`` lists for ``node`` (infrastructure left out)."""
    done = run_bounded(["ros2", "node", "info", node, "--no-daemon"], env, timeout_s=60)
    topics, section = set(), None
    for line in done.output.splitlines():
        if line.strip().endswith(":") and not line.startswith("    "):
            section = line.strip()[:-1]
        elif section in ("Subscribers", "Publishers") and line.startswith("    /"):
            name = line.strip().split(":")[0]
            if name not in _INFRA:
                topics.add(name)
    return topics


def test_launch_namespace_and_remappings_match_the_local_host(ros2_install, tmp_path):
    expected = set(LocalHost([PlannerNode()], remap=RULES).topic_types())
    assert expected == {"/tactile/field", "/robot/planner/goal", "/robot/planner/plan", "/robot/tactile/superlevel"}
    launch_file = tmp_path / "names.launch.py"
    launch_file.write_text(LAUNCH)
    with RosProcess(["ros2", "launch", str(launch_file)], ros2_install, log_path=tmp_path / "launch.log") as proc:
        assert proc.wait_for_output("planner ready", 90), proc.output_so_far()[-3000:]
        deadline, seen = time.monotonic() + 60, set()
        while time.monotonic() < deadline and seen != expected:
            seen = _node_topics(ros2_install, "/robot/planner")
            time.sleep(0.5)
        assert seen == expected, f"ros2 node info: {seen}\nlaunch output:\n{proc.output_so_far()[-2000:]}"
        result = proc.stop()
    assert result.returncode == 0, result.output[-2000:]
