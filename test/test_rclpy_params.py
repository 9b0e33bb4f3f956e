# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Both hosts accept exactly the same parameter files; ``ros2 param set`` follows the same rules.

The local host builds a component from a YAML file with ``tactile_field_ros_nodes.graph.build_components``; the rclpy
host gets the same file as ``--params-file`` through rcl's own parser (real rclpy, in this process)
and builds the component from the node's overrides (``ParameterBinding``, what every executable
does before it starts). Each file in ``params/`` and a table of edge cases must give the same
outcome in both: accepted, or refused as bad input (never a traceback in one and a value in the
other). ``ros2 param set`` is then tried on the running ``planner`` executable.
"""

from __future__ import annotations

import math
from pathlib import Path

import pytest
import yaml

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.graph import build_components, component_class

PARAMS_DIR = Path(__file__).resolve().parents[1] / "params"

#: What "refused" may be: a bad value, or a file the parameters name that is missing.
REFUSALS = (ValidationError, OSError)

#: (node, ros__parameters block, expected outcome in both hosts).
EDGE_CASES = [
    ("planner", {"time_limit": 1}, "accept"),                          # an int where the default is a float
    ("planner", {"start": [-1, 0, 0]}, "accept"),                      # ints in a list of floats
    ("planner", {"start": [-1.5, 0.0, 0.0], "goal": [1.5, 0.5, 0.0]}, "accept"),
    ("planner", {"start": []}, "refuse"),                              # an empty list: rcl says "not set"
    ("planner", {"start": [1.0, 2.0]}, "refuse"),
    ("planner", {"start": 5}, "refuse"),                               # a scalar for a list
    ("planner", {"start": ["a", "b", "c"]}, "refuse"),
    ("planner", {"tau": 2.0}, "refuse"),                               # out of range
    ("planner", {"tau": "high"}, "refuse"),
    ("planner", {"tau": math.nan}, "refuse"),
    ("planner", {"seed": 1.5}, "refuse"),                              # a float for an int
    ("planner", {"mode": "fast"}, "refuse"),                           # not one of the choices
    ("planner", {"tua": 0.1}, "refuse"),                               # a typo is not silently ignored
    ("tactile_fusion", {"use_object_pose": 1}, "refuse"),              # an int for a bool
    ("tactile_fusion", {"skin_in_body": [0, 0, 0, 0, 0, 0, 1]}, "accept"),
    ("tactile_fusion", {"skin_in_body": [0.0, 0.0, 1.0]}, "refuse"),
    ("tactile_fusion", {"grid_size": 600}, "refuse"),
    ("mocap_relay", {"bodies": []}, "accept"),
    ("mocap_relay", {"bodies": ["1:camera", "7:gelsight"], "data_port": 1600}, "accept"),
    ("mocap_relay", {"data_port": 70000}, "refuse"),
    ("mocap_relay", {"bodies": ["camera"]}, "refuse"),
    ("mocap_relay", {"clock_offset_ns": 9 * 10**18}, "accept"),
    ("mocap_relay", {"clock_offset_ns": 10**19}, "refuse"),            # past int64: rcl reads a double
    ("camera", {"fx": 600, "rate_hz": 5}, "accept"),
    ("camera", {"width": 4.0}, "refuse"),
    ("camera", {"source": "device"}, "accept"),                        # the device is opened at start, not here
    ("field_predictor", {"object_bbox_min": [-0.1, -0.1, 0.0], "object_bbox_max": [0.1, 0.1, 0.2]}, "accept"),
    ("field_predictor", {"object_bbox_min": [], "object_bbox_max": []}, "accept"),
    ("field_predictor", {"object_bbox_min": [-0.1, -0.1, 0.0]}, "refuse"),
    ("gelsight", {}, "refuse"),                                        # the classical estimator needs a file
    ("gelsight", {"calibration_file": "missing_calibration.safetensors"}, "refuse"),
]


def params_file_cases() -> list[tuple[str, str]]:
    """(file, node) for every node block of every file in params/."""
    return [(p.name, node) for p in sorted(PARAMS_DIR.glob("*.yaml"))
            for node in (yaml.safe_load(p.read_text()) or {}) if node != "/**"]


@pytest.fixture(scope="module")
def ros_context(ros2: dict[str, str]):
    import rclpy
    from rclpy.context import Context

    context = Context()
    rclpy.init(args=[], context=context)
    yield context
    rclpy.shutdown(context=context)


def local_outcome(path: Path, node: str) -> str:
    try:
        build_components(path, only=[node])
    except REFUSALS as exc:
        return f"refuse: {exc}"
    return "accept"


def rclpy_outcome(context, path: Path, node: str) -> str:
    from rclpy.exceptions import InvalidParameterTypeException
    from rclpy.impl.implementation_singleton import rclpy_implementation
    from rclpy.node import Node

    from tactile_field_ros_nodes.rclpy_host import ParameterBinding

    cls = component_class(node)
    try:
        ros_node = Node(node, context=context, cli_args=["--ros-args", "--params-file", str(path)],
                        use_global_arguments=False, start_parameter_services=False)
    except (rclpy_implementation.RCLInvalidROSArgsError,  # rcl itself refuses the file
            InvalidParameterTypeException) as exc:  # or rclpy one of its own parameters (use_sim_time: 5)
        return f"refuse: {exc}"
    try:
        binding = ParameterBinding(ros_node, cls.Params)
        cls(binding.params)
        binding.declare(on_change=lambda params: None)
    except REFUSALS as exc:
        return f"refuse: {exc}"
    finally:
        ros_node.destroy_node()
    return "accept"


#: Refusals whose words differ because rcl's parser already changed the value (10**19 is read as a double).
DIFFERENT_WORDS = {("mocap_relay", "clock_offset_ns")}


def _same_outcome(context, path: Path, node: str) -> tuple[str, str]:
    local, ros = local_outcome(path, node), rclpy_outcome(context, path, node)
    assert local.split(":")[0] == ros.split(":")[0], f"{path.name} / {node}: local host {local!r}, rclpy {ros!r}"
    names = yaml.safe_load(path.read_text()).get(node, {}).get("ros__parameters", {})
    if local.startswith("refuse") and not any((node, n) in DIFFERENT_WORDS for n in names):
        # in the same words too (the local host adds the file and node)
        assert local.endswith(ros.split(": ", 1)[1]), (local, ros)
    return local, ros


@pytest.mark.parametrize(("file", "node"), params_file_cases())
def test_every_shipped_parameter_file_gets_the_same_answer_from_both_hosts(ros_context, file: str,
                                                                           node: str) -> None:
    _same_outcome(ros_context, PARAMS_DIR / file, node)


@pytest.mark.parametrize(("node", "block", "expected"), EDGE_CASES,
                         ids=[f"{n}-{'-'.join(b) or 'defaults'}-{e}" for n, b, e in EDGE_CASES])
def test_edge_cases_get_the_same_answer_from_both_hosts(ros_context, tmp_path: Path, node: str, block: dict,
                                                        expected: str) -> None:
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump({node: {"ros__parameters": block}}))
    local, ros = _same_outcome(ros_context, path, node)
    assert local.split(":")[0] == expected, (local, ros)


def test_a_wildcard_block_applies_in_both_hosts(ros_context, tmp_path: Path) -> None:
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump({"/**": {"ros__parameters": {"tau": 0.2}},
                                    "planner": {"ros__parameters": {"time_limit": 2}}}))
    assert _same_outcome(ros_context, path, "planner")[0] == "accept"
    path.write_text(yaml.safe_dump({"/**": {"ros__parameters": {"tau": 7}},
                                    "planner": {"ros__parameters": {"seed": 3}}}))
    assert _same_outcome(ros_context, path, "planner")[0].startswith("refuse")


@pytest.mark.parametrize(("value", "expected"), [(False, "accept"), (True, "accept"), (5, "refuse")])
def test_rclpy_own_parameters(ros_context, tmp_path: Path, value: object, expected: str) -> None:
    # rclpy declares use_sim_time on every node; the local host takes it too (its clock is the recordings')
    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump({"planner": {"ros__parameters": {"use_sim_time": value}}}))
    local, ros = local_outcome(path, "planner"), rclpy_outcome(ros_context, path, "planner")
    assert local.split(":")[0] == ros.split(":")[0] == expected, (local, ros)


def test_a_list_mixing_ints_and_floats(ros_context, tmp_path: Path) -> None:
    # rcl's YAML parser refuses it ('Sequence should be of same type'); so does the local host, in its words
    path = tmp_path / "params.yaml"
    path.write_text("planner:\n  ros__parameters:\n    start: [1, 2.5, 0]\n")
    local, ros = local_outcome(path, "planner"), rclpy_outcome(ros_context, path, "planner")
    assert local.startswith("refuse") and ros.startswith("refuse"), (local, ros)
    assert "'start': a list mixing float and int" in local


def test_declared_types_come_from_the_dataclass_not_the_default(ros_context, tmp_path: Path) -> None:
    from rclpy.node import Node
    from rclpy.parameter import Parameter

    from tactile_field_ros_nodes.rclpy_host import ParameterBinding

    path = tmp_path / "params.yaml"
    path.write_text(yaml.safe_dump({"field_predictor": {"ros__parameters": {"grid_size": 8}}}))
    node = Node("field_predictor", context=ros_context, cli_args=["--ros-args", "--params-file", str(path)],
                use_global_arguments=False, start_parameter_services=False)
    try:
        binding = ParameterBinding(node, component_class("field_predictor").Params)
        binding.declare(on_change=lambda params: None)
        assert node.describe_parameter("object_bbox_min").type == Parameter.Type.DOUBLE_ARRAY.value
        assert node.get_parameter("object_bbox_min").value == []
        assert node.describe_parameter("grid_size").type == Parameter.Type.INTEGER.value
        assert node.get_parameter("grid_size").value == 8 and binding.params.grid_size == 8
        assert node.describe_parameter("checkpoint").read_only
    finally:
        node.destroy_node()


def test_ros2_param_set_validates_like_the_dataclass_and_applies_live_values(ros2_install: dict[str, str],
                                                                            tmp_path: Path) -> None:
    """``ros2 param set`` itself twice (a live change, a refusal); the other requests over the same service."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from rclpy.parameter import Parameter
    from rclpy.parameter_client import AsyncParameterClient
    from ros2_support import RosProcess, run_bounded

    fqn = "/t_param_set/planner"
    cmd = ["ros2", "run", "tactile_field_ros", "planner", "--ros-args", "-r", "__ns:=/t_param_set",
           "-p", "time_limit:=1", "-p", "start:=[-1, 0, 0]"]  # ints for doubles, as a YAML file may write them
    context = Context()
    rclpy.init(args=[], context=context)
    probe = rclpy.create_node("param_probe", context=context)
    executor = SingleThreadedExecutor(context=context)
    executor.add_node(probe)

    def wait(future):
        executor.spin_until_future_complete(future, timeout_sec=30)
        assert future.done(), "no answer from the parameter service"
        return future.result()

    try:
        with RosProcess(cmd, ros2_install, log_path=tmp_path / "planner.log") as planner:
            assert planner.wait_for_output("planner ready", 120), planner.output_so_far()[-2000:]
            client = AsyncParameterClient(probe, fqn)
            assert client.wait_for_services(timeout_sec=60)
            values = wait(client.get_parameters(["time_limit", "start"])).values
            assert values[0].double_value == 1.0 and list(values[1].double_array_value) == [-1.0, 0.0, 0.0]

            out = run_bounded(["ros2", "param", "set", "--no-daemon", fqn, "tau", "0.5"], ros2_install, 60).output
            assert "Set parameter successful" in out, out
            out = run_bounded(["ros2", "param", "set", "--no-daemon", fqn, "mode", "fast"], ros2_install, 60).output
            assert "Setting parameter failed" in out and "'mode'" in out and "not one of" in out, out

            results = wait(client.set_parameters([Parameter("time_limit", value=2)])).results  # int for double
            assert results[0].successful, results
            results = wait(client.set_parameters([Parameter("tau", value=1.5)])).results
            assert not results[0].successful and "tau" in results[0].reason
            results = wait(client.set_parameters([Parameter("start", value=[0.0, 0.0, 0.0])])).results
            assert not results[0].successful and "read-only" in results[0].reason
            values = wait(client.get_parameters(["tau", "time_limit", "mode"])).values
            assert (values[0].double_value, values[1].double_value, values[2].string_value) == (0.5, 2.0, "threshold")
            assert planner.wait_for_output("time_limit=2.0", 30)
            result = planner.stop()
    finally:
        probe.destroy_node()
        rclpy.shutdown(context=context)
    assert result.returncode == 0, result.output[-2000:]
    assert "parameters changed: tau=0.5" in result.output
