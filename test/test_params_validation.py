# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Parameters from untrusted files: non-finite numbers, wrong shapes, graphs without nodes, --duration.

Each bad input must be one ValidationError (or one CLI error line) naming the file and the key,
never a TypeError, AttributeError, KeyError or OverflowError from deep inside.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pytest

from tactile_field_ros.types import PressureMap
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes import cli
from tactile_field_ros_nodes.component import param, params_from_mapping, takes_nonfinite, validate_params
from tactile_field_ros_nodes.graph import build_components, load_parameter_file
from tactile_field_ros_nodes.graph_runner import run_graph
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.planner import PlannerParams
from tactile_field_ros_nodes.tactile_fusion import FusionParams


@dataclass(frozen=True)
class LimitParams:
    gain: float = param(0.5, "a factor", low=0.0, high=1.0)
    unbounded: float = param(1.0, "a number without a range")
    timeout_s: float = takes_nonfinite(param(math.inf, "give up after this long; inf: never", low=0.0))
    offsets: list = param([0.0, 0.0], "two offsets")
    names: list = param(["a"], "names")
    anything: list = param([], "numbers or strings")


@pytest.mark.parametrize("key", ["gain", "unbounded"])
@pytest.mark.parametrize("value", [math.nan, math.inf, -math.inf])
def test_non_finite_floats_are_refused_naming_the_parameter(key: str, value: float) -> None:
    with pytest.raises(ValidationError, match=rf"parameter '{key}' of LimitParams: expected a finite number"):
        params_from_mapping(LimitParams, {key: value})
    with pytest.raises(ValidationError, match=rf"'{key}'.*finite"):
        validate_params(LimitParams(**{key: value}))


def test_a_parameter_marked_for_it_takes_inf_and_nan_but_keeps_its_range() -> None:
    assert params_from_mapping(LimitParams, {"timeout_s": math.inf}).timeout_s == math.inf
    assert math.isnan(params_from_mapping(LimitParams, {"timeout_s": math.nan}).timeout_s)
    with pytest.raises(ValidationError, match=r"'timeout_s'.*outside \[0.0, None\]"):
        params_from_mapping(LimitParams, {"timeout_s": -math.inf})


def test_list_elements_are_checked_for_type_and_finiteness() -> None:
    assert params_from_mapping(LimitParams, {"offsets": [1, 2]}).offsets == [1.0, 2.0]  # YAML ints widen
    assert params_from_mapping(LimitParams, {"offsets": (0.5, 1.5)}).offsets == [0.5, 1.5]  # rclpy gives tuples
    assert params_from_mapping(LimitParams, {"anything": ["x", "y"]}).anything == ["x", "y"]
    for key, value, problem in [
        ("offsets", [0.0, math.nan], "element 1: expected a finite number"),
        ("offsets", ["a", 1.0], "element 0: expected a number"),
        ("offsets", 5, "expected a list"),
        ("names", [1], "element 0: expected a string"),
        ("anything", [[1.0]], "expected a list of numbers, of strings or of bools"),
        ("anything", [1.0, "x"], "expected a list of numbers, of strings or of bools"),
        ("anything", [math.inf], "expected finite numbers"),
        ("gain", {"x": 1}, "expected a number"),
        ("gain", 10**400, "1000.*0000 is too large for a float"),
    ]:
        with pytest.raises(ValidationError, match=rf"parameter '{key}' of LimitParams: {problem}"):
            params_from_mapping(LimitParams, {key: value})


def test_the_shipped_nodes_refuse_nan_from_a_parameter_file(tmp_path) -> None:
    path = tmp_path / "nan.yaml"
    path.write_text("tactile_fusion:\n  ros__parameters:\n    radius: .nan\n")
    with pytest.raises(ValidationError, match=rf"{path}: node 'tactile_fusion': parameter 'radius'.*finite"):
        build_components(path)
    with pytest.raises(ValidationError, match="'max_pose_gap_s'.*finite"):
        FusionParams(max_pose_gap_s=math.nan) and validate_params(FusionParams(max_pose_gap_s=math.nan))
    with pytest.raises(ValidationError, match="'start'.*element 2.*finite"):
        params_from_mapping(PlannerParams, {"start": [0.0, 0.0, math.inf]})


def test_a_mapping_of_the_wrong_shape_is_one_validation_error() -> None:
    with pytest.raises(ValidationError, match="PlannerParams: parameters must be a mapping"):
        params_from_mapping(PlannerParams, ["tau", 0.1])
    with pytest.raises(ValidationError, match="PlannerParams: parameter names must be strings, got 3"):
        params_from_mapping(PlannerParams, {3: 0.1, "tau": 0.1})


