# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field replay``: play MCAP recordings through a node graph without ROS."""

from __future__ import annotations

import argparse
from pathlib import Path

from nodes.graph_runner import format_stats, run_graph

DEFAULT_PARAMS = Path(__file__).resolve().parents[2] / "params" / "replay.yaml"


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``replay`` subcommand."""
    p = sub.add_parser("replay", help="replay MCAP recordings through a node graph (local host, no ROS)",
                       description="Replays recordings in log-time order through the nodes of a ROS 2 parameter "
                                   "file (default: params/replay.yaml: gelsight + tactile_fusion) and optionally "
                                   "records what they publish.")
    p.add_argument("recordings", nargs="+", help="MCAP files (or rosbag2 directories)")
    p.add_argument("--params", default=str(DEFAULT_PARAMS), help="ROS 2 parameter YAML describing the graph")
    p.add_argument("--nodes", help="comma-separated subset of the file's nodes to run")
    p.add_argument("--record", help="write every message (replayed and published) to this MCAP file")
    p.add_argument("--force", action="store_true", help="overwrite --record if it exists")
    p.add_argument("--quiet", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the graph and print what it did."""
    only = args.nodes.split(",") if args.nodes else None
    result = run_graph(args.params, args.recordings, record=args.record, only=only, progress=not args.quiet,
                       overwrite=args.force)
    print(f"nodes: {', '.join(c.name for c in result.components) or '(none)'}")
    print(format_stats(result.stats))
    if result.record:
        print(f"recorded to {result.record}")
    return 0
