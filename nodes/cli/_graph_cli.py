# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What ``run`` and ``replay`` share: the graph options and the report of a finished graph run."""

from __future__ import annotations

import argparse

from tactile_field_ros_nodes.graph_runner import GraphRun, format_stats
from tactile_field_ros_nodes.names import Remap, parse_remaps, remaps_from_ros_args


def add_graph_options(p: argparse.ArgumentParser, record_help: str) -> None:
    """--nodes, --record, --force, --quiet and ROS 2 remapping, as both graph commands take them."""
    p.add_argument("--nodes", help="comma-separated subset of the file's nodes to run")
    p.add_argument("--record", help=record_help)
    p.add_argument("--force", action="store_true", help="overwrite --record if it exists")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.add_argument("-r", "--remap", action="append", default=[], metavar="[NODE:]FROM:=TO",
                   help="a ROS 2 remapping rule, as 'ros2 run ... --ros-args -r' takes it (repeatable): "
                        "'tactile/predicted_field:=/tactile/field', 'planner:planner/path:=/plan', "
                        "'__ns:=/robot' to run every node in /robot")
    p.add_argument("--ros-args", nargs=argparse.REMAINDER, default=[], dest="ros_args", metavar="...",
                   help="the rest of the line is ROS arguments; their -r/--remap rules apply as above")


def graph_remaps(args: argparse.Namespace) -> tuple[Remap, ...]:
    """The remapping rules of -r/--remap followed by those after --ros-args (the first match wins)."""
    return parse_remaps(args.remap) + remaps_from_ros_args(["--ros-args", *args.ros_args])


def selected_nodes(args: argparse.Namespace) -> list[str] | None:
    """The --nodes subset, or None for every node of the file."""
    return args.nodes.split(",") if args.nodes else None


def print_graph_run(result: GraphRun) -> int:
    """Print which nodes ran, the message counts and the recording; returns exit status 0."""
    print(f"nodes: {', '.join(c.name for c in result.components) or '(none)'}")
    print(format_stats(result.stats))
    if result.record:
        print(f"recorded to {result.record}")
    return 0
