# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A node stopped while it is still starting (Ctrl-C, ``ros2 launch`` ending) exits 0 without a traceback."""

from __future__ import annotations

import signal
import sys
import time
from pathlib import Path

import pytest
from ros2_support import RosProcess

from nodes import executables


def test_a_stop_during_import_is_a_clean_exit(tmp_path: Path, monkeypatch: pytest.MonkeyPatch,
                                               capsys: pytest.CaptureFixture[str]) -> None:
    (tmp_path / "slow_node.py").write_text("raise KeyboardInterrupt\n")  # the signal landing mid-import
    monkeypatch.syspath_prepend(str(tmp_path))
    assert executables._run("slow_node") == 0
    assert capsys.readouterr().err.strip() == "slow_node: stopped before it had started"


def test_every_console_script_goes_through_the_guard(repo_root: Path) -> None:
    text = (repo_root / "setup.py").read_text()
    for name in ("camera", "gelsight", "mocap_relay", "tactile_fusion", "field_predictor", "planner", "recorder"):
        assert f'"{name} = nodes.executables:{name}"' in text
        assert callable(getattr(executables, name))


@pytest.mark.parametrize("delay_s", [0.3, 1.5])
def test_installed_field_predictor_stopped_while_starting(ros2_install: dict[str, str], tmp_path: Path,
                                                         delay_s: float) -> None:
    exe = Path(ros2_install["AMENT_PREFIX_PATH"].split(":")[0]) / "lib" / "tactile_field_ros" / "field_predictor"
    with RosProcess([sys.executable, str(exe)], ros2_install, log_path=tmp_path / "out.log") as proc:
        time.sleep(delay_s)  # inside its imports (torch) or its model loading on a loaded 2-core machine
        done = proc.stop(signal.SIGINT, grace_s=30)
    assert done.returncode == 0, done.output
    assert "Traceback" not in done.output, done.output
