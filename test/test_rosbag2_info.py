# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``ros2 bag info`` reads our recordings and reports what ``tactile-field info`` reports.

The recordings are the two kinds users open first: a capture as ``tactile-field synth`` writes it
and the demo's message tour (one message of every type the package speaks); and the other way round,
a bag directory ``ros2 bag record`` wrote, which ``tactile-field info`` must describe as rosbag2 does.
"""

from __future__ import annotations

import contextlib
import io
from pathlib import Path

import pytest
from ros2_support import run_bounded
from rosbag2_support import info_figures, record_reference_bag, small_capture

from tactile_field_ros_nodes.cli import main as cli
from tactile_field_ros_nodes.jobs.demo import message_tour


@pytest.fixture(scope="module")
def recordings(ros2, tmp_path_factory) -> dict[str, Path]:
    out = tmp_path_factory.mktemp("info")
    with contextlib.redirect_stdout(io.StringIO()):
        message_tour(out)
    rosbag2_dir = record_reference_bag(out, ros2).parent
    return {"capture": small_capture(out), "demo": out / "messages.mcap", "rosbag2": rosbag2_dir}


@pytest.mark.parametrize("kind", ["capture", "demo", "rosbag2"])
def test_ros2_bag_info_agrees_with_tactile_field_info(ros2, recordings, kind) -> None:
    path = recordings[kind]
    theirs = run_bounded(["ros2", "bag", "info", str(path)], ros2, 60)
    assert theirs.returncode == 0, theirs.output
    text = io.StringIO()
    with contextlib.redirect_stdout(text):
        assert cli(["info", str(path)]) == 0
    ours = info_figures(text.getvalue())
    assert info_figures(theirs.output) == ours
    assert len(ours.topics) >= {"capture": 7, "demo": 9, "rosbag2": 3}[kind] and ours.message_count > 0


def test_ros2_bag_play_takes_the_demo_recording(ros2, recordings) -> None:
    """The whole message tour (every type the package speaks) plays; captures play in test_cross_host."""
    done = run_bounded(["ros2", "bag", "play", str(recordings["demo"])], ros2, 60)
    assert done.returncode == 0 and "error" not in done.output.lower(), done.output