#: (file text, what the one-line error must say after the file name).
MALFORMED_FILES = [
    ("camera:\n  ros__parameters:\n    - width\n", "node 'camera': 'ros__parameters' must be a mapping"),
    ("1:\n  ros__parameters: {}\n", "node names must be non-empty strings, got 1"),
    ("null:\n  ros__parameters: {}\n", "node names must be non-empty strings, got None"),
    ("/**: 5\ncamera:\n  ros__parameters: {}\n", "node '/\\*\\*' has no 'ros__parameters' block"),
    ("/**:\n  ros__parameters: [1]\ncamera:\n  ros__parameters: {}\n", "node '/\\*\\*': 'ros__parameters' must be"),
    ("camera:\n  ros__parameters:\n    7: 1\n", "node 'camera': parameter names must be strings, got 7"),
    ("camera: [1, 2]\n", "node 'camera' has no 'ros__parameters' block"),
    ("- camera\n", "expected a mapping of node names, got list"),
    ("camera:\n  ros__parameters:\n    width: [unclosed\n", "not valid YAML"),
    ("camera:\n  ros__parameters: {}\n/camera:\n  ros__parameters: {}\n", "node 'camera' is given twice"),
    ("camera: " + "[" * 50_000 + "]" * 50_000 + "\n", "not valid YAML: nested too deeply to parse"),
]


@pytest.mark.parametrize(("text", "problem"), MALFORMED_FILES)
def test_malformed_parameter_files_name_the_file_and_key(tmp_path, text: str, problem: str) -> None:
    path = tmp_path / "params.yaml"
    path.write_text(text)
    with pytest.raises(ValidationError, match=rf"^{path}: {problem}") as exc:
        load_parameter_file(path)
    assert "\n" not in str(exc.value)


#: Node parameters of the wrong type, checked before any node is built (mocap_relay would bind a socket).
WRONG_TYPES = [
    ("mocap_relay", "bodies: 5", "parameter 'bodies' of MocapRelayParams: expected a list, got 5"),
    ("mocap_relay", "bodies: [1, 2]", "parameter 'bodies' of MocapRelayParams: element 0: expected a string"),
    ("planner", "start: {x: 1}", "parameter 'start' of PlannerParams: expected a list"),
    ("planner", "tau: [0.1]", "parameter 'tau' of PlannerParams: expected a number"),
    ("planner", "time_limit: 1.0e+400", "parameter 'time_limit' of PlannerParams: expected a finite number"),
    ("camera", "width: 640.5", "parameter 'width' of CameraParams: expected an integer"),
    ("camera", "source: [synthetic]", "parameter 'source' of CameraParams: expected a string"),
    ("nonesuch", "x: 1", "unknown node 'nonesuch'"),
]


@pytest.mark.parametrize(("node", "line", "problem"), WRONG_TYPES)
def test_wrong_parameter_types_name_the_file_node_and_parameter(tmp_path, node: str, line: str, problem: str) -> None:
    path = tmp_path / "params.yaml"
    path.write_text(f"{node}:\n  ros__parameters:\n    {line}\n")
    with pytest.raises(ValidationError, match=rf"^{path}: .*{problem}"):
        build_components(path)


def test_a_file_that_is_not_text_is_named(tmp_path) -> None:
    path = tmp_path / "params.yaml"
    path.write_bytes(np.random.default_rng(0).bytes(512))
    with pytest.raises(ValidationError, match=rf"^{path}: not "):
        load_parameter_file(path)


def test_a_graph_that_selects_no_node_is_refused(tmp_path) -> None:
    empty = tmp_path / "empty.yaml"
    empty.write_text("# nothing here\n")
    with pytest.raises(ValidationError, match=rf"{empty}: selects no node"):
        build_components(empty)
    planner = tmp_path / "planner.yaml"
    planner.write_text("planner:\n  ros__parameters:\n    tau: 0.1\n")
    with pytest.raises(ValidationError, match=r"no node\(s\) \['camera'\] in the file; it has \['planner'\]"):
        build_components(planner, only=["camera"])
    with pytest.raises(ValidationError, match="selects no node"):
        build_components(planner, only=[])
    assert [c.name for c in build_components(planner, only=["planner"])] == ["planner"]


def _one_error_line(capsys) -> str:
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1, err
    return err[0]


