# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The CLI's error policy: every subcommand, fed each kind of bad file, fails with one line and no traceback.

Each case runs in-process through ``tactile_field_ros_nodes.cli.main`` (fast); a few run as real processes to prove
the exit path (status, stderr) that a shell sees, including a permission error and a full disk.
"""

from __future__ import annotations

import logging
import os
import resource
import signal
import subprocess
import sys
from collections.abc import Callable
from pathlib import Path

import numpy as np
import pytest

from tactile_field_ros.types import PressureMap
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes import cli
from tactile_field_ros_nodes.cli._errors import EXIT_FAILURE, EXIT_INTERNAL_ERROR, is_expected
from tactile_field_ros_nodes.jobs.capture import record_stream

REPO_ROOT = Path(__file__).resolve().parents[1]


def _empty(path: Path) -> None:
    path.write_bytes(b"")


def _random(path: Path) -> None:
    path.write_bytes(np.random.default_rng(14).bytes(4096))


def _directory(path: Path) -> None:
    path.mkdir()


def _missing(path: Path) -> None:
    """Nothing at the path."""


def _under_a_file(path: Path) -> None:
    """The path names an entry inside a regular file: ENOTDIR, which root cannot read past either."""
    path.parent.mkdir()
    path.parent.rmdir()
    path.parent.write_text("not a directory\n")


def _symlink_loop(path: Path) -> None:
    """A link to itself: ELOOP on every open, for root too (chmod 000 does not stop root)."""
    path.symlink_to(path.name)


#: Kind of bad input -> how to make it at a path (name, relative to the case's directory).
BAD_INPUTS: dict[str, tuple[str, Callable[[Path], None]]] = {
    "empty": ("input.bin", _empty),
    "random-bytes": ("input.bin", _random),
    "directory": ("input.d", _directory),
    "missing": ("input.bin", _missing),
    "under-a-file": ("file/input.bin", _under_a_file),
    "symlink-loop": ("input.bin", _symlink_loop),
}


@pytest.fixture(scope="module")
def recording(tmp_path_factory) -> Path:
    """A small, valid MCAP file (pressure maps only) for the commands that need one besides the bad input."""
    path = tmp_path_factory.mktemp("valid") / "pressure.mcap"
    stamps = [1_000_000_000 + i * 100_000_000 for i in range(3)]
    record_stream([("gelsight/pressure", t, PressureMap(t, "gelsight_skin", np.zeros((24, 32), np.float32)))
                   for t in stamps], path)
    return path


@pytest.fixture(scope="module")
def planner_params(tmp_path_factory) -> Path:
    path = tmp_path_factory.mktemp("valid") / "planner.yaml"
    path.write_text("planner:\n  ros__parameters:\n    tau: 0.1\n")
    return path


#: Subcommand case -> argv from (bad path, output directory, valid recording, valid parameter file).
Argv = Callable[[str, Path, Path, Path], list[str]]
INPUT_CASES: dict[str, Argv] = {
    "info": lambda p, o, rec, par: ["info", p],
    "recover": lambda p, o, rec, par: ["recover", p, str(o / "out.mcap")],
    "run": lambda p, o, rec, par: ["run", p, "--quiet", "--record", str(o / "out.mcap")],
    "run --recording": lambda p, o, rec, par: ["run", str(par), "--recording", p, "--quiet"],
    "replay": lambda p, o, rec, par: ["replay", p, "--params", str(par), "--quiet", "--record", str(o / "out.mcap")],
    "replay --params": lambda p, o, rec, par: ["replay", str(rec), "--params", p, "--quiet"],
    "calibrate-gelsight": lambda p, o, rec, par: ["calibrate-gelsight", p, "--out", str(o / "cal.safetensors")],
    "train-pressure": lambda p, o, rec, par: ["train-pressure", "--objects", "0", "--recordings", p,
                                              "--out", str(o / "unet.safetensors")],
    "fuse": lambda p, o, rec, par: ["fuse", p, "--out", str(o / "field.npz"), "--quiet"],
    "build-dataset": lambda p, o, rec, par: ["build-dataset", p, "--out", str(o / "dataset"), "--quiet"],
    "train": lambda p, o, rec, par: ["train", p, "--out-dir", str(o / "train"), "--no-progress"],
    "evaluate CHECKPOINT": lambda p, o, rec, par: ["evaluate", p, str(o), "--out", str(o / "eval"), "--quiet"],
    "evaluate DATASET": lambda p, o, rec, par: ["evaluate", p, "--out", str(o / "eval"), "--quiet"],
    "plan-eval": lambda p, o, rec, par: ["plan-eval", p, "--out", str(o / "plans"), "--no-figures"],
    "fuse --calibration": lambda p, o, rec, par: ["fuse", str(rec), "--out", str(o / "field.npz"), "--quiet",
                                                  "--calibration", p],
    "build-dataset --calibration": lambda p, o, rec, par: ["build-dataset", str(rec), "--out", str(o / "dataset"),
                                                           "--quiet", "--calibration", p],
    "evaluate --baseline": lambda p, o, rec, par: ["evaluate", str(o), "--out", str(o / "eval"), "--baseline", p,
                                                   "--quiet"],
    "train --init": lambda p, o, rec, par: ["train", str(_train_config(o)), "--init", p, "--out-dir", str(o / "train"),
                                            "--no-progress"],
    "synth-dataset --calibration": lambda p, o, rec, par: ["synth-dataset", "--out", str(o / "synthetic"), "--train",
                                                           "1", "--validation", "1", "--test", "0", "--calibration",
                                                           p, "--quiet"],
}

def _train_config(work: Path) -> Path:
    """A training config that loads (its dataset is an empty directory: training would fail later)."""
    (work / "dataset").mkdir(exist_ok=True)
    config = work / "train.yaml"
    config.write_text(f"dataset: {work / 'dataset'}\nout_dir: {work / 'run'}\n")
    return config


#: Commands whose bad path is where they write, with the kinds of path they cannot write to: a file
#: where a directory is wanted, a directory where a file is wanted, a path under a file, a symlink loop.
NOT_A_DIRECTORY = ("empty", "random-bytes", "under-a-file", "symlink-loop")
NOT_A_FILE = ("directory", "under-a-file", "symlink-loop")
OUTPUT_CASES: dict[str, tuple[Argv, tuple[str, ...]]] = {
    "synth --out": (lambda p, o, rec, par: ["synth", "--out", p, "--views", "2", "--gelsight-frames", "22",
                                            "--width", "32", "--height", "24", "--no-sheet"], NOT_A_DIRECTORY),
    "demo --out": (lambda p, o, rec, par: ["demo", "--out", p], NOT_A_DIRECTORY),
    "calibrate-gelsight --out": (lambda p, o, rec, par: ["calibrate-gelsight", "--synthetic-ball",
                                                         str(o / "ball.mcap"), "--presses", "2", "--out", p],
                                 NOT_A_FILE),
    "calibrate-gelsight --synthetic-ball": (lambda p, o, rec, par: ["calibrate-gelsight", "--synthetic-ball", p,
                                                                    "--presses", "2", "--out",
                                                                    str(o / "cal.safetensors")], NOT_A_FILE),
    "build-dataset --out": (lambda p, o, rec, par: ["build-dataset", str(rec), "--out", p, "--quiet"],
                            NOT_A_DIRECTORY),
    "evaluate --out": (lambda p, o, rec, par: ["evaluate", str(o), "--out", p, "--quiet"], NOT_A_DIRECTORY),
    "plan-eval --out": (lambda p, o, rec, par: ["plan-eval", str(o), "--out", p], NOT_A_DIRECTORY),
    "train --out-dir": (lambda p, o, rec, par: ["train", str(_train_config(o)), "--out-dir", p, "--no-progress"],
                        NOT_A_DIRECTORY),
    "train-pressure --out": (lambda p, o, rec, par: ["train-pressure", "--objects", "1", "--out", p], NOT_A_FILE),
    "fuse --out": (lambda p, o, rec, par: ["fuse", str(rec), "--out", p, "--quiet"], NOT_A_FILE),
    "synth-dataset --out": (lambda p, o, rec, par: ["synth-dataset", "--out", p, "--train", "1", "--validation", "0",
                                                    "--test", "0", "--quiet"], NOT_A_DIRECTORY),
}
OUTPUT_TABLE = [(case, kind) for case, (_, kinds) in sorted(OUTPUT_CASES.items()) for kind in kinds]


@pytest.fixture(autouse=True)
def fresh_logging():
    """``main`` configures logging once per process; give each case a handler on its own captured stderr."""
    root = logging.getLogger()
    saved = root.handlers[:]
    root.handlers.clear()
    yield
    root.handlers[:] = saved


def _files_under(path: Path) -> set[Path]:
    return {p for p in path.rglob("*") if p.is_file() and not p.is_symlink()}


def _check_one_failure(argv: list[str], case_dir: Path, capsys) -> str:
    """Run ``argv`` in-process; assert exit 1, one stderr line, no traceback, no file written. Returns the line."""
    before = _files_under(case_dir)
    status = cli.main(argv)
    captured = capsys.readouterr()
    lines = captured.err.strip().splitlines()
    assert status == EXIT_FAILURE, (status, captured.err[-2000:])
    assert len(lines) == 1, captured.err[-2000:]
    assert "Traceback" not in captured.err and lines[0].startswith(f"tactile-field {argv[0]}: error: ")
    assert _files_under(case_dir) == before, "a failed command left files behind"
    return lines[0]


@pytest.mark.parametrize("kind", sorted(BAD_INPUTS))
@pytest.mark.parametrize("case", sorted(INPUT_CASES))
def test_each_subcommand_refuses_each_bad_input_in_one_line(tmp_path, capsys, recording, planner_params,
                                                            case: str, kind: str) -> None:
    name, make = BAD_INPUTS[kind]
    bad = tmp_path / name
    make(bad)
    out = tmp_path / "out"
    out.mkdir()
    _check_one_failure(INPUT_CASES[case](str(bad), out, recording, planner_params), tmp_path, capsys)


@pytest.mark.parametrize(("case", "kind"), OUTPUT_TABLE)
def test_each_writing_subcommand_refuses_an_unwritable_output_in_one_line(tmp_path, capsys, recording,
                                                                          planner_params, case: str,
                                                                          kind: str) -> None:
    name, make = BAD_INPUTS[kind]
    bad = tmp_path / name
    make(bad)
    work = tmp_path / "work"
    work.mkdir()
    _check_one_failure(OUTPUT_CASES[case][0](str(bad), work, recording, planner_params), tmp_path, capsys)


def test_every_subcommand_is_in_the_table() -> None:
    commands = set(cli.build_parser()._subparsers._group_actions[0].choices)
    covered = {case.split()[0] for case in (*INPUT_CASES, *OUTPUT_CASES)}
    assert commands == covered


# ----------------------------------------------------------------------------------------------
# The policy itself


def test_expected_failures_and_bugs_are_told_apart() -> None:
    import safetensors
    import torch
    import yaml

    from tactile_field_ros_msg_adapters.recording.errors import RecordingError

    for exc in (ValidationError("x"), ValueError("x"), PermissionError(13, "Permission denied", "f"),
                IsADirectoryError(21, "Is a directory", "d"), OSError(28, "No space left on device"),
                MemoryError(), EOFError(), yaml.YAMLError("x"), safetensors.SafetensorError("x"),
                torch.OutOfMemoryError("x"), RecordingError("x")):
        assert is_expected(exc), exc
    for exc in (TypeError("x"), AttributeError("x"), KeyError("x"), RuntimeError("x"), AssertionError("x"),
                ZeroDivisionError(), IndexError("x")):
        assert not is_expected(exc), exc
    # a ValueError is a refusal where the package raises it, a bug where a library does (here numpy)
    from tactile_field_ros.synth.capture import CaptureConfig

    with pytest.raises(ValueError) as ours:
        CaptureConfig(views=0)
    with pytest.raises(ValueError) as numpy_bug:
        np.zeros(3) + np.zeros(4)
    assert is_expected(ours.value) and not is_expected(numpy_bug.value)
    for device in ("quantum", "cuda:x"):
        with pytest.raises(RuntimeError) as raised:
            torch.zeros(1, device=device)
        assert is_expected(raised.value), raised.value
    if not torch.cuda.is_available():
        with pytest.raises((AssertionError, RuntimeError)) as raised:
            torch.zeros(1, device="cuda:7")
        assert is_expected(raised.value), raised.value


def _failing_subcommand(monkeypatch, exc: BaseException) -> None:
    from tactile_field_ros_nodes.cli import info

    def fail(args):
        raise exc

    monkeypatch.setattr(info, "run", fail)


def test_a_bug_keeps_its_traceback_and_says_it_is_one(monkeypatch, capsys) -> None:
    _failing_subcommand(monkeypatch, AttributeError("'NoneType' object has no attribute 'stamp'"))
    assert cli.main(["info", "x.mcap"]) == EXIT_INTERNAL_ERROR
    err = capsys.readouterr().err
    assert err.startswith("Traceback (most recent call last):")
    assert err.strip().splitlines()[-1] == ("tactile-field info: internal error (a bug, not your input): please "
                                            "report it with the traceback above: AttributeError: 'NoneType' "
                                            "object has no attribute 'stamp'")


@pytest.mark.parametrize(("exc", "line"), [
    (OSError(28, "No space left on device", "/data/out.mcap"), "/data/out.mcap: No space left on device"),
    (PermissionError(13, "Permission denied", "a", None, "b"), "a: b: Permission denied"),
    (MemoryError(), "out of memory"),
    (EOFError(), "unexpected end of input"),
    (ValidationError("field: bad\n  second line"), "field: bad second line"),
])
def test_an_expected_failure_is_one_line(monkeypatch, capsys, exc: BaseException, line: str) -> None:
    _failing_subcommand(monkeypatch, exc)
    assert cli.main(["info", "x.mcap"]) == EXIT_FAILURE
    assert capsys.readouterr().err == f"tactile-field info: error: {line}\n"


# ----------------------------------------------------------------------------------------------
# Real processes: the exit path a shell sees


def _cli_process(argv: list[str], *, preexec: Callable[[], None] | None = None,
                 timeout_s: float = 120.0) -> subprocess.CompletedProcess:
    env = {**os.environ, "PYTHONPATH": str(REPO_ROOT)}
    return subprocess.run([sys.executable, "-m", "tactile_field_ros_nodes.cli", *argv], capture_output=True, text=True,
                          timeout=timeout_s, env=env, cwd=REPO_ROOT, preexec_fn=preexec)


def _assert_one_line_failure(proc: subprocess.CompletedProcess, command: str) -> str:
    lines = proc.stderr.strip().splitlines()
    assert proc.returncode == EXIT_FAILURE, proc.stderr[-2000:]
    assert len(lines) == 1 and lines[0].startswith(f"tactile-field {command}: error: "), proc.stderr[-2000:]
    return lines[0]


def test_a_process_exits_1_with_one_line_for_a_bad_file(tmp_path) -> None:
    bad = tmp_path / "params.yaml"
    _random(bad)
    line = _assert_one_line_failure(_cli_process(["run", str(bad)]), "run")
    assert str(bad) in line
    line = _assert_one_line_failure(_cli_process(["info", str(tmp_path)]), "info")
    assert str(tmp_path) in line


#: prctl(2) option and capability numbers of <linux/prctl.h> and <linux/capability.h>.
_PR_CAPBSET_DROP = 24
_CAP_DAC_OVERRIDE, _CAP_DAC_READ_SEARCH = 1, 2


def _without_permission_override() -> None:
    """Drop root's right to ignore file permissions (from the bounding set, so from the exec'd process)."""
    import ctypes

    libc = ctypes.CDLL(None, use_errno=True)
    for cap in (_CAP_DAC_OVERRIDE, _CAP_DAC_READ_SEARCH):
        libc.prctl(_PR_CAPBSET_DROP, cap, 0, 0, 0)


def test_an_unreadable_file_is_a_permission_error_line(tmp_path) -> None:
    """``chmod 000`` stops everyone but root; as root, the command runs without the capability that overrides it."""
    config = tmp_path / "train.yaml"
    config.write_text("dataset: nowhere\n")
    config.chmod(0o000)
    preexec = _without_permission_override if os.geteuid() == 0 else None
    probe = subprocess.run([sys.executable, "-c", f"open({str(config)!r}).read()"], capture_output=True,
                           preexec_fn=preexec, timeout=60)
    if probe.returncode == 0:
        pytest.skip("cannot make a file unreadable here (root keeps CAP_DAC_OVERRIDE)")
    for argv in (["run", str(config)], ["fuse", str(config), "--out", str(tmp_path / "field.npz")]):
        line = _assert_one_line_failure(_cli_process(argv, preexec=preexec), argv[0])
        assert "Permission denied" in line and str(config) in line, line
    assert not (tmp_path / "field.npz").exists()


def _small_file_limit() -> None:
    """A 64 KiB file-size limit: writes past it fail with EFBIG, as on a full disk (SIGXFSZ ignored)."""
    signal.signal(signal.SIGXFSZ, signal.SIG_IGN)
    resource.setrlimit(resource.RLIMIT_FSIZE, (64 * 1024, 64 * 1024))


def test_a_full_disk_is_one_line_and_leaves_no_partial_recording(tmp_path) -> None:
    out = tmp_path / "synth"
    proc = _cli_process(["synth", "--out", str(out), "--views", "2", "--gelsight-frames", "22", "--width", "64",
                         "--height", "48", "--no-sheet", "--quiet"], preexec=_small_file_limit)
    line = _assert_one_line_failure(proc, "synth")
    assert "File too large" in line and str(out) in line
    assert not list(out.glob("*.mcap*")), sorted(p.name for p in out.iterdir())


@pytest.mark.parametrize("link", ["same", "hard", "symbolic"])
def test_recording_over_the_replayed_file_is_refused(tmp_path, capsys, recording, planner_params, link: str) -> None:
    source = tmp_path / "capture.mcap"
    source.write_bytes(recording.read_bytes())
    target = {"same": source, "hard": tmp_path / "hard.mcap", "symbolic": tmp_path / "sym.mcap"}[link]
    if link == "hard":
        os.link(source, target)
    elif link == "symbolic":
        target.symlink_to(source.name)
    before = source.read_bytes()
    for argv in (["replay", str(source), "--params", str(planner_params)],
                 ["run", str(planner_params), "--recording", str(source), "--duration", "inf"]):
        assert cli.main([*argv, "--record", str(target), "--force", "--quiet"]) == EXIT_FAILURE
        err = capsys.readouterr().err.strip().splitlines()
        assert len(err) == 1 and "a recording being replayed" in err[0], err
        assert source.read_bytes() == before


def _manifest(**changes) -> dict:
    from tactile_field_ros.model.dataset import FORMAT, VERSION

    shard = "shard_00000.safetensors"
    base = {"format": FORMAT, "version": VERSION, "views": 2, "image_size": [8, 8], "grid_shape": [4, 4, 4],
            "objects": [{"id": "a", "kind": "heavy", "split": "test", "shard": shard}], "shards": [shard]}
    return {**base, **changes}


#: Damaged dataset manifests -> what the one error line says about them.
DAMAGED_MANIFESTS = [
    (b"\xff\xfe\x00garbage", "not a text file"),
    (b"[1, 2]", "expected a JSON object, got list"),
    (b"[" * 100_000 + b"]" * 100_000, "not valid JSON: nested too deeply to parse"),
    (_manifest(objects="x"), "'objects' must be a list, got str"),
    (_manifest(objects=[5]), r"objects\[0\] must be an object, got int"),
    (_manifest(objects=[{"id": 1, "split": "test", "shard": "s"}]), r"objects\[0\] needs a string 'id'"),
    (_manifest(objects=[{"id": "a", "split": "dev", "shard": "shard_00000.safetensors"}]), "split 'dev'"),
    (_manifest(objects=[{"id": "a", "split": "test", "shard": "other"}]), "shard 'other' is not in 'shards'"),
    (_manifest(views="3"), "'views' must be a positive integer"),
    (_manifest(image_size=[64]), "'image_size' must be a list of 2 positive integers"),
    (_manifest(grid_shape=[0, 4, 4]), "'grid_shape' must be a list of 3 positive integers"),
    (_manifest(shards={"a": 1}), "'shards' must be a list of file names"),
]


@pytest.mark.parametrize(("content", "problem"), DAMAGED_MANIFESTS)
def test_a_damaged_dataset_manifest_is_one_line_naming_it(tmp_path, capsys, content, problem: str) -> None:
    import json
    import re

    dataset = tmp_path / "dataset"
    dataset.mkdir()
    manifest = dataset / "manifest.json"
    manifest.write_bytes(content if isinstance(content, bytes) else json.dumps(content).encode())
    line = _check_one_failure(["evaluate", str(dataset), "--out", str(tmp_path / "eval"), "--baseline", "none",
                               "--quiet"], tmp_path, capsys)
    assert re.search(rf"{manifest}: .*{problem}", line), line


#: Training configs whose values have the wrong type -> the field the one error line names.
WRONG_TRAIN_CONFIGS = [
    ("dataset: [1]", r"dataset: expected a string, got \[1\]"),
    ("out_dir: 7", "out_dir: expected a string, got 7"),
    ("lr: abc", "lr: expected a finite number, got 'abc'"),
    ("max_minutes: .inf", "max_minutes: expected float | None, got inf"),
    ("betas: [0.9, x]", r"betas: expected tuple\[float, float\]"),
    ("freeze: [1]", r"freeze: expected list\[str\], got \[1\]"),
    ("amp: 1", "amp: expected a bool, got 1"),
    ("lr_multipliers: {encoder: fast}", r"lr_multipliers: expected dict\[str, float\]"),
]


@pytest.mark.parametrize(("line", "problem"), WRONG_TRAIN_CONFIGS)
def test_a_train_config_value_of_the_wrong_type_is_one_line(tmp_path, capsys, line: str, problem: str) -> None:
    import re

    config = tmp_path / "train.yaml"
    values = {"dataset": str(tmp_path / "dataset"), "out_dir": str(tmp_path / "run")}
    key = line.split(":")[0]
    config.write_text("".join(f"{k}: {v}\n" for k, v in values.items() if k != key) + line + "\n")
    out = _check_one_failure(["train", str(config), "--no-progress"], tmp_path, capsys)
    assert re.search(f"train config {problem}", out), out


def _damaged_field(kind: str, path: Path) -> None:
    """A field file (tactile_field_ros.field_io) damaged in one way."""
    import json

    from tactile_field_ros.field_io import FIELD_FORMAT, save_field
    from tactile_field_ros.types import VoxelGrid

    grid = VoxelGrid(np.zeros((4, 4, 4)), np.full(3, -1.0), np.ones(3), frame_id="object", stamp=0)
    good = save_field(path, grid, {"kind": "plant"}).read_bytes()
    arrays = {"values": np.zeros((4, 4, 4)), "bounds_min": np.full(3, -1.0), "bounds_max": np.ones(3)}
    if kind == "empty":
        path.write_bytes(b"")
    elif kind == "cut-off":
        path.write_bytes(good[: len(good) // 2])
    elif kind == "metadata-list":
        np.savez(path, metadata=np.array("[1]"), **arrays)
    elif kind == "metadata-deep":
        np.savez(path, metadata=np.array("[" * 100_000 + "]" * 100_000), **arrays)
    elif kind == "no-frame":
        np.savez(path, metadata=np.array(json.dumps({"format": FIELD_FORMAT, "stamp": 0})), **arrays)


@pytest.mark.parametrize(("kind", "problem"), [
    ("empty", "cannot read field file"), ("cut-off", "cannot read field file"),
    ("metadata-list", "field metadata: expected a JSON object, got list"),
    ("metadata-deep", "field metadata: not valid JSON: nested too deeply to parse"),
    ("no-frame", "field metadata needs a string 'frame_id'"),
])
def test_a_damaged_field_file_is_one_line_naming_it(tmp_path, capsys, kind: str, problem: str) -> None:
    gt = tmp_path / "fields" / "plant-0" / "gt.npz"
    gt.parent.mkdir(parents=True)
    _damaged_field(kind, gt)
    line = _check_one_failure(["plan-eval", str(tmp_path / "fields"), "--out", str(tmp_path / "plans"),
                               "--no-figures"], tmp_path, capsys)
    assert f"{gt}: {problem}" in line, line


@pytest.mark.parametrize("kind", ["empty", "cut-off"])
def test_a_damaged_density_grid_is_one_line_naming_it(tmp_path, capsys, recording, kind: str) -> None:
    density = tmp_path / "density.npz"
    _damaged_field(kind, density)
    weights = REPO_ROOT / "tactile_field_ros" / "sensors" / "weights" / "feats_unet_small.safetensors"
    line = _check_one_failure(["fuse", str(recording), "--out", str(tmp_path / "field.npz"), "--quiet",
                               "--estimator", "learned", "--weights", str(weights), "--density", str(density)],
                              tmp_path, capsys)
    assert f"{density}: cannot read as a density grid .npz" in line, line


@pytest.mark.parametrize("argv", [
    ["synth", "--objects", "x", "--out", "o"],
    ["synth"],
    ["plan-eval", "fields", "--tau", "nan"],
    ["plan-eval", "fields", "--time-limit", "inf"],
    ["evaluate", "dataset", "--out", "o", "--taus", "0.1", "nan"],
    ["train-pressure", "--out", "u.safetensors", "--lr", "nan"],
    ["calibrate-gelsight", "--synthetic-ball", "b.mcap", "--out", "c.safetensors", "--modulus=-inf"],
    ["nonesuch"],
])
def test_a_command_line_that_does_not_parse_is_one_line_and_exit_2(tmp_path, capsys, argv) -> None:
    """Plain argparse prints the whole usage block first; here a usage error is one line, naming --help."""
    with pytest.raises(SystemExit) as exc:
        cli.main(argv)
    assert exc.value.code == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "error: " in err[0] and "--help)" in err[0], err
    if any(v.endswith(("nan", "inf")) for v in argv):
        assert "expected a finite number" in err[0]


@pytest.mark.parametrize(("option", "value", "problem"), [
    ("--grid", "100000", "--grid: 100000 is outside [4, 512]"),
    ("--grid", "2", "--grid: 2 is outside [4, 512]"),
    ("--gelsight-frames", "0", "--gelsight-frames: expected an integer in [1, "),
    ("--seed", "-1", "--seed: must be >= 0"),
])
def test_demo_refuses_bad_sizes_before_its_first_stage(tmp_path, capsys, option: str, value: str, problem: str) -> None:
    out = tmp_path / "demo"
    line = _check_one_failure(["demo", "--out", str(out), option, value], tmp_path, capsys)
    assert problem in line and not out.exists(), line


@pytest.mark.parametrize(("option", "value", "problem"), [
    ("--grid", "100000", "--grid: 100000 is outside [4, 512]"),
    ("--image-size", "100000", "--image-size: at most 4096, got 100000"),
    ("--views", "99999999", "--views: at most 10000, got 99999999"),
])
def test_build_dataset_refuses_sizes_it_cannot_allocate(tmp_path, capsys, recording, option: str, value: str,
                                                        problem: str) -> None:
    line = _check_one_failure(["build-dataset", str(recording), "--out", str(tmp_path / "dataset"), option, value,
                               "--quiet"], tmp_path, capsys)
    assert problem in line, line


@pytest.mark.parametrize(("options", "problem"), [
    (["--trials", "0"], "--trials: must be a positive integer, got 0"),
    (["--time-limit", "0"], "--time-limit: 0.0 is outside [0.01, 600.0]"),
    (["--tau", "0.1", "2"], "--tau: 2.0 is outside [0.0, 1.0]"),
    (["--seed", "-1"], "--seed: -1 is outside [0, 2147483647]"),
])
def test_plan_eval_takes_the_planner_nodes_ranges(tmp_path, capsys, options, problem: str) -> None:
    from tactile_field_ros.field_io import save_field
    from tactile_field_ros.types import VoxelGrid

    grid = VoxelGrid(np.zeros((8, 8, 8)), np.full(3, -1.0), np.ones(3), frame_id="object", stamp=0)
    for method in ("gt", "ours"):
        save_field(tmp_path / "fields" / "plant-0" / f"{method}.npz", grid, {"kind": "plant"})
    line = _check_one_failure(["plan-eval", str(tmp_path / "fields"), "--out", str(tmp_path / "plans"),
                               "--no-figures", *options], tmp_path, capsys)
    assert problem in line, line


@pytest.mark.parametrize(("options", "problem"), [
    (["--taus", "0.1", "2"], "--taus: 2.0 is outside [0.0, 1.0]"),
    (["--objects", "0"], "--objects: must be a positive integer, got 0"),
    (["--objects", "-1"], "--objects: must be a positive integer, got -1"),
])
def test_evaluate_refuses_bad_options_before_reading_the_dataset(tmp_path, capsys, options, problem: str) -> None:
    line = _check_one_failure(["evaluate", str(tmp_path / "nowhere"), "--out", str(tmp_path / "eval"), "--quiet",
                               *options], tmp_path, capsys)
    assert problem in line, line


def test_a_recording_given_twice_is_refused(tmp_path, capsys, recording, planner_params) -> None:
    link = tmp_path / "again.mcap"
    link.symlink_to(recording)
    for twice in ([str(recording), str(recording)], [str(recording), str(link)]):
        line = _check_one_failure(["replay", *twice, "--params", str(planner_params), "--quiet"], tmp_path, capsys)
        assert f"recording {twice[1]}: is {recording} again" in line, line


def _small_address_space() -> None:
    """1.5 GiB of address space: a 4096x4096 render's arrays no longer fit, as on a small machine."""
    limit = 1536 * 2**20
    resource.setrlimit(resource.RLIMIT_AS, (limit, limit))


