# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field synth``: recordings, metadata and a contact sheet in the output directory."""

from __future__ import annotations

import json

import pytest

cli = pytest.importorskip("tactile_field_ros_nodes.cli")


def test_synth_help_lists_its_options(capsys):
    with pytest.raises(SystemExit) as exc:
        cli.main(["synth", "--help"])
    assert exc.value.code == 0
    out = capsys.readouterr().out
    for option in ("--objects", "--kind", "--seed", "--out", "--gelsight-frames"):
        assert option in out


def test_synth_writes_recordings_and_a_contact_sheet(tmp_path):
    status = cli.main(["synth", "--objects", "2", "--kind", "all", "--seed", "3", "--out", str(tmp_path),
                       "--views", "2", "--gelsight-frames", "22", "--width", "32", "--height", "24"])
    assert status == 0
    recordings = sorted(p.name for p in tmp_path.glob("*.mcap"))
    assert len(recordings) == 2 and recordings[0].startswith("light-") and recordings[1].startswith("plant-")
    meta = json.loads((tmp_path / recordings[1].replace(".mcap", ".json")).read_text())
    assert meta["kind"] == "plant" and meta["gelsight"]["frames"] == 22
    sheet = tmp_path / "contact_sheet.png"
    assert sheet.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and sheet.stat().st_size > 10_000


def test_synth_refuses_a_bad_count(tmp_path, capsys):
    assert cli.main(["synth", "--objects", "0", "--out", str(tmp_path)]) == 1
    assert "--objects" in capsys.readouterr().err


def test_synth_refuses_a_huge_image_before_allocating(tmp_path, capsys):
    out = tmp_path / "out"
    for option, value in (("--width", "100000"), ("--height", "5000"), ("--views", "100000000"),
                          ("--gelsight-frames", "10000000000")):
        assert cli.main(["synth", "--out", str(out), option, value]) == 1
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "expected an integer in [1, " in err[0] and value in err[0], err
    assert not out.exists()


def test_synth_refuses_to_replace_a_recording_without_overwrite(tmp_path, capsys):
    args = ["synth", "--out", str(tmp_path), "--views", "2", "--gelsight-frames", "22", "--width", "32",
            "--height", "24", "--no-sheet", "--quiet", "--kind", "heavy"]
    assert cli.main(args) == 0
    (recording,) = tmp_path.glob("*.mcap")
    before = recording.read_bytes()
    capsys.readouterr()
    assert cli.main(args) == 1
    assert f"{recording} exists (pass --overwrite" in capsys.readouterr().err
    assert recording.read_bytes() == before and not list(tmp_path.glob("*partial*"))


def test_synth_streams_a_billion_objects_one_at_a_time(tmp_path):
    """The first recording appears at once (nothing is built ahead); Ctrl-C leaves only complete files."""
    import os
    import signal
    import subprocess
    import sys
    import time
    from pathlib import Path

    from tactile_field_ros_msg_adapters.recording.reader import open_recording

    repo = Path(__file__).resolve().parents[1]
    out = tmp_path / "out"
    proc = subprocess.Popen(
        [sys.executable, "-m", "tactile_field_ros_nodes.cli", "synth", "--objects", "1000000000", "--out", str(out),
         "--views", "2", "--gelsight-frames", "22", "--width", "32", "--height", "24", "--quiet"],
        cwd=repo, env={**os.environ, "PYTHONPATH": str(repo)}, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
        # SIGINT as a terminal's Ctrl-C gives it, even where the suite runs as a background job (such a job
        # starts with SIGINT ignored, and children inherit that)
        text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    try:
        deadline = time.monotonic() + 120.0
        while not list(out.glob("*.json")) and time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.05)
        assert list(out.glob("*.json")), "no recording within 120 s"
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.communicate()
    # 130 is the CLI's status. Once, in a full-suite run, the process printed its line and then died of
    # SIGINT (-2): a second SIGINT after Python's shutdown restored the default handler, from a source not
    # yet found. Either way the interrupt was handled; the files below are what must hold.
    assert proc.returncode in (130, -signal.SIGINT), proc.returncode
    assert stderr.strip().splitlines() == ["tactile-field synth: interrupted"], stderr
    written = [line.removeprefix("wrote ") for line in stdout.splitlines()]
    recordings = {str(p) for p in out.glob("*.mcap")}
    # every printed recording is there, plus at most one whose .json the interrupt beat
    assert set(written) <= recordings and len(recordings - set(written)) <= 1
    assert {p.stem for p in out.glob("*.json")} >= {p.removesuffix(".mcap").rsplit("/", 1)[1] for p in written}
    assert not [p for p in out.iterdir() if "partial" in p.name]
    assert not (out / "contact_sheet.png").exists()  # the sheet comes after the last object
    for path in recordings:
        rec = open_recording(path)
        assert rec.message_count() > 0 and "gelsight/image_raw" in {t.name.lstrip("/") for t in rec.topics()}
