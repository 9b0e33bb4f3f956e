# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field run``: run a node graph from a ROS 2 parameter file in the local host (no ROS)."""

from __future__ import annotations

import argparse
import math

from tactile_field_ros_nodes.cli._graph_cli import add_graph_options, graph_remaps, print_graph_run, selected_nodes
from tactile_field_ros_nodes.graph_runner import MAX_DURATION_NS, run_graph


def register(sub: argparse._SubParsersAction) -> None:
    """Add the ``run`` subcommand."""
    p = sub.add_parser("run", help="run the nodes of a parameter file in one process (no ROS)",
                       description="Builds every node of a ROS 2 parameter YAML (the same file the launch files "
                                   "use), feeds it the given recordings and its own sources (cameras, the "
                                   "synthetic world) on a simulated clock for --duration seconds.")
    p.add_argument("params", help="ROS 2 parameter YAML (e.g. params/synthetic_inference.yaml)")
    p.add_argument("--recording", action="append", default=[], help="MCAP recording to replay into the graph")
    p.add_argument("--duration", type=float, default=2.0,
                   help="simulated seconds to run timers for (default 2); 'inf': until the recordings end")
    add_graph_options(p, "record everything published to this MCAP file")
    p.set_defaults(func=run)


def duration_ns(seconds: float, recordings: list[str]) -> int | None:
    """``--duration`` in nanoseconds; None (inf) runs until the recordings end, which needs recordings.

    Refused: NaN, less than the clock's nanosecond, and spans past the int64 nanosecond clock (about 292 years).
    """
    if math.isinf(seconds) and seconds > 0:
        if not recordings:
            raise ValueError("--duration inf runs until the recordings end: give --recording, or a finite duration")
        return None
    if not seconds * 1e9 >= 1 or seconds * 1e9 > MAX_DURATION_NS:  # also NaN, and less than a nanosecond
        raise ValueError(f"--duration: must be a number of seconds in [1e-09, {MAX_DURATION_NS / 1e9:.4g}] "
                         f"or inf, got {seconds}")
    return int(seconds * 1e9)


def run(args: argparse.Namespace) -> int:
    """Run the graph and print what it did."""
    result = run_graph(args.params, args.recording, record=args.record, only=selected_nodes(args),
                       duration_ns=duration_ns(args.duration, args.recording), progress=not args.quiet,
                       overwrite=args.force, remap=graph_remaps(args))
    return print_graph_run(result)
