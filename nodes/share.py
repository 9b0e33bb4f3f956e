# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Where the package's data files are: the installed share directory, else the source tree.

``colcon build`` installs ``params/``, ``launch/``, ``rviz/`` and ``foxglove/`` under
``share/tactile_field_ros``, which the ament index finds; the Python packages then live in a
``site-packages`` with no data beside them. From a source checkout (no ROS, ``pip install -e``, the
tests) the same folders sit at the repository root. The shipped network weights are package data of
``tactile_field_ros.model`` and travel with the Python package in both cases.
"""

from __future__ import annotations

from importlib.resources import files
from pathlib import Path

PACKAGE = "tactile_field_ros"
#: The Python packages the ROS package installs: the ROS-free core and the two ROS-facing rooms, whose
#: folders (``msg_adapters/``, ``nodes/``) are installed under these names so that nothing generic lands
#: in a workspace's shared site-packages (setup.py maps them; test_install_layout checks the install).
PYTHON_PACKAGES = (PACKAGE, f"{PACKAGE}_msg_adapters", f"{PACKAGE}_nodes")

#: The repository root when running from a source checkout (where params/ etc. live there).
SOURCE_ROOT = Path(__file__).resolve().parents[1]


def installed_share_dir() -> Path | None:
    """``share/tactile_field_ros`` of the install the ament index knows, or None (no ROS, not installed)."""
    try:
        from ament_index_python.packages import PackageNotFoundError, get_package_share_directory
    except ImportError:
        return None
    try:
        return Path(get_package_share_directory(PACKAGE))
    except PackageNotFoundError:
        return None
    except OSError:  # AMENT_PREFIX_PATH unset: ament_index_python is importable but no ROS is sourced
        return None


def share_dir() -> Path:
    """The installed share directory when the package is installed, else the source tree's root."""
    return installed_share_dir() or SOURCE_ROOT


def share_path(*parts: str) -> Path:
    """A data file of the package, e.g. ``share_path("params", "replay.yaml")``."""
    return share_dir().joinpath(*parts)


def model_weights_dir() -> Path:
    """The shipped checkpoints (package data of ``tactile_field_ros.model``, installed or not)."""
    return Path(str(files(f"{PACKAGE}.model").joinpath("weights")))
