# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The launch files and installed data under real ROS 2, from a ``colcon build`` install.

The launch tests live in ``test/launch/*_launch_test.py`` and run with the ``launch_test`` command
(see ``launch_runner``). The inputs are made by the installed ``tactile-field`` tool, as a user
on a workstation makes them: a small synthetic capture, a GelSight calibration from simulated ball
presses, and the object's density grid.
"""

from __future__ import annotations

import re
import shutil
import socket
from pathlib import Path

import numpy as np
import pytest
import yaml
from launch_runner import run_launch_test
from ros2_support import Finished, RosProcess, run_bounded

#: Small enough to make in seconds, with enough GelSight contact frames for a field.
SYNTH_ARGS = ["--objects", "1", "--kind", "plant", "--seed", "1", "--views", "3", "--gelsight-frames", "150",
              "--width", "64", "--height", "48", "--no-sheet"]
#: The installed tool, as a workstation runs it after ``source install/setup.bash``.
TOOL = ["ros2", "run", "tactile_field_ros", "tactile-field"]
#: File names params/replay.yaml gives (resolved against the working directory).
CALIBRATION = "gelsight_calibration.safetensors"
DENSITY = "object_density.npz"


def write_density_grid(recording: Path, out: Path, cells: int = 64) -> Path:
    """The synthetic object's density sampled on a grid over its box: what a NeRF export would give."""
    from tactile_field_ros.fusion import DensityGrid, save_density_grid
    from tactile_field_ros_nodes.jobs.fuse import recording_metadata, synthetic_density

    sigma, (lo, hi) = synthetic_density(recording_metadata(recording), 100)
    axes = [lo[a] + (np.arange(cells) + 0.5) * (hi[a] - lo[a]) / cells for a in range(3)]
    points = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    density = sigma(points).reshape(cells, cells, cells).astype(np.float32)
    return save_density_grid(out, DensityGrid(density, lo, hi))


def _checked(result: Finished, what: str) -> Finished:
    assert result.returncode == 0, f"{what} exited {result.returncode}:\n{result.output[-6000:]}"
    return result


@pytest.fixture(scope="module")
def capture_inputs(ros2_install: dict[str, str], tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder with ``capture.mcap``, the calibration and the density grid under replay.yaml's names."""
    inputs = tmp_path_factory.mktemp("capture_inputs")
    _checked(run_bounded([*TOOL, "synth", *SYNTH_ARGS, "--out", str(inputs / "synth")], ros2_install,
                         timeout_s=180), "tactile-field synth")
    shutil.move(next((inputs / "synth").glob("*.mcap")), inputs / "capture.mcap")
    _checked(run_bounded([*TOOL, "calibrate-gelsight", "--synthetic-ball", str(inputs / "ball.mcap"),
                          "--out", str(inputs / CALIBRATION)], ros2_install, timeout_s=120),
             "tactile-field calibrate-gelsight")
    write_density_grid(inputs / "capture.mcap", inputs / DENSITY)
    return inputs


def test_installed_replay_runs_with_its_default_params(ros2_install: dict[str, str], capture_inputs: Path) -> None:
    """``tactile-field replay`` from the install finds params/replay.yaml in the package's share directory."""
    result = _checked(run_bounded([*TOOL, "replay", "capture.mcap", "--quiet"], ros2_install,
                                  timeout_s=180, cwd=capture_inputs), "tactile-field replay")
    assert "nodes: gelsight, tactile_fusion" in result.output
    assert re.search(r"published /?tactile/field: [1-9]", result.output), result.output


def test_replay_launch_fuses_a_synthetic_capture(ros2_install: dict[str, str], capture_inputs: Path) -> None:
    """replay.launch.py with bag, calibration and density arguments: a fused field on tactile/field."""
    run_launch_test("replay_launch_test.py", ros2_install, capture_inputs, timeout_s=240)


@pytest.mark.parametrize(("argument", "node", "parameter"), [("calibration", "gelsight", "calibration_file"),
                                                              ("density", "tactile_fusion", "density_file")])
def test_replay_launch_names_a_missing_file(ros2_install: dict[str, str], capture_inputs: Path, tmp_path: Path,
                                            argument: str, node: str, parameter: str) -> None:
    """A calibration or density file that does not exist stops its node at start with one line naming it."""
    from tactile_field_ros_nodes.rclpy_host import EXIT_REFUSED

    missing = tmp_path / f"no_such_{argument}"
    other = {"gelsight": "tactile_fusion", "tactile_fusion": "gelsight"}[node]
    cmd = ["ros2", "launch", "tactile_field_ros", "replay.launch.py", f"bag:={capture_inputs / 'capture.mcap'}",
           f"calibration:={capture_inputs / CALIBRATION}", f"density:={capture_inputs / DENSITY}",
           f"{argument}:={missing}"]
    line = f"{node}: parameter '{parameter}': file not found: {missing}"
    died = rf"\[{node}-\d+\]: process has died \[pid \d+, exit code (-?\d+),"
    with RosProcess(cmd, ros2_install, cwd=tmp_path) as proc:
        refused = proc.wait_for_output(line, timeout_s=90)
        # Stopped only once the refused node has exited by itself (a SIGINT while it is still
        # exiting ends it by the signal) and the other is up (not stopped mid-import).
        death = proc.wait_for_match(died, timeout_s=90)
        other_ready = proc.wait_for_output(f"{other} ready", timeout_s=90)
        result = proc.stop()
    assert refused and death and other_ready, result.output[-6000:]
    assert int(death.group(1)) == EXIT_REFUSED, result.output[-6000:]
    own = [text for text in result.output.splitlines() if text.startswith(f"[{node}-")]
    assert not any("Traceback" in text for text in own), "\n".join(own)


def test_inference_launch_publishes_a_latched_field_and_a_path(ros2_install: dict[str, str], tmp_path: Path) -> None:
    """inference.launch.py on the synthetic camera: a field (also to a late subscriber) and a nav_msgs/Path."""
    run_launch_test("inference_launch_test.py", ros2_install, tmp_path, timeout_s=300)


def test_rviz_argument_starts_rviz2_only_when_asked(ros2_install: dict[str, str]) -> None:
    """rviz:=false (the default) looks nothing up; rviz:=true runs rviz2 on the installed config."""
    quiet = _checked(run_bounded(["ros2", "launch", "tactile_field_ros", "viewers.launch.py"], ros2_install,
                                 timeout_s=60), "viewers.launch.py")
    assert "rviz2" not in quiet.output
    shown = _checked(run_bounded(["ros2", "launch", "tactile_field_ros", "viewers.launch.py", "rviz:=true", "--print"],
                                 ros2_install, timeout_s=60), "viewers.launch.py --print")
    config = re.search(r"ExecInPkg\(pkg='rviz2', exec='rviz2'\), '-d', '([^']+)'", shown.output)
    assert config, shown.output
    assert Path(config.group(1)).is_file() and "/share/tactile_field_ros/rviz/" in config.group(1)
    if shutil.which("rviz2", path=ros2_install["PATH"]) is None:  # RViz is not in a minimal ROS 2 install
        asked = run_bounded(["ros2", "launch", "tactile_field_ros", "viewers.launch.py", "rviz:=true"],
                            ros2_install, timeout_s=60)
        assert "package 'rviz2' not found" in asked.output, asked.output


def free_udp_port() -> int:
    """A loopback UDP port nothing is bound to now."""
    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def write_capture_graph(inputs: Path) -> Path:
    """capture.yaml for this machine: the synthetic camera, the relay on loopback, the test's files."""
    from tactile_field_ros_nodes.jobs.fuse import recording_metadata

    offset = int(recording_metadata(inputs / "capture.mcap")["mocap"]["clock_offset_ns"])
    graph = {
        "camera": {"source": "synthetic", "synthetic_kind": "plant", "synthetic_seed": 1, "width": 64,
                   "height": 48, "rate_hz": 2.0},
        "gelsight": {"source": "topic", "estimator": "classical", "calibration_file": str(inputs / CALIBRATION)},
        "mocap_relay": {"local_address": "127.0.0.1", "data_port": free_udp_port(), "use_multicast": False,
                        "stamp_source": "natnet"},
        "tactile_fusion": {"grid_size": 32, "density_file": str(inputs / DENSITY), "clock_offset_ns": offset,
                           "field_every_n_frames": 10},
    }
    path = inputs / "capture_graph.yaml"
    path.write_text(yaml.safe_dump({name: {"ros__parameters": values} for name, values in graph.items()}))
    return path


def test_capture_launch_records_what_the_graph_publishes(ros2_install: dict[str, str], capture_inputs: Path) -> None:
    """capture.launch.py record:=...: NatNet over UDP and GelSight images in, a readable MCAP of the graph out."""
    write_capture_graph(capture_inputs)
    run_launch_test("capture_launch_test.py", ros2_install, capture_inputs, timeout_s=300)
