# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A sink that fails while the local host closes: the others still flush, the failure keeps its type.

Its type is what the command line's error policy reads: a full disk when the recording's last chunk
and summary are written is the machine's problem (one line, exit 1), not a bug (traceback, exit 70).
"""

from __future__ import annotations

import resource
import signal
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from tactile_field_ros.types import PressureMap
from tactile_field_ros_msg_adapters.recording.reader import McapRecording
from tactile_field_ros_nodes.cli._errors import EXIT_FAILURE
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.local_host import LocalHost
from tactile_field_ros_nodes.recorder import RecorderSink

REPO_ROOT = Path(__file__).resolve().parents[1]
TOPIC = "/gelsight/pressure"
#: Below the recorder's chunk size (everything is written at close), above the file-size limit below.
FRAMES, HEIGHT, WIDTH = 40, 24, 32
FILE_LIMIT = 64 * 1024


class FailingSink:
    """A sink whose close fails with the given exception (it stands in for a sink's own failure)."""

    def __init__(self, exc: Exception) -> None:
        self.exc = exc

    def wants(self, topic: str) -> bool:
        return False

    def write(self, topic: str, typename: str, stamp_ns: int, payload: object) -> None:
        raise AssertionError("wants() is False: nothing is written")

    def close(self) -> None:
        raise self.exc


def _pressure(stamp: int, rng: np.random.Generator) -> PressureMap:
    return PressureMap(stamp, "gelsight_skin", rng.random((HEIGHT, WIDTH), dtype=np.float32))


def _messages() -> list[tuple[str, int, PressureMap]]:
    rng = np.random.default_rng(5)
    return [(TOPIC, t, _pressure(t, rng)) for t in range(1_000_000_000, 1_000_000_000 + FRAMES * 10**8, 10**8)]


@pytest.mark.parametrize("exc", [OSError(27, "File too large"), AttributeError("a bug in a sink")])
def test_a_failing_sink_is_raised_as_it_failed_after_every_other_sink_flushed(tmp_path, exc) -> None:
    out = tmp_path / "after.mcap"
    host = LocalHost([])
    host.add_sink(FailingSink(exc))
    host.add_sink(RecorderSink(out))
    host.add_source(_messages())
    host.run()
    with pytest.raises(type(exc)) as raised:
        host.close()
    assert raised.value is exc
    rec = McapRecording(out, log_problems=False)
    assert rec.problems() == [] and sum(1 for _ in rec.messages()) == FRAMES


def test_a_second_failing_sink_is_a_note_on_the_first(tmp_path) -> None:
    first, second = OSError(28, "No space left on device"), ValueError("second")
    host = LocalHost([])
    host.add_sink(FailingSink(first))
    host.add_sink(FailingSink(second))
    with pytest.raises(OSError) as raised:
        host.close()
    assert raised.value is first
    assert raised.value.__notes__ == ["closing FailingSink also failed: ValueError: second"]


def _small_file_limit() -> None:
    """Writes past FILE_LIMIT fail with EFBIG, as on a full disk (SIGXFSZ ignored)."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (FILE_LIMIT, FILE_LIMIT))


def test_a_full_disk_when_the_recording_closes_is_one_line_not_a_bug(tmp_path) -> None:
    source = tmp_path / "pressure.mcap"
    record_stream(_messages(), source)
    assert source.stat().st_size > FILE_LIMIT
    params = tmp_path / "planner.yaml"
    params.write_text("planner:\n  ros__parameters:\n    tau: 0.1\n")
    out = tmp_path / "out.mcap"
    proc = subprocess.run([sys.executable, "-m", "tactile_field_ros_nodes.cli", "replay", str(source),
                           "--params", str(params), "--record", str(out), "--quiet"],
                          capture_output=True, text=True, timeout=120, cwd=REPO_ROOT, preexec_fn=_small_file_limit)
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == EXIT_FAILURE, proc.stderr[-3000:]
    assert lines == [f"tactile-field replay: error: {out}: File too large"], proc.stderr[-3000:]
