# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What ``colcon build`` installs: the package's three Python packages, and nothing generic beside them.

A colcon workspace shares one site-packages per install prefix (and a merged install shares one for
every package), so a top-level ``nodes`` or ``msg_adapters`` could shadow or be shadowed by another
package's. The folders keep those names in the repository and install as ``tactile_field_ros_nodes``
and ``tactile_field_ros_msg_adapters``. Checked for a plain build and for ``--symlink-install`` (what
developers use: colcon links each installed name to its source folder in the build directory): the
installed top level holds only the three packages and their metadata, the entry points start from
them, the modules come from the install or the workspace's sources, and ``import nodes`` fails.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from tactile_field_ros_nodes.executables import NODE_EXECUTABLES
from tactile_field_ros_nodes.share import PYTHON_PACKAGES

REPO_ROOT = Path(__file__).resolve().parents[1]
#: colcon's --symlink-install links setup.py into the build directory it puts on PYTHONPATH, for
#: every ament_python package alike; not a module of ours.
COLCON_BUILD_LINKS = {"setup"}
PROBE = """
import importlib.util, json
found = {name: importlib.util.find_spec(name) is not None
         for name in ("nodes", "msg_adapters", "jobs", "cli", "tactile_field_ros_nodes.executables",
                      "tactile_field_ros_msg_adapters.registry", "tactile_field_ros_nodes.jobs.fuse",
                      "tactile_field_ros_nodes.cli")}
found["origins"] = [importlib.util.find_spec(name).origin
                    for name in ("tactile_field_ros.fusion.field", "tactile_field_ros_msg_adapters.registry",
                                 "tactile_field_ros_nodes.executables")]
print(json.dumps(found))
"""


def _importable(directory: Path) -> set[str]:
    """Top-level names Python can import from ``directory``: packages and modules."""
    return {p.stem if p.suffix == ".py" else p.name for p in directory.iterdir()
            if (p.is_dir() and (p / "__init__.py").is_file()) or p.suffix == ".py"}


def _package_paths(env: dict[str, str], workspace: Path) -> list[Path]:
    """The PYTHONPATH entries the package's install adds (those inside its workspace)."""
    return [Path(p) for p in env["PYTHONPATH"].split(":") if p and Path(p).is_relative_to(workspace)]


def _check_install(env: dict[str, str], tmp_path: Path, sources: dict[str, Path]) -> None:
    """``sources``: installed name -> the folder its modules must come from (not this checkout)."""
    from ros2_support import run_bounded

    probe = run_bounded([sys.executable, "-c", PROBE], env, timeout_s=60, cwd=tmp_path)
    assert probe.returncode == 0, probe.output
    found = json.loads(probe.output.strip().splitlines()[-1])
    origins = [Path(origin).resolve() for origin in found.pop("origins")]
    assert origins == [(sources["tactile_field_ros"] / "fusion" / "field.py").resolve(),
                       (sources["tactile_field_ros_msg_adapters"] / "registry.py").resolve(),
                       (sources["tactile_field_ros_nodes"] / "executables.py").resolve()], origins
    assert found == {"nodes": False, "msg_adapters": False, "jobs": False, "cli": False,
                     "tactile_field_ros_nodes.executables": True, "tactile_field_ros_msg_adapters.registry": True,
                     "tactile_field_ros_nodes.jobs.fuse": True, "tactile_field_ros_nodes.cli": True}, found
    listed = run_bounded(["ros2", "pkg", "executables", "tactile_field_ros"], env, timeout_s=60, cwd=tmp_path)
    assert listed.returncode == 0, listed.output
    assert sorted(line.split()[-1] for line in listed.output.split("\n") if line.strip()) == \
        sorted([*NODE_EXECUTABLES, "tactile-field"])
    helped = run_bounded(["ros2", "run", "tactile_field_ros", "tactile-field", "info", "--help"], env, timeout_s=60,
                         cwd=tmp_path)
    assert helped.returncode == 0 and "usage: tactile-field info" in helped.output, helped.output


def test_plain_build_installs_one_package(ros2_install: dict[str, str], tmp_path: Path) -> None:
    site = Path(ros2_install["PYTHONPATH"].split(":")[0])
    workspace = site.parents[4]  # <ws>/install/<pkg>/lib/pythonX.Y/site-packages
    paths = _package_paths(ros2_install, workspace)
    assert paths == [site] and _importable(site) == set(PYTHON_PACKAGES), (paths, _importable(site))
    _check_install(ros2_install, tmp_path, {name: site / name for name in PYTHON_PACKAGES})


def test_symlink_install_installs_one_package(ros2: dict[str, str], tmp_path: Path) -> None:
    from ros2_support import colcon_build, installed_env

    workspace = tmp_path / "ws"
    env = installed_env(colcon_build(REPO_ROOT, workspace, symlink_install=True))
    paths = _package_paths(env, workspace)
    assert workspace / "build" / "tactile_field_ros" in paths, paths
    for path in paths:
        assert _importable(path) - COLCON_BUILD_LINKS <= set(PYTHON_PACKAGES), (path, _importable(path))
    # develop mode links the sources: an edit in the workspace is what runs
    source = workspace / "src" / "tactile_field_ros"
    _check_install(env, tmp_path, {"tactile_field_ros": source / "tactile_field_ros",
                                   "tactile_field_ros_msg_adapters": source / "msg_adapters",
                                   "tactile_field_ros_nodes": source / "nodes"})
