# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Build the package with real colcon (colcon-ros + ament_python) and check the installed layout.

``ros2 run`` finds executables in ``lib/<pkg>``, ``ros2 launch`` finds launch files in
``share/<pkg>/launch``, and both find the package through the ament index marker. Only Debian's
pure-Python ament_package is exposed to the build (not Debian's setuptools, which breaks it).
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

AMENT_PACKAGE = Path("/usr/lib/python3/dist-packages/ament_package")
IGNORED = shutil.ignore_patterns(".venv", ".git", "build", "install", "log", "__pycache__", "*.egg-info",
                                 ".pytest_cache", ".ruff_cache", ".hypothesis", "demo_out", "out")


def _console_scripts(repo_root: Path) -> list[str]:
    text = (repo_root / "setup.py").read_text()
    return re.findall(r'"([\w-]+) = [\w.]+:\w+"', text)


@pytest.fixture(scope="module")
def colcon_install(tmp_path_factory: pytest.TempPathFactory, repo_root: Path) -> Path:
    colcon = Path(sys.executable).parent / "colcon"
    if not colcon.exists():
        pytest.skip("colcon is not installed in this environment (scripts/setup_env.sh --dev installs it)")
    if not AMENT_PACKAGE.is_dir():
        pytest.skip(f"Debian's python3-ament-package is not installed ({AMENT_PACKAGE} missing)")
    ws = tmp_path_factory.mktemp("colcon_ws")
    shutil.copytree(repo_root, ws / "src" / "tactile_field_ros", ignore=IGNORED)
    only_ament = ws / "pythonpath"
    only_ament.mkdir()
    (only_ament / "ament_package").symlink_to(AMENT_PACKAGE)
    env = dict(os.environ, PYTHONPATH=str(only_ament))
    proc = subprocess.run(
        [str(colcon), "build", "--base-paths", "src", "--event-handlers", "console_direct-"],
        cwd=ws, env=env, capture_output=True, text=True, timeout=300,
    )
    assert proc.returncode == 0, f"colcon build failed:\n{proc.stdout}\n{proc.stderr}"
    return ws / "install" / "tactile_field_ros"


def test_colcon_discovers_an_ament_python_package(colcon_install: Path) -> None:
    ws = colcon_install.parents[1]
    proc = subprocess.run([str(Path(sys.executable).parent / "colcon"), "list", "--base-paths", "src"],
                          cwd=ws, capture_output=True, text=True, timeout=60)
    assert re.search(r"tactile_field_ros\s+\S+\s+\(ros\.ament_python\)", proc.stdout), proc.stdout


def test_ament_index_marker_and_package_xml(colcon_install: Path) -> None:
    assert (colcon_install / "share/ament_index/resource_index/packages/tactile_field_ros").is_file()
    package_xml = (colcon_install / "share/tactile_field_ros/package.xml").read_text()
    assert "<build_type>ament_python</build_type>" in package_xml


def test_executables_in_lib_pkg(colcon_install: Path, repo_root: Path) -> None:
    scripts = _console_scripts(repo_root)
    assert "tactile-field" in scripts and "tactile_fusion" in scripts
    for name in scripts:
        exe = colcon_install / "lib" / "tactile_field_ros" / name
        assert exe.is_file() and os.access(exe, os.X_OK), f"{exe} missing or not executable"


#: Data folders installed to share/<pkg>, with the files each holds.
SHARED_DATA = {"launch": "*launch.py", "params": "*.yaml", "rviz": "*.rviz", "foxglove": "*.json"}


@pytest.mark.parametrize("folder", sorted(SHARED_DATA))
def test_data_files_in_share(colcon_install: Path, repo_root: Path, folder: str) -> None:
    share = colcon_install / "share" / "tactile_field_ros"
    files = sorted(p.name for p in (repo_root / folder).glob(SHARED_DATA[folder]))
    assert files, f"{folder}/ holds no {SHARED_DATA[folder]}"
    assert sorted(p.name for p in (share / folder).iterdir()) == files


def test_installed_tool_runs(colcon_install: Path) -> None:
    site = next((colcon_install / "lib").glob("python3*/site-packages"))
    env = dict(os.environ, PYTHONPATH=str(site))
    proc = subprocess.run([sys.executable, str(colcon_install / "lib/tactile_field_ros/tactile-field"), "--help"],
                          env=env, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr
    assert "demo" in proc.stdout
