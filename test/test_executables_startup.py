# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A node stopped while it is still starting (Ctrl-C, ``ros2 launch`` ending) exits 0 without a traceback."""

from __future__ import annotations

import re
import signal
import sys
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from ros2_support import RosProcess

from tactile_field_ros_nodes import executables


@pytest.fixture
def sigint_restored() -> Iterator[None]:
    """``_run`` ignores SIGINT once a node's main has returned: give pytest its Ctrl-C back."""
    previous = signal.getsignal(signal.SIGINT)
    yield
    signal.signal(signal.SIGINT, previous)


def test_a_stop_during_import_is_a_clean_exit(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                               capsys: pytest.CaptureFixture[str], sigint_restored: None) -> None:
    (tmp_path / "slow_node.py").write_text("raise KeyboardInterrupt\n")  # the signal landing mid-import
    monkeypatch.syspath_prepend(str(tmp_path))
    assert executables._run("slow_node") == 0
    assert capsys.readouterr().err.strip() == "slow_node: stopped before it had started"


#: A node that refuses to start, then takes seconds to unload (as torch does), printing when it begins.
REFUSING_NODE = """
import atexit, sys, time

def _slow_unload():
    print("unloading", flush=True)
    time.sleep(3)

atexit.register(_slow_unload)

def main():
    print("refused", file=sys.stderr, flush=True)
    return 2
"""


def test_a_sigint_while_a_refused_node_unloads_keeps_its_exit_status(tmp_path: Path, repo_root: Path) -> None:
    (tmp_path / "refusing_node.py").write_text(REFUSING_NODE)
    code = f"import sys; sys.path[:0] = [{str(tmp_path)!r}, {str(repo_root)!r}]; " \
           "from tactile_field_ros_nodes import executables; sys.exit(executables._run('refusing_node'))"
    with RosProcess([sys.executable, "-c", code], {}, log_path=tmp_path / "out.log") as proc:
        assert proc.wait_for_output("unloading", timeout_s=60), proc.output_so_far()
        done = proc.stop(signal.SIGINT, grace_s=30)
    assert done.returncode == 2, done.output
    assert "KeyboardInterrupt" not in done.output, done.output


def test_every_console_script_goes_through_the_guard(repo_root: Path) -> None:
    text = (repo_root / "setup.py").read_text()
    for name in executables.NODE_EXECUTABLES:
        assert f'"{name} = tactile_field_ros_nodes.executables:{name}"' in text
        assert callable(getattr(executables, name))
    scripts = dict(re.findall(r'"([\w-]+) = ([\w.]+:\w+)"', text))
    others = {name: target for name, target in scripts.items()
              if target != f"tactile_field_ros_nodes.executables:{name}"}
    assert others == {"tactile-field": "tactile_field_ros_nodes.cli:main"}, \
        f"console scripts that bypass the guard: {others}"


@pytest.mark.parametrize("delay_s", [0.3, 1.5])
def test_installed_field_predictor_stopped_while_starting(ros2_install: dict[str, str], tmp_path: Path,
                                                         delay_s: float) -> None:
    exe = Path(ros2_install["AMENT_PREFIX_PATH"].split(":")[0]) / "lib" / "tactile_field_ros" / "field_predictor"
    with RosProcess([sys.executable, str(exe)], ros2_install, log_path=tmp_path / "out.log") as proc:
        time.sleep(delay_s)  # inside its imports (torch) or its model loading on a loaded 2-core machine
        done = proc.stop(signal.SIGINT, grace_s=30)
    assert done.returncode == 0, done.output
    assert "Traceback" not in done.output, done.output


def test_rclpy_refusing_its_own_parameter_is_a_one_line_refusal(ros2_install: dict[str, str]) -> None:
    from ros2_support import run_bounded

    done = run_bounded(["ros2", "run", "tactile_field_ros", "planner", "--ros-args", "-p", "use_sim_time:=5"],
                       ros2_install, timeout_s=60)
    # ros2 run adds its own "[ros2run]: Process exited with failure 2"
    lines = [line for line in done.output.splitlines() if line.strip() and not line.startswith("[ros2run]")]
    assert done.returncode == 2, done.output
    assert len(lines) == 1 and lines[0].startswith("planner: ") and "use_sim_time" in lines[0], done.output
