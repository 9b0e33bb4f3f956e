# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""One field recording, two hosts, one path: the planner under ``tactile-field replay`` and under rclpy.

The same parameter file (a seed and an RRT* iteration budget that ends the search well before the
time limit) runs the planner in the local host and as the installed executable fed by ``ros2 bag
play``; both must publish the same ``nav_msgs/Path``, point for point.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import numpy as np
import pytest
import yaml
from ros2_support import RosProcess, run_bounded
from rosbag2_support import START_TIMEOUT_S, start_taking, wait_subscribed

from tactile_field_ros.types import PlannedPath, VoxelGrid
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.recording import McapRecorder
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_nodes.cli import main as cli

FIELD_TOPIC, PATH_TOPIC = "/tactile/predicted_field", "/planner/path"
FIELD_TYPE, PATH_TYPE = "sensor_msgs/msg/PointCloud2", "nav_msgs/msg/Path"
STAMP = 1_767_225_600_000_000_000
#: RRT* iterations per plan: with time_limit far above what they take (~0.1 s here), the budget ends
#: the search, so the seed alone decides the path.
ITERATIONS = 400
TIME_LIMIT_S = 60.0


def _field() -> VoxelGrid:
    """A wall across x = 0 with one off-centre window, and a block before it: a path has to turn."""
    grid = np.zeros((24, 24, 24), np.float32)
    grid[11:13, :, :] = 0.9
    grid[11:13, 15:20, 3:8] = 0.0
    grid[4:8, 8:16, 8:16] = 0.5
    return VoxelGrid.unit_cube(grid, "object", STAMP)


def _planner_params(path: Path, seed: int) -> Path:
    doc = {"planner": {"ros__parameters": {"tau": 0.09, "start": [-1.5, 0.0, 0.0], "goal": [1.5, 0.0, 0.0],
                                           "time_limit": TIME_LIMIT_S, "seed": seed,
                                           "max_iterations": ITERATIONS}}}
    path.write_text(yaml.safe_dump(doc))
    return path


@pytest.fixture(scope="module")
def field_recording(tmp_path_factory) -> Path:
    """The field as a predictor publishes it (latched), recorded under its fully qualified name."""
    path = tmp_path_factory.mktemp("planner") / "field.mcap"
    with McapRecorder(path) as rec:
        rec.add_topic(FIELD_TOPIC, FIELD_TYPE, "latched")
        rec.write(FIELD_TOPIC, STAMP, registry.encode(_field(), FIELD_TYPE))
    return path


def _local_path(recording: Path, params: Path, out: Path) -> np.ndarray:
    with contextlib.redirect_stdout(io.StringIO()):
        assert cli(["replay", str(recording), "--params", str(params), "--record", str(out), "--force",
                    "--quiet"]) == 0
    paths = [registry.decode(d, PATH_TYPE, PlannedPath) for _, _, _, d in
             open_recording(out).messages(topics=[PATH_TOPIC])]
    assert len(paths) == 1, f"the local planner published {len(paths)} paths"
    return paths[0].points


def test_the_rclpy_planner_plans_the_local_hosts_path(ros2_install, field_recording, tmp_path) -> None:
    env = ros2_install
    params = _planner_params(tmp_path / "planner.yaml", seed=7)
    local = _local_path(field_recording, params, tmp_path / "local.mcap")
    assert len(local) > 2, "the field must make the planner search (no straight segment)"
    other_seed = _local_path(field_recording, _planner_params(tmp_path / "seed8.yaml", seed=8), tmp_path / "8.mcap")
    assert not np.array_equal(other_seed, local), "the seed must matter, or equal paths prove nothing"

    with RosProcess(["ros2", "run", "tactile_field_ros", "planner", "--ros-args", "--params-file", str(params)],
                    env, log_path=tmp_path / "planner.log") as planner:
        taker = start_taking(env, PATH_TOPIC, PATH_TYPE, "reliable", tmp_path / "path.cdr")
        with taker:
            wait_subscribed(env, {FIELD_TOPIC: 1, PATH_TOPIC: 0})
            assert taker.wait_for_output("taking", START_TIMEOUT_S), taker.output_so_far()
            wait_subscribed(env, {PATH_TOPIC: 1})
            play = run_bounded(["ros2", "bag", "play", str(field_recording)], env, START_TIMEOUT_S)
            assert play.returncode == 0, play.output
            done = taker.wait(START_TIMEOUT_S)
        assert done.returncode == 0 and (tmp_path / "path.cdr").is_file(), \
            f"no path from the rclpy planner: {done.output}\n{planner.output_so_far()[-2000:]}"
    rclpy_path = registry.decode((tmp_path / "path.cdr").read_bytes(), PATH_TYPE, PlannedPath)
    np.testing.assert_array_equal(rclpy_path.points, local)
