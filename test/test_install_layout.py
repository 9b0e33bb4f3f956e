# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What ``colcon build`` installs: one Python package, ``tactile_field_ros``, and nothing generic beside it.

A colcon workspace shares one site-packages per install prefix (and a merged install shares one for
every package), so a top-level ``nodes`` or ``msg_adapters`` could shadow or be shadowed by another
package's. Checked for a plain build and for ``--symlink-install`` (what developers use: setuptools'
develop mode, which puts the source root itself on the path): the installed top level holds only
``tactile_field_ros`` and its metadata, the entry points start from it, and ``import nodes`` fails.
"""

from __future__ import annotations

import json
import sys
from pathlib import Path

from tactile_field_ros.nodes.executables import NODE_EXECUTABLES

REPO_ROOT = Path(__file__).resolve().parents[1]
#: colcon's --symlink-install links setup.py into the build directory it puts on PYTHONPATH, for
#: every ament_python package alike; not a module of ours.
COLCON_BUILD_LINKS = {"setup"}
PROBE = """
import importlib.util, json
found = {name: importlib.util.find_spec(name) is not None
         for name in ("nodes", "msg_adapters", "jobs", "cli", "tactile_field_ros.nodes.executables",
                      "tactile_field_ros.msg_adapters.registry", "tactile_field_ros.jobs.fuse",
                      "tactile_field_ros.cli")}
found["origin"] = importlib.util.find_spec("tactile_field_ros.nodes.executables").origin
print(json.dumps(found))
"""


def _importable(directory: Path) -> set[str]:
    """Top-level names Python can import from ``directory``: packages and modules."""
    return {p.stem if p.suffix == ".py" else p.name for p in directory.iterdir()
            if (p.is_dir() and (p / "__init__.py").is_file()) or p.suffix == ".py"}


def _package_paths(env: dict[str, str], workspace: Path) -> list[Path]:
    """The PYTHONPATH entries the package's install adds (those inside its workspace)."""
    return [Path(p) for p in env["PYTHONPATH"].split(":") if p and Path(p).is_relative_to(workspace)]


def _check_install(env: dict[str, str], tmp_path: Path, package_root: Path) -> None:
    """``package_root``: where the installed package's sources must come from (not this checkout)."""
    from ros2_support import run_bounded

    probe = run_bounded([sys.executable, "-c", PROBE], env, timeout_s=60, cwd=tmp_path)
    assert probe.returncode == 0, probe.output
    found = json.loads(probe.output.strip().splitlines()[-1])
    origin = Path(found.pop("origin"))
    assert origin.resolve() == (package_root / "tactile_field_ros" / "nodes" / "executables.py").resolve(), origin
    assert found == {"nodes": False, "msg_adapters": False, "jobs": False, "cli": False,
                     "tactile_field_ros.nodes.executables": True, "tactile_field_ros.msg_adapters.registry": True,
                     "tactile_field_ros.jobs.fuse": True, "tactile_field_ros.cli": True}, found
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
    assert paths == [site] and _importable(site) == {"tactile_field_ros"}, (paths, _importable(site))
    _check_install(ros2_install, tmp_path, site)


def test_symlink_install_installs_one_package(ros2: dict[str, str], tmp_path: Path) -> None:
    from ros2_support import colcon_build, installed_env

    workspace = tmp_path / "ws"
    env = installed_env(colcon_build(REPO_ROOT, workspace, symlink_install=True))
    paths = _package_paths(env, workspace)
    assert workspace / "build" / "tactile_field_ros" in paths, paths
    for path in paths:
        assert _importable(path) - COLCON_BUILD_LINKS <= {"tactile_field_ros"}, (path, _importable(path))
    # develop mode links the sources: an edit in the workspace is what runs
    _check_install(env, tmp_path, workspace / "src" / "tactile_field_ros")