def test_running_out_of_memory_is_one_line_and_leaves_no_partial_recording(tmp_path) -> None:
    out = tmp_path / "synth"
    proc = _cli_process(["synth", "--out", str(out), "--views", "1", "--gelsight-frames", "1", "--width", "4096",
                         "--height", "4096", "--no-sheet", "--quiet"], preexec=_small_address_space)
    line = _assert_one_line_failure(proc, "synth")
    assert line.startswith("tactile-field synth: error: out of memory: "), line
    assert not list(out.glob("*")), sorted(p.name for p in out.iterdir())


@pytest.mark.parametrize(("text", "problem"), [
    ("", "expected a mapping at the top level"),
    ("dataset: [1\n", "not valid YAML: while parsing a flow sequence"),
    ("dataset: " + "[" * 50_000 + "]" * 50_000 + "\n", "nested too deeply to parse"),
])
def test_a_train_config_that_does_not_parse_is_one_line_naming_it(tmp_path, capsys, text: str, problem: str) -> None:
    config = tmp_path / "train.yaml"
    config.write_text(text)
    line = _check_one_failure(["train", str(config), "--no-progress"], tmp_path, capsys)
    assert f"train config {config}: {problem}" in line, line


@pytest.fixture(scope="module")
def calibration_file(tmp_path_factory) -> Path:
    """A real GelSight calibration (a 2-press simulated session), whose metadata the damage cases rewrite."""
    work = tmp_path_factory.mktemp("calibration")
    out = work / "cal.safetensors"
    assert cli.main(["calibrate-gelsight", "--synthetic-ball", str(work / "ball.mcap"), "--presses", "2",
                     "--out", str(out)]) == 0
    return out


