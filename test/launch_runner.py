# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Running the launch tests of ``test/launch`` with the ``launch_test`` command, bounded.

The launch test files are named ``*_launch_test.py`` so that pytest does not collect them: upstream
Jazzy's launch_testing pytest plugin aborts pytest 9 (``pytest.ini`` keeps it out), while the
``launch_test`` command is launch_testing's own runner and works the same on every Jazzy. Run from a
``colcon build`` install's environment, the launch files and executables are the installed ones.
"""

from __future__ import annotations

import re
import shutil
from pathlib import Path

from ros2_support import Finished, run_bounded

LAUNCH_TESTS = Path(__file__).resolve().parent / "launch"

#: The environment variable naming a launch test's input/output folder.
INPUTS_VARIABLE = "TACTILE_LAUNCH_INPUTS"


def run_launch_test(name: str, env: dict[str, str], inputs: Path, timeout_s: float) -> Finished:
    """``launch_test test/launch/<name>`` in ``inputs`` with the install's environment.

    Fails on a non-zero exit (a failed test), and unless unittest reports every test method of the
    file as run (a launch that ends before its tests start must not pass).
    """
    launch_test = shutil.which("launch_test", path=env["PATH"])
    assert launch_test, "the launch_test command is not on the ROS 2 PATH"
    result = run_bounded([launch_test, str(LAUNCH_TESTS / name)], dict(env, **{INPUTS_VARIABLE: str(inputs)}),
                         timeout_s=timeout_s, cwd=inputs)
    assert result.returncode == 0, f"launch_test {name} exited {result.returncode}:\n{result.output[-6000:]}"
    for method in launch_test_methods(LAUNCH_TESTS / name):
        assert re.search(rf"^{method} \(", result.output, re.M), f"{name}: {method} never ran:\n{result.output[-6000:]}"
    return result


def launch_test_methods(path: Path) -> list[str]:
    """The ``test_*`` methods a launch test file defines."""
    return re.findall(r"^    def (test_\w+)\(", path.read_text(), re.M)
