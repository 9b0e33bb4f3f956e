# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The ament lint trio for an ament_python package: style (ruff, covering flake8), pep257, copyright.

ruff implements flake8's and pep257's rules (``E``/``F``/``W`` and ``D`` in ruff.toml), so one fast
tool stands in for ament_flake8 and ament_pep257; the copyright check is ament_copyright's.
"""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

SOURCE_DIRS = ("tactile_field_ros", "msg_adapters", "nodes", "launch", "test", "bench", "scripts")
HEADER = "# Copyright 2026 The tactile_field_ros Authors"


def _python_files(repo_root: Path) -> list[Path]:
    files = [repo_root / "setup.py"]
    for d in SOURCE_DIRS:
        files += sorted((repo_root / d).rglob("*.py"))
    return [f for f in files if f.is_file()]


def test_ruff_flake8_and_pep257_rules(repo_root: Path) -> None:
    """Run ruff with the repository's ruff.toml (E/F/W = flake8, D = pep257, plus isort, bugbear, pyupgrade)."""
    ruff = Path(sys.executable).parent / "ruff"
    if not ruff.exists():
        pytest.skip("ruff is not installed in this environment")
    proc = subprocess.run([str(ruff), "check", "--output-format", "concise", "."],
                          cwd=repo_root, capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0, proc.stdout + proc.stderr


def test_copyright_headers(repo_root: Path) -> None:
    missing = [str(f.relative_to(repo_root)) for f in _python_files(repo_root)
               if HEADER not in f.read_text(encoding="utf-8").splitlines()[:3]]
    assert not missing, f"files without the copyright header: {missing}"
