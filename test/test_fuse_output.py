# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field fuse --out``: an existing field is replaced only with --force, and only when complete."""

from __future__ import annotations

import contextlib
import io

import pytest

from tactile_field_ros.field_io import load_field
from tactile_field_ros.synth.capture import CaptureConfig, capture_events, plan_capture
from tactile_field_ros.synth.objects import make_object
from tactile_field_ros_nodes.cli import main as cli
from tactile_field_ros_nodes.jobs.capture import record_stream


@pytest.fixture(scope="module")
def capture(tmp_path_factory):
    """A small synthetic capture and a GelSight calibration (from synthetic ball presses)."""
    folder = tmp_path_factory.mktemp("capture")
    path = folder / "heavy.mcap"
    plan = plan_capture(make_object("heavy", 1),
                        CaptureConfig(seed=1, views=1, gelsight_frames=40, image_width=32, image_height=24))
    record_stream(capture_events(plan), path, plan.metadata())
    calibration = folder / "cal.safetensors"
    with contextlib.redirect_stdout(io.StringIO()):
        assert cli(["calibrate-gelsight", "--synthetic-ball", str(folder / "ball.mcap"), "--out", str(calibration),
                    "--presses", "8"]) == 0
    return ["fuse", str(path), "--calibration", str(calibration), "--grid", "16", "--quiet"]


def _run(args, capsys):
    code = cli(args)
    out, err = capsys.readouterr()
    return code, out, err


def test_an_existing_field_is_refused_before_any_work(tmp_path, capsys):
    out = tmp_path / "field.npz"
    out.write_bytes(b"an earlier field")
    code, _, err = _run(["fuse", str(tmp_path / "no-such-recording.mcap"), "--out", str(out)], capsys)
    assert code == 1 and f"{out} exists" in err and "--force" in err  # refused before the recording is opened
    assert out.read_bytes() == b"an earlier field"
    png = tmp_path / "other.png"
    png.write_bytes(b"an earlier picture")
    code, _, err = _run(["fuse", "x.mcap", "--out", str(tmp_path / "other.npz")], capsys)
    assert code == 1 and f"{png} exists" in err and png.read_bytes() == b"an earlier picture"


def test_force_replaces_the_field_and_leaves_no_temporary_file(tmp_path, capsys, capture):
    out = tmp_path / "field.npz"
    out.write_bytes(b"an earlier field")
    code, _, err = _run([*capture, "--out", str(out), "--force"], capsys)
    assert code == 0, err
    grid, meta = load_field(out)
    assert grid.values.shape == (16, 16, 16) and meta["kind"] == "heavy"
    assert sorted(p.name for p in tmp_path.iterdir()) == ["field.npz", "field.png"]


def test_a_failed_save_leaves_nothing_behind(tmp_path, capsys, capture):
    (tmp_path / "field.png").mkdir()  # the picture cannot be written where it should go
    code, _, err = _run([*capture, "--out", str(tmp_path / "field.npz"), "--force"], capsys)
    assert code == 1 and "is a directory" in err and len(err.strip().splitlines()) == 1
    assert sorted(p.name for p in tmp_path.iterdir()) == ["field.png"]