@pytest.mark.parametrize(("settings", "problem"), [
    (None, "metadata 'settings': not valid JSON"),
    ("[1]", "metadata 'settings': expected a JSON object, got list"),
    ("[" * 100_000 + "]" * 100_000, "metadata 'settings': not valid JSON: nested too deeply to parse"),
    ({"blur_px": "abc"}, "metadata 'settings': 'blur_px' must be a finite number, got 'abc'"),
])
def test_a_calibration_with_damaged_settings_is_one_line_naming_it(tmp_path, capsys, recording, calibration_file,
                                                                   settings, problem: str) -> None:
    import json

    from safetensors import safe_open
    from safetensors.numpy import load_file, save_file

    with safe_open(str(calibration_file), framework="numpy") as f:
        meta = dict(f.metadata())
    if settings is None:
        del meta["settings"]
    elif isinstance(settings, dict):
        meta["settings"] = json.dumps({**json.loads(meta["settings"]), **settings})
    else:
        meta["settings"] = settings
    damaged = tmp_path / "damaged.safetensors"
    save_file(load_file(str(calibration_file)), str(damaged), metadata=meta)
    line = _check_one_failure(["fuse", str(recording), "--out", str(tmp_path / "field.npz"), "--quiet",
                               "--calibration", str(damaged)], tmp_path, capsys)
    assert f"GelSight calibration {damaged}: {problem}" in line, line


@pytest.mark.parametrize(("config", "problem"), [
    ("", "not valid JSON"), ("[1]", "expected a JSON object, got list"),
    ("[" * 100_000 + "]" * 100_000, "not valid JSON: nested too deeply to parse"),
])
def test_unet_weights_with_a_damaged_config_are_one_line_naming_it(tmp_path, capsys, recording, config: str,
                                                                    problem: str) -> None:
    import shutil

    weights = tmp_path / "unet.safetensors"
    shutil.copy(REPO_ROOT / "tactile_field_ros" / "sensors" / "weights" / "feats_unet_small.safetensors", weights)
    (tmp_path / "unet.json").write_text(config)
    line = _check_one_failure(["fuse", str(recording), "--out", str(tmp_path / "field.npz"), "--quiet",
                               "--estimator", "learned", "--weights", str(weights)], tmp_path, capsys)
    assert f"{tmp_path / 'unet.json'}: {problem}" in line, line
