# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Shared pytest fixtures: where the third-party test material lives."""

from __future__ import annotations

import os
import sys
from pathlib import Path

import pytest

REPO_ROOT = Path(__file__).resolve().parents[1]


def _external_dir() -> Path:
    """Locate ``shared/external`` (beside the clone in CI, overridable by TACTILE_SHARED)."""
    env = os.environ.get("TACTILE_SHARED")
    base = Path(env) if env else REPO_ROOT.parent / "shared"
    return base / "external"


@pytest.fixture(scope="session")
def external_dir() -> Path:
    """Third-party recordings and test vectors with known answers (read-only)."""
    path = _external_dir()
    if not path.is_dir():
        pytest.skip(f"shared external test material not found at {path} (set TACTILE_SHARED)")
    return path


@pytest.fixture(scope="session")
def repo_root() -> Path:
    """The repository root (the ament_python package)."""
    return REPO_ROOT


@pytest.fixture(scope="session")
def load_bench():
    """``load_bench(name)``: ``bench/<name>.py`` as a module, through the loader the benches use themselves."""
    bench_dir = str(REPO_ROOT / "bench")
    if bench_dir not in sys.path:
        sys.path.append(bench_dir)  # appended, so a bench's name never shadows an installed module
    from bench_siblings import load_sibling

    return load_sibling


@pytest.fixture(scope="session")
def ros2() -> dict[str, str]:
    """The environment for ROS 2 processes; skips (with the reason) where no ROS 2 Jazzy is found."""
    from ros2_support import ros2_missing_reason, ros_env

    reason = ros2_missing_reason()
    if reason:
        pytest.skip(reason)
    return ros_env()


@pytest.fixture(scope="session")
def ros2_install(ros2: dict[str, str], tmp_path_factory: pytest.TempPathFactory) -> dict[str, str]:
    """``colcon build`` of this package against the ROS 2 in use, once per run: the sourced install's env.

    ``ros2 run`` / ``ros2 launch`` / ``launch_test`` started with it run the installed package, as a
    user's workstation does after ``source install/setup.bash``.
    """
    from ros2_support import colcon_build, installed_env

    prefix = colcon_build(REPO_ROOT, tmp_path_factory.mktemp("ros2_ws"))
    return installed_env(prefix)
