# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""nodes/share.py: the package's data from the ament index when installed, else from the source tree.

The installed case end to end (``tactile-field replay`` from a colcon install with its default params)
is in ``test_launch_graphs.py``; here the lookup itself, with a real ament index layout in a
temporary prefix, and the fallbacks a machine without ROS takes.
"""

from __future__ import annotations

import importlib.util
from pathlib import Path

import pytest

from tactile_field_ros_nodes import share

needs_ament_index = pytest.mark.skipif(importlib.util.find_spec("ament_index_python") is None,
                                       reason="ament_index_python is not installed (no ROS 2 here)")


def make_prefix(root: Path) -> Path:
    """An install prefix the ament index knows the package in, as ament_python's data_files lay it out."""
    marker = root / "share" / "ament_index" / "resource_index" / "packages" / share.PACKAGE
    marker.parent.mkdir(parents=True)
    marker.write_text("")
    (root / "share" / share.PACKAGE / "params").mkdir(parents=True)
    return root


def test_source_tree_without_an_ament_prefix(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.delenv("AMENT_PREFIX_PATH", raising=False)
    assert share.share_dir() == share.SOURCE_ROOT
    assert share.share_path("params", "replay.yaml").is_file()


@needs_ament_index
def test_installed_share_directory_wins(monkeypatch: pytest.MonkeyPatch, tmp_path: Path) -> None:
    prefix = make_prefix(tmp_path / "install")
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(prefix))
    assert share.share_dir() == prefix / "share" / share.PACKAGE
    assert share.share_path("params", "replay.yaml") == prefix / "share" / share.PACKAGE / "params" / "replay.yaml"


@needs_ament_index
def test_source_tree_when_the_index_does_not_know_the_package(monkeypatch: pytest.MonkeyPatch,
                                                             tmp_path: Path) -> None:
    other = tmp_path / "other_prefix"
    (other / "share").mkdir(parents=True)
    monkeypatch.setenv("AMENT_PREFIX_PATH", str(other))
    assert share.installed_share_dir() is None
    assert share.share_dir() == share.SOURCE_ROOT


def test_weights_are_package_data() -> None:
    weights = share.model_weights_dir()
    assert (weights / "tiny_tactile.safetensors").is_file() and (weights / "tiny_tactile.json").is_file()
    import tactile_field_ros.model as model

    assert weights == Path(model.__file__).parent / "weights"
