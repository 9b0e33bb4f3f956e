# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The suite runs under upstream Jazzy's launch_testing too, whose pytest plugin aborts pytest >= 9.

The shared ROS 2 core carries a patch for that plugin; an official Jazzy install does not. This test
rebuilds the upstream plugin by reversing the core's own patch on a copy of its launch_testing, puts
that copy first on the path (its ``pytest11`` entry point then loads the upstream hooks), and runs
pytest with the package's ``pytest.ini``: the tests must run, and without the ini's
``-p no:launch_testing`` it must abort as upstream does, so the check can fail.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]
PATCH = REPO_ROOT.parent / "shared" / "ros2" / "patches" / "launch_testing-pytest9.patch"


@pytest.fixture()
def upstream_launch_testing(ros2: dict[str, str], tmp_path: Path) -> dict[str, str]:
    """The environment with upstream Jazzy's launch_testing (the core's patch reversed) first on the path."""
    if not PATCH.is_file():
        pytest.skip(f"the shared core's launch_testing patch is not here ({PATCH})")
    if shutil.which("patch") is None:
        pytest.skip("the patch command is not installed")
    spec = importlib.util.find_spec("launch_testing")
    assert spec is not None and spec.submodule_search_locations
    upstream = tmp_path / "upstream"
    shutil.copytree(spec.submodule_search_locations[0], upstream / "launch_testing",
                    ignore=shutil.ignore_patterns("__pycache__"))
    reverse = subprocess.run(["patch", "-R", "-p2", "-d", str(upstream), "-i", str(PATCH)],
                             capture_output=True, text=True, timeout=30)
    assert reverse.returncode == 0, reverse.stdout + reverse.stderr
    env = dict(ros2, PYTHONPATH=os.pathsep.join([str(upstream), ros2.get("PYTHONPATH", "")]))
    return env


def _pytest(env: dict[str, str], folder: Path, *extra: str) -> subprocess.CompletedProcess[str]:
    (folder / "test_trivial.py").write_text("def test_one():\n    assert 1 + 1 == 2\n")
    return subprocess.run([sys.executable, "-m", "pytest", "-q", "-p", "no:cacheprovider", "-c",
                           str(REPO_ROOT / "pytest.ini"), "--rootdir", str(folder), *extra,
                           str(folder / "test_trivial.py")],
                          env=env, capture_output=True, text=True, timeout=120, cwd=folder)


def test_package_pytest_ini_runs_with_upstream_launch_testing(upstream_launch_testing: dict[str, str],
                                                             tmp_path: Path) -> None:
    with_ini = _pytest(upstream_launch_testing, tmp_path)
    assert with_ini.returncode == 0, with_ini.stdout + with_ini.stderr
    assert "1 passed" in with_ini.stdout
    without = _pytest(upstream_launch_testing, tmp_path, "-o", "addopts=")
    assert without.returncode != 0
    assert "PluginValidationError" in without.stdout + without.stderr, without.stdout + without.stderr
