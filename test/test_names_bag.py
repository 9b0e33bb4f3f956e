# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A bag recorded by the real ``ros2 bag record -s mcap`` replays into the planner with ``tactile-field replay``.

rosbag2 stores fully qualified names (``/tactile/predicted_field``, or ``/robot/...`` for a graph in
a namespace); the local host resolves its ports as rcl does, so the planner gets the field and plans.
The graph publishing our topics is a real rclpy process; everything runs on loopback, bounded.
"""

from __future__ import annotations

import re
import sys
import textwrap
from pathlib import Path

import pytest
from ros2_support import RosProcess, run_bounded

from tactile_field_ros_msg_adapters.recording import open_recording

#: A publisher of the field and goal topics the planner takes, as field_predictor would publish them.
PUBLISHER = textwrap.dedent("""
    import sys, time
    import numpy as np
    import rclpy
    from tactile_field_ros_msg_adapters import registry
    from tactile_field_ros_msg_adapters.typestore import msg_class
    from tactile_field_ros_nodes.rclpy_host import qos_profile
    from tactile_field_ros.geometry import Pose
    from tactile_field_ros.planning.scenes import synthetic_field
    from tactile_field_ros.types import PoseSample

    rclpy.init(args=sys.argv)
    node = rclpy.create_node("field_pub")
    field = node.create_publisher(msg_class("sensor_msgs/msg/PointCloud2"), "tactile/predicted_field",
                                  qos_profile("latched"))
    goal = node.create_publisher(msg_class("geometry_msgs/msg/PoseStamped"), "planner/goal", qos_profile("reliable"))
    grid = synthetic_field("heavy", n=16, seed=0)
    for i in range(15):
        stamp = grid.stamp + i * 100_000_000
        field.publish(registry.to_msg(type(grid)(grid.values, grid.bounds_min, grid.bounds_max, grid.frame_id,
                                                 stamp)))
        goal.publish(registry.to_msg(PoseSample(stamp, grid.frame_id, "goal",
                                                Pose(np.array([0.8, 0.8, 0.8]), np.array([0.0, 0.0, 0.0, 1.0])))))
        print(f"published {i + 1}", flush=True)
        time.sleep(0.1)
    node.destroy_node()
    rclpy.shutdown()
""")
PARAMS = Path(__file__).resolve().parents[1] / "params" / "synthetic_inference.yaml"


def _record(env: dict[str, str], tmp_path: Path, namespace_args: list[str], topics: list[str]) -> Path:
    bag = tmp_path / "bag"
    recorder = RosProcess(["ros2", "bag", "record", "-s", "mcap", "-o", str(bag), *topics], env,
                          log_path=tmp_path / "record.log")
    with recorder:
        assert recorder.wait_for_output("Listening for topics", 60), recorder.output_so_far()[-2000:]
        with RosProcess([sys.executable, "-c", PUBLISHER, "--ros-args", *namespace_args], env,
                        cwd=Path(__file__).resolve().parents[1], log_path=tmp_path / "pub.log") as pub:
            assert pub.wait_for_output("published 15", 90), pub.output_so_far()[-2000:]
            pub.wait(30)
        result = recorder.stop()
    assert result.returncode == 0, result.output[-2000:]
    return bag


def _replay(env: dict[str, str], bag: Path, extra: list[str]) -> tuple[int, int, str]:
    cmd = [sys.executable, "-m", "tactile_field_ros_nodes.cli", "replay", str(bag), "--params", str(PARAMS),
           "--nodes", "planner", "--quiet", *extra]
    done = run_bounded(cmd, env, timeout_s=240, cwd=Path(__file__).resolve().parents[1])
    assert done.returncode == 0, done.output[-3000:]
    delivered = int(re.search(r"delivered (\d+) messages", done.output).group(1))
    paths = re.search(r"published /\S*planner/path: (\d+)", done.output)
    return delivered, int(paths.group(1)) if paths else 0, done.output


@pytest.mark.parametrize(("ns_args", "replay_args"), [
    ([], []),
    (["-r", "__ns:=/robot"], ["--ros-args", "-r", "__ns:=/robot"]),
], ids=["root", "namespace"])
def test_ros2_bag_record_replays_into_the_planner(ros2, tmp_path, ns_args, replay_args):
    prefix = "/robot" if ns_args else ""
    topics = [f"{prefix}/tactile/predicted_field", f"{prefix}/planner/goal"]
    bag = _record(ros2, tmp_path, ns_args, topics)
    counts = {t.name: t.count for t in open_recording(bag).topics()}
    assert set(counts) == set(topics) and min(counts.values()) > 0, counts
    delivered, paths, output = _replay(ros2, bag, replay_args)
    assert delivered > 0 and paths > 0, output[-3000:]
    if ns_args:  # without the namespace the planner listens on /tactile/predicted_field: nothing arrives
        assert _replay(ros2, bag, [])[0] == 0
