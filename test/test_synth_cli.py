# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field synth``: recordings, metadata and a contact sheet in the output directory."""

from __future__ import annotations

import json

import pytest

cli = pytest.importorskip("nodes.cli")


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
