# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Each of the seven executables, installed by ``colcon build``, under the real ROS 2 Jazzy core.

Per executable: ``ros2 run`` with its defaults (in a namespace of its own, so the checks see only
this node) and with every file in ``params/`` that names it (started alongside); ``ros2 node list``,
``ros2 topic list -t`` and ``ros2 param describe`` show what ``docs/nodes.md`` says (both come from
``tactile_field_ros_nodes.describe.node_entries``); SIGINT stops every run with exit 0 and no traceback. A run that
cannot start for lack of a device or file says so in one line and exits non-zero; another run then
passes the file it needs. Every process is group-killed at the end, the CLI runs ``--no-daemon``.
"""

from __future__ import annotations

import re
import time
from pathlib import Path

import numpy as np
import pytest
import yaml

from tactile_field_ros_nodes.describe import node_entries
from tactile_field_ros_nodes.param_specs import READ_ONLY_NOTE
from tactile_field_ros_nodes.rclpy_host import EXIT_REFUSED

PARAMS_DIR = Path(__file__).resolve().parents[1] / "params"
ENTRIES = {e.name: e for e in node_entries()}
#: Generous on a loaded 2-core machine; a healthy start takes a few seconds (torch for the predictor).
START_TIMEOUT_S = 120
CLI_TIMEOUT_S = 60

#: Files in params/ that a run cannot start with here, and the one line that says why.
REFUSALS = {
    ("camera", "capture.yaml"): "camera: parameter 'device_index': cannot open camera 0",
    ("camera", "inference.yaml"): "camera: parameter 'device_index': cannot open camera 0",
    ("gelsight", None): "gelsight: parameter 'calibration_file': required by the classical estimator",
    ("gelsight", "capture.yaml"): "gelsight_calibration.safetensors",
    ("gelsight", "replay.yaml"): "gelsight_calibration.safetensors",
    ("tactile_fusion", "capture.yaml"): "object_density.npz",
    ("tactile_fusion", "replay.yaml"): "object_density.npz",
}

#: Per-run extra arguments that keep the test on this machine: the relay joins its multicast group
#: on loopback only (binding to a port just listens).
LOOPBACK_ONLY = {"mocap_relay": ["-p", "local_address:=127.0.0.1"]}


def params_files_naming(exe: str) -> list[str]:
    """The files in params/ with a block for ``exe``."""
    return sorted(p.name for p in PARAMS_DIR.glob("*.yaml") if exe in (yaml.safe_load(p.read_text()) or {}))


def _ros_run(exe: str, extra: list[str]) -> list[str]:
    return ["ros2", "run", "tactile_field_ros", exe, "--ros-args", *extra]


def _share_params(env: dict[str, str], name: str) -> str:
    prefix = Path(env["AMENT_PREFIX_PATH"].split(":")[0])
    path = prefix / "share" / "tactile_field_ros" / "params" / name
    assert path.is_file(), f"{name} is not installed to share/"
    return str(path)


def _cli(env: dict[str, str], *args: str) -> str:
    from ros2_support import run_bounded

    done = run_bounded(["ros2", *args], env, timeout_s=CLI_TIMEOUT_S)
    assert done.returncode == 0, f"ros2 {' '.join(args)} failed ({done.returncode}):\n{done.output[-2000:]}"
    return done.output


def _parse_describe(text: str) -> dict[str, dict[str, str]]:
    """``ros2 param describe`` output -> {name: {"Type": ..., "Description": ..., "Min value": ...}}."""
    out: dict[str, dict[str, str]] = {}
    current: dict[str, str] = {}
    for line in text.splitlines():
        if line.startswith("Parameter name: "):
            current = out.setdefault(line.split(": ", 1)[1].strip(), {})
        elif ": " in line and current is not None:
            key, value = line.strip().split(": ", 1)
            current[key] = value
    return out


def check_node_matches_docs(env: dict[str, str], exe: str, namespace: str) -> None:
    """ros2 node list / topic list / param describe against the reference of ``exe``."""
    entry = ENTRIES[exe]
    fqn = f"{namespace}/{exe}"
    deadline = time.monotonic() + START_TIMEOUT_S
    while fqn not in _cli(env, "node", "list", "--no-daemon", "--spin-time", "2").split():
        assert time.monotonic() < deadline, f"{fqn} never appeared in ros2 node list"
    topics = dict(re.findall(r"^(\S+) \[(\S+)\]$", _cli(env, "topic", "list", "--no-daemon", "--spin-time", "2",
                                                          "-t"), re.M))
    for t in entry.topics:
        resolved = t.topic if t.topic.startswith("/") else f"{namespace}/{t.topic}"
        assert topics.get(resolved) == t.typename, f"{exe}: {resolved} [{t.typename}] not in {topics}"
    names = [s.name for s in entry.parameters]
    described = _parse_describe(_cli(env, "param", "describe", "--no-daemon", fqn, *names))
    for spec in entry.parameters:
        got = described[spec.name]
        assert got["Type"] == spec.type_name, (exe, spec.name, got)
        assert got["Description"] == spec.ros_description, (exe, spec.name, got)
        assert ("Read only" in got) == (not spec.live), (exe, spec.name, got)
        if not spec.live:
            assert READ_ONLY_NOTE in got["Description"]
        if spec.choices:
            assert got["Additional constraints"] == "one of: " + ", ".join(map(str, spec.choices)), (exe, got)
        if spec.ros_range is not None:
            assert float(got["Min value"]) == pytest.approx(spec.ros_range[0]), (exe, spec.name, got)
            assert float(got["Max value"]) == pytest.approx(spec.ros_range[1]), (exe, spec.name, got)


def assert_stopped_cleanly(name: str, result) -> None:
    assert result.returncode == 0, f"{name}: exit {result.returncode} on SIGINT:\n{result.output[-3000:]}"
    assert "Traceback" not in result.output and "ExternalShutdownException" not in result.output, result.output
    assert "stopped" in result.output, f"{name}: on_shutdown did not run:\n{result.output[-2000:]}"


def assert_refused(name: str, result, expected: str) -> None:
    assert result.returncode == EXIT_REFUSED, f"{name}: exit {result.returncode}:\n{result.output[-3000:]}"
    assert "Traceback" not in result.output, result.output
    lines = [line for line in result.output.splitlines() if line and not line.startswith("[ros2run]")]
    assert len(lines) == 1 and expected in lines[0], f"{name}: expected one line naming {expected!r}, got {lines}"


def run_executable(env: dict[str, str], tmp_path: Path, exe: str, extra_runs: dict[str, list[str]] | None = None,
                   cwd: Path | None = None) -> dict:
    """Start ``exe`` with its defaults, each params file naming it and ``extra_runs``; check and stop all."""
    from ros2_support import RosProcess

    namespace = f"/t_{exe}"
    runs: dict[str, tuple[list[str], str | None]] = {
        "defaults": (_ros_run(exe, ["-r", f"__ns:={namespace}"]), REFUSALS.get((exe, None)))}
    for name in params_files_naming(exe):
        runs[name] = (_ros_run(exe, ["--params-file", _share_params(env, name), *LOOPBACK_ONLY.get(exe, [])]),
                      REFUSALS.get((exe, name)))
    for name, extra in (extra_runs or {}).items():
        runs[name] = (_ros_run(exe, ["-r", f"__ns:=/t_{exe}_{name}", *extra]), None)
    procs = {name: RosProcess(cmd, env, cwd=cwd, log_path=tmp_path / f"{exe}-{name}.log")
             for name, (cmd, _) in runs.items()}
    results = {}
    try:
        for name, (_, refusal) in runs.items():
            if refusal is not None:
                assert_refused(f"{exe} {name}", procs[name].wait(START_TIMEOUT_S), refusal)
            else:
                assert procs[name].wait_for_output(f"{exe} ready", START_TIMEOUT_S), (
                    f"{exe} {name} did not start:\n{procs[name].output_so_far()[-3000:]}")
        if REFUSALS.get((exe, None)) is None:
            check_node_matches_docs(env, exe, namespace)
        for name, (_, refusal) in runs.items():
            if refusal is None:
                results[name] = procs[name].stop()
                assert_stopped_cleanly(f"{exe} {name}", results[name])
    finally:
        for proc in procs.values():
            proc.stop()
        from ros2_support import run_bounded

        run_bounded(["ros2", "daemon", "stop"], env, timeout_s=30)
    return results


def test_camera(ros2_install: dict[str, str], tmp_path: Path) -> None:
    run_executable(ros2_install, tmp_path, "camera")


def test_gelsight_needs_a_calibration_and_starts_with_the_shipped_learned_weights(
        ros2_install: dict[str, str], tmp_path: Path) -> None:
    site = Path(ros2_install["PYTHONPATH"].split(":")[0])
    weights = site / "tactile_field_ros" / "sensors" / "weights" / "feats_unet_small.safetensors"
    assert weights.is_file()
    run_executable(ros2_install, tmp_path, "gelsight",
                   {"learned": ["-p", "estimator:=learned", "-p", f"weights_file:={weights}"]})


def test_mocap_relay(ros2_install: dict[str, str], tmp_path: Path) -> None:
    run_executable(ros2_install, tmp_path, "mocap_relay")


def test_tactile_fusion_needs_a_density_file_for_the_capture_files(ros2_install: dict[str, str],
                                                                   tmp_path: Path) -> None:
    from tactile_field_ros.fusion.density import DensityGrid, save_density_grid

    density = save_density_grid(tmp_path / "object_density.npz",
                                DensityGrid(np.ones((4, 4, 4), np.float32), np.zeros(3) - 0.1, np.zeros(3) + 0.1))
    run_executable(ros2_install, tmp_path, "tactile_fusion", {"density": ["-p", f"density_file:={density}"]})


def test_field_predictor(ros2_install: dict[str, str], tmp_path: Path) -> None:
    run_executable(ros2_install, tmp_path, "field_predictor")


def test_planner(ros2_install: dict[str, str], tmp_path: Path) -> None:
    run_executable(ros2_install, tmp_path, "planner")


def test_recorder_finishes_its_file_on_sigint(ros2_install: dict[str, str], tmp_path: Path) -> None:
    from tactile_field_ros_msg_adapters.recording.reader import open_recording

    run_executable(ros2_install, tmp_path, "recorder", cwd=tmp_path)
    recording = tmp_path / "recording.mcap"
    assert recording.is_file(), "the recorder wrote no file"
    assert open_recording(recording).complete, "the recording has no summary/footer: not closed on SIGINT"


def test_a_parameter_file_rcl_cannot_read_is_refused_in_one_line(ros2_install: dict[str, str],
                                                                  tmp_path: Path) -> None:
    from ros2_support import run_bounded

    mixed = tmp_path / "mixed.yaml"
    mixed.write_text("planner:\n  ros__parameters:\n    start: [1, 2.5, 0]\n")  # rcl: one type per list
    for path, expected in ((mixed, "Sequence should be of same type"), (tmp_path / "missing.yaml", "opening")):
        result = run_bounded(_ros_run("planner", ["--params-file", str(path)]), ros2_install, START_TIMEOUT_S)
        assert result.returncode == EXIT_REFUSED, result.output[-3000:]
        assert "Traceback" not in result.output, result.output
        ours = [line for line in result.output.splitlines() if line.startswith("planner: ")]
        assert len(ours) == 1 and str(path) in ours[0] and expected in ours[0], result.output
