# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The bounded processes of the ROS 2 tests leave nothing behind: no process, no log file of their own."""

from __future__ import annotations

import sys
import tempfile
from pathlib import Path

from ros2_support import RosProcess, run_bounded

PRINTS = [sys.executable, "-c", "print('node ready: exit code 2', flush=True)"]


def _own_logs() -> set[Path]:
    return set(Path(tempfile.gettempdir()).glob("ros2_proc_*.log"))


def test_a_log_made_for_the_process_is_removed_once_read() -> None:
    before = _own_logs()
    result = run_bounded(PRINTS, {}, timeout_s=30)
    assert result.returncode == 0 and "node ready" in result.output
    assert _own_logs() - before == set()


def test_a_log_the_caller_names_is_kept(tmp_path: Path) -> None:
    log = tmp_path / "node.log"
    with RosProcess(PRINTS, {}, log_path=log) as proc:
        assert proc.wait_for_output("node ready", timeout_s=30)
    assert "node ready" in log.read_text()


def test_wait_for_match_returns_the_match_and_output_stays_readable_after_stop() -> None:
    with RosProcess(PRINTS, {}) as proc:
        found = proc.wait_for_match(r"exit code (\d+)", timeout_s=30)
        assert found is not None and found.group(1) == "2"
        assert proc.wait_for_match(r"never printed", timeout_s=1) is None
        proc.stop()
    assert "node ready" in proc.output_so_far()