def test_run_and_replay_refuse_a_graph_without_nodes(tmp_path, capsys) -> None:
    empty = tmp_path / "empty.yaml"
    empty.write_text("")
    assert cli.main(["run", str(empty), "--quiet"]) == 1
    assert "selects no node" in _one_error_line(capsys)
    planner = tmp_path / "planner.yaml"
    planner.write_text("planner:\n  ros__parameters:\n    tau: 0.1\n")
    assert cli.main(["run", str(planner), "--nodes", "camera", "--quiet"]) == 1
    assert "no node(s) ['camera']" in _one_error_line(capsys)
    rec = _pressure_recording(tmp_path)
    assert cli.main(["replay", str(rec), "--params", str(planner), "--nodes", ",", "--quiet"]) == 1
    assert "no node(s) ['', '']" in _one_error_line(capsys)


def _pressure_recording(tmp_path):
    """A real MCAP file of 5 pressure maps over 0.4 s (the planner graph ignores them)."""
    path = tmp_path / "pressure.mcap"
    stamps = [1_000_000_000 + i * 100_000_000 for i in range(5)]
    record_stream([("gelsight/pressure", t, PressureMap(t, "gelsight_skin", np.zeros((24, 32), np.float32)))
                   for t in stamps], path)
    return path


@pytest.mark.parametrize("duration", ["nan", "0", "-1", "1e-12", "1e300", "-inf"])
def test_run_refuses_a_duration_that_is_not_a_span(tmp_path, capsys, duration: str) -> None:
    planner = tmp_path / "planner.yaml"
    planner.write_text("planner:\n  ros__parameters:\n    tau: 0.1\n")
    assert cli.main(["run", str(planner), f"--duration={duration}", "--quiet"]) == 1
    assert "--duration: must be a number of seconds in [1e-09, " in _one_error_line(capsys)


def test_run_with_duration_inf_runs_until_the_recordings_end(tmp_path, capsys) -> None:
    planner = tmp_path / "planner.yaml"
    planner.write_text("planner:\n  ros__parameters:\n    tau: 0.1\n")
    assert cli.main(["run", str(planner), "--duration", "inf", "--quiet"]) == 1
    assert "--duration inf runs until the recordings end" in _one_error_line(capsys)
    rec = _pressure_recording(tmp_path)
    out = tmp_path / "out.mcap"
    assert cli.main(["run", str(planner), "--recording", str(rec), "--duration", "inf", "--record", str(out),
                     "--quiet"]) == 0
    assert "nodes: planner" in capsys.readouterr().out
    from tactile_field_ros_msg_adapters.recording.reader import open_recording

    assert {t.name: t.count for t in open_recording(out).topics()}["/gelsight/pressure"] == 5


def test_run_graph_refuses_a_float_duration(tmp_path) -> None:
    planner = tmp_path / "planner.yaml"
    planner.write_text("planner:\n  ros__parameters:\n    tau: 0.1\n")
    with pytest.raises(ValidationError, match="duration_ns: expected an integer"):
        run_graph(planner, duration_ns=math.inf, progress=False)
    assert run_graph(planner, duration_ns=10**9, progress=False).components[0].name == "planner"


def test_the_rclpy_host_refuses_non_finite_parameters_from_a_params_file(ros2, tmp_path) -> None:
    """Under rclpy the file's .nan and .inf arrive as doubles and double arrays; the same check refuses them."""
    import sys

    from ros2_support import run_bounded

    repo = Path(__file__).resolve().parents[1]
    env = {**ros2, "PYTHONPATH": f"{repo}:{ros2.get('PYTHONPATH', '')}"}
    start = ("import sys; from tactile_field_ros_nodes.rclpy_host import run_component; "
             "from tactile_field_ros_nodes.planner import PlannerNode; "
             "sys.exit(run_component(PlannerNode, ['planner', '--ros-args', '--params-file', sys.argv[1]]))")
    for line, problem in (("tau: .nan", "parameter 'tau' of PlannerParams: expected a finite number, got nan"),
                          ("start: [0.0, 0.0, .inf]", "parameter 'start' of PlannerParams: element 2: expected a "
                                                      "finite number, got inf")):
        params = tmp_path / "planner.yaml"
        params.write_text(f"planner:\n  ros__parameters:\n    {line}\n")
        done = run_bounded([sys.executable, "-c", start, str(params)], env, timeout_s=120)
        assert done.returncode != 0 and problem in done.output, done.output[-2000:]
