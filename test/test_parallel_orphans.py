# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""synth.parallel.ordered_map: workers stop when their parent is killed, instead of finishing orphaned work.

A parent killed by a signal never shuts its pool down; before, its workers went on and wrote the
samples of a dataset build the user had stopped (and that a restarted build then took as its own).
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
from pathlib import Path

PARENT = """
import sys, time
from pathlib import Path
from tactile_field_ros.synth.parallel import ordered_map
import test_parallel_orphans as t
out = Path(sys.argv[1])
for _ in ordered_map(t.slow_write, range(8), {"out": str(out)}, workers=2):
    pass
"""


def slow_write(state: dict, item: int) -> int:
    """Record this worker's pid, sleep, then leave a file: what a killed parent must not let happen."""
    out = Path(state["out"])
    (out / f"pid_{os.getpid()}").touch()
    time.sleep(3.0)
    (out / f"done_{item}").touch()
    return item


def _alive(pid: int) -> bool:
    try:
        os.kill(pid, 0)
    except ProcessLookupError:
        return False
    with open(f"/proc/{pid}/stat") as f:  # a zombie has exited; its parent (init) reaps it later
        return f.read().split(") ", 1)[1][0] != "Z"


def test_workers_exit_when_the_parent_is_killed(tmp_path: Path) -> None:
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(Path(__file__).parent), *sys.path])}
    parent = subprocess.Popen([sys.executable, "-c", PARENT, str(tmp_path)], env=env)
    try:
        deadline = time.monotonic() + 60
        while len(list(tmp_path.glob("pid_*"))) < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
        pids = [int(p.name[4:]) for p in tmp_path.glob("pid_*")]
        assert len(pids) == 2, "the workers never started"
        parent.send_signal(signal.SIGKILL)
        parent.wait(10)
        deadline = time.monotonic() + 10
        while any(_alive(pid) for pid in pids) and time.monotonic() < deadline:
            time.sleep(0.1)
        assert not any(_alive(pid) for pid in pids), "a worker outlived its killed parent"
        time.sleep(3.5)  # longer than one item: an orphan that kept going would have written done_*
        assert not list(tmp_path.glob("done_*"))
    finally:
        for p in tmp_path.glob("pid_*"):
            try:
                os.kill(int(p.name[4:]), signal.SIGKILL)
            except ProcessLookupError:
                pass
        parent.kill()
