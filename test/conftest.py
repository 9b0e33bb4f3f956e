# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Shared pytest fixtures: where the third-party test material lives."""

from __future__ import annotations

import os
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
