# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""ROS 2 name resolution: tactile_field_ros_nodes.names against rcl itself, and both hosts wiring the same topics.

The tables hold what rcl answers (Jazzy, rcl 9.2). Without ROS they check tactile_field_ros_nodes.names alone; under a
sourced ROS 2 every row is also put to real rclpy nodes (``Node.resolve_topic_name`` with the same
namespace and ``--ros-args`` remaps), so a table that drifted from rcl fails.
"""

from __future__ import annotations

import importlib.util

import pytest

from tactile_field_ros.types import PressureMap
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes import names
from tactile_field_ros_nodes.component import Component, In, Out
from tactile_field_ros_nodes.local_host import LocalHost

HAVE_RCLPY = importlib.util.find_spec("rclpy") is not None
NO_RCLPY = "rclpy not importable: source a ROS 2 Jazzy (scripts/ros2_env.sh) to compare with rcl"

#: (topic, node, namespace, remap rules, what rcl resolves it to)
RESOLVED = [
    ("a", "n", "/", [], "/a"),
    ("a/b", "n", "/robot", [], "/robot/a/b"),
    ("a", "n", "robot", [], "/robot/a"),  # rcl makes a relative namespace absolute
    ("a", "n", "", [], "/a"),
    ("/abs/x", "n", "/robot", [], "/abs/x"),
    ("~", "n", "/", [], "/n"),
    ("~/a", "n", "/", [], "/n/a"),
    ("~/a", "n", "/r/s", [], "/r/s/n/a"),
    ("~a", "n", "/", [], "/na"),  # rcl substitutes '~' even without a following '/'
    ("{node}/x", "n", "/r", [], "/r/n/x"),
    ("{ns}/x", "n", "/r", [], "/r/x"),
    ("{namespace}/x", "n", "/r", [], "/r/x"),
    ("x" * 246, "n", "/", [], "/" + "x" * 246),  # 247 characters: rmw's limit
    ("a", "n", "/", ["a:=b"], "/b"),
    ("a", "n", "/r", ["a:=b"], "/r/b"),
    ("a", "n", "/r", ["/r/a:=/b"], "/b"),  # both sides are expanded before matching
    ("/r/a", "n", "/r", ["a:=c"], "/r/c"),
    ("a", "n", "/r", ["n:a:=c"], "/r/c"),
    ("a", "n", "/r", ["m:a:=c"], "/r/a"),  # another node's rule
    ("a", "n", "/", ["a:=~/z"], "/n/z"),
    ("a", "n", "/", ["a:=b", "a:=c"], "/b"),  # the first matching rule wins
    ("a", "n", "/", ["~/a:=c"], "/a"),
    ("~/a", "n", "/", ["~/a:=c"], "/c"),
    ("a", "n", "/", ["rostopic://a:=c"], "/c"),
    ("a", "n", "/", ["__ns:=/q"], "/q/a"),
    ("a", "n", "/r", ["n:__ns:=/q", "m:__ns:=/z"], "/q/a"),
    ("~/a", "n", "/", ["__node:=m"], "/m/a"),
    ("a", "n", "/", ["__node:=m", "n:a:=c"], "/a"),  # node rules name the node's final name
    ("a", "n", "/", ["__node:=m", "m:a:=c"], "/c"),
    ("a", "n", "/", ["__name:=m", "m:a:=c"], "/c"),
    ("tactile/predicted_field", "planner", "/", ["tactile/predicted_field:=/tactile/field"], "/tactile/field"),
]

#: topic names rcl refuses (for node n in /)
INVALID_TOPICS = ["", "a/", "a//b", "1a", "a/1b", "a~", "a-b", "{foo}/x", "{ns}/x", "a{b", "x" * 247, "a b"]
#: remap rules rcl refuses
INVALID_RULES = ["a", "a:=", ":=b", "a:=1c", "__ns:=q", "__node:=1m", "n-x:a:=b", "a:=b/"]


def _resolve(topic: str, node: str, ns: str, rules: list[str]) -> str:
    remaps = names.parse_remaps(rules)
    ident = names.node_identity(node, ns, remaps)
    return names.resolve_topic_name(topic, ident.name, ident.namespace, remaps)


@pytest.mark.parametrize(("topic", "node", "ns", "rules", "expected"), RESOLVED)
def test_resolution_follows_rcl(topic, node, ns, rules, expected):
    assert _resolve(topic, node, ns, rules) == expected


@pytest.mark.parametrize("topic", INVALID_TOPICS)
def test_invalid_topic_names_are_refused_by_name(topic):
    with pytest.raises(ValidationError, match="topic name"):
        names.expand_topic_name(topic, "n", "/")


@pytest.mark.parametrize("rule", INVALID_RULES)
def test_invalid_remap_rules_are_refused(rule):
    with pytest.raises(ValidationError, match="remap rule|node name"):
        names.Remap.parse(rule)


def test_bad_node_names_and_namespaces_are_refused():
    for node in ("", "1n", "a-b", "a/b"):
        with pytest.raises(ValidationError, match="node name"):
            names.expand_topic_name("a", node, "/")
    for ns in ("/r/", "/1r", "/r//s", "/r-s"):
        with pytest.raises(ValidationError, match="namespace"):
            names.expand_topic_name("a", "n", ns)


def test_rules_come_as_strings_launch_pairs_or_a_mapping():
    as_strings = names.parse_remaps(["a:=b", "n:c:=d"])
    assert names.parse_remaps([("a", "b"), names.Remap("c", "d", "n")]) == as_strings
    assert names.parse_remaps({"a": "b"}) == as_strings[:1]
    with pytest.raises(ValidationError, match="remap rule"):
        names.parse_remaps([("a", "1b")])
    with pytest.raises(ValidationError, match="a list of rules"):
        names.parse_remaps("a:=b")


def test_ros_args_remaps_skip_other_ros_arguments():
    argv = ["prog", "--ros-args", "-p", "a:=1", "-r", "x:=y", "--remap", "n:__ns:=/q", "--log-level", "warn",
            "--", "-r", "not:=ros"]
    assert [str(r) for r in names.remaps_from_ros_args(argv)] == ["x:=y", "n:__ns:=/q"]
    with pytest.raises(ValidationError, match="expects a remap rule"):
        names.remaps_from_ros_args(["--ros-args", "-r"])


def test_recorded_names_are_fully_qualified_in_the_root_namespace():
    assert names.recorded_topic_name("tactile/predicted_field") == "/tactile/predicted_field"
    assert names.recorded_topic_name("/tactile/predicted_field") == "/tactile/predicted_field"
    for bad in ("~/a", "{node}/a", "a//b", ""):
        with pytest.raises(ValidationError, match="recorded topic name"):
            names.recorded_topic_name(bad)


# -- against rcl -------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def rcl_context():
    if not HAVE_RCLPY:
        pytest.skip(NO_RCLPY)
    import rclpy

    context = rclpy.Context()
    rclpy.init(context=context)
    yield context
    rclpy.shutdown(context=context)


def _rcl_node(context, node: str, ns: str, rules: list[str]):
    from rclpy.node import Node

    args = ["--ros-args"] + [x for rule in rules for x in ("-r", rule)] if rules else None
    return Node(node, namespace=ns, context=context, cli_args=args, use_global_arguments=False,
                start_parameter_services=False, enable_rosout=False)


@pytest.mark.parametrize(("topic", "node", "ns", "rules", "expected"), RESOLVED)
def test_rcl_resolves_the_table_the_same(rcl_context, topic, node, ns, rules, expected):
    rcl_node = _rcl_node(rcl_context, node, ns, rules)
    try:
        assert rcl_node.resolve_topic_name(topic) == expected
        ident = names.node_identity(node, ns, names.parse_remaps(rules))
        assert (rcl_node.get_name(), rcl_node.get_namespace()) == (ident.name, ident.namespace)
    finally:
        rcl_node.destroy_node()


@pytest.mark.parametrize("topic", INVALID_TOPICS)
def test_rcl_refuses_the_invalid_topic_names(rcl_context, topic):
    rcl_node = _rcl_node(rcl_context, "n", "/", [])
    try:
        with pytest.raises(Exception, match="name|topic"):  # rclpy raises RCLError or ValueError subclasses
            rcl_node.resolve_topic_name(topic)
    finally:
        rcl_node.destroy_node()


@pytest.mark.parametrize("rule", INVALID_RULES)
def test_rcl_refuses_the_invalid_remap_rules(rcl_context, rule):
    with pytest.raises(Exception, match="remap|ROS arguments|parse"):
        _rcl_node(rcl_context, "n", "/", [rule]).destroy_node()


# -- both hosts wire the same topics -----------------------------------------------------------


class NamesProbe(Component):
    """Ports of every kind of name: relative, nested relative, absolute and private."""

    name = "names_probe"
    relative = In("gelsight/pressure", PressureMap)
    absolute = In("/tactile/pressure_in", PressureMap)
    private_out = Out("~/debug", PressureMap)
    relative_out = Out("tactile/pressure_out", PressureMap, latched=True)

    def on_relative(self, msg: PressureMap) -> None:
        """Unused: only the wiring is compared."""

    def on_absolute(self, msg: PressureMap) -> None:
        """Unused: only the wiring is compared."""


#: (remap rules, the fully qualified topics NamesProbe's four ports resolve to)
HOST_CASES = [
    ([], {"/gelsight/pressure", "/tactile/pressure_in", "/names_probe/debug", "/tactile/pressure_out"}),
    (["__ns:=/robot"],
     {"/robot/gelsight/pressure", "/tactile/pressure_in", "/robot/names_probe/debug", "/robot/tactile/pressure_out"}),
    (["__ns:=/robot", "names_probe:gelsight/pressure:=/left/pressure", "other:tactile/pressure_out:=/nope"],
     {"/left/pressure", "/tactile/pressure_in", "/robot/names_probe/debug", "/robot/tactile/pressure_out"}),
    (["__node:=probe2", "probe2:~/debug:=/dbg", "/tactile/pressure_in:=pressure_in"],
     {"/gelsight/pressure", "/pressure_in", "/dbg", "/tactile/pressure_out"}),
]
_IDS = [" ".join(rules) or "defaults" for rules, _ in HOST_CASES]


def _rclpy_host_topics(rules: list[str]) -> set[str]:
    """The topics the rclpy host's node really creates under these rules (global --ros-args)."""
    import rclpy

    from tactile_field_ros_nodes.rclpy_host import make_node

    rclpy.init(args=["names_probe", "--ros-args"] + [x for rule in rules for x in ("-r", rule)])
    try:
        node = make_node(NamesProbe)
        try:
            infra = ("/rosout", "/parameter_events")
            topics = {p.topic_name for p in node.publishers if not p.topic_name.endswith(infra)}
            topics |= {s.topic_name for s in node.subscriptions if not s.topic_name.endswith(infra)}
        finally:
            node.destroy_node()
    finally:
        rclpy.shutdown()
    return topics


@pytest.mark.parametrize(("rules", "expected"), HOST_CASES, ids=_IDS)
def test_local_host_wires_fully_qualified_names(rules, expected):
    assert set(LocalHost([NamesProbe()], remap=rules).topic_types()) == expected


@pytest.mark.parametrize(("rules", "expected"), HOST_CASES, ids=_IDS)
def test_rclpy_host_creates_the_same_topics(rules, expected):
    if not HAVE_RCLPY:
        pytest.skip(NO_RCLPY)
    assert _rclpy_host_topics(rules) == expected
