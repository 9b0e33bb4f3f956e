# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field replay``: play MCAP recordings through a node graph without ROS."""

from __future__ import annotations

import argparse

from tactile_field_ros_nodes.cli._graph_cli import add_graph_options, graph_remaps, print_graph_run, selected_nodes
from tactile_field_ros_nodes.graph_runner import run_graph
from tactile_field_ros_nodes.share import share_path

DEFAULT_PARAMS = share_path("params", "replay.yaml")


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``replay`` subcommand."""
    p = sub.add_parser("replay", help="replay MCAP recordings through a node graph (local host, no ROS)",
                       description="Replays recordings in log-time order through the nodes of a ROS 2 parameter "
                                   "file (default: params/replay.yaml: gelsight + tactile_fusion) and optionally "
                                   "records what they publish.")
    p.add_argument("recordings", nargs="+", help="MCAP files (or rosbag2 directories)")
    p.add_argument("--params", default=str(DEFAULT_PARAMS), help="ROS 2 parameter YAML describing the graph")
    add_graph_options(p, "write every message (replayed and published) to this MCAP file")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the graph and print what it did."""
    result = run_graph(args.params, args.recordings, record=args.record, only=selected_nodes(args),
                       progress=not args.quiet, overwrite=args.force, remap=graph_remaps(args))
    return print_graph_run(result)
