# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field info FILE``: what ``ros2 bag info`` prints for an MCAP file or bag directory."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``info`` subcommand."""
    p = subparsers.add_parser(
        "info", help="print duration, start, end, message count and per-topic type/count/format of a recording",
        description="Summarise an MCAP recording (a file, or a directory of split files) like `ros2 bag info`. "
                    "Damaged recordings are read as far as they are intact and flagged: a cut-off file up to its "
                    "last complete message, chunks that fail their CRC skipped. See docs/damaged_input.md.")
    p.add_argument("path", help="an .mcap file or a rosbag2 bag directory")
    p.add_argument("-v", "--verbose", action="store_true",
                   help="also print each topic's size contribution (its serialized message bytes and share)")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the info text; exit 0 (also for damaged files, which are flagged in the text)."""
    from tactile_field_ros_msg_adapters.recording import format_info, open_recording

    print(format_info(open_recording(args.path, log_problems=False).info(), verbose=args.verbose))
    return 0
