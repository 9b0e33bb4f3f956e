# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field recover IN OUT``: write a clean, indexed MCAP file from a damaged one."""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``recover`` subcommand."""
    p = subparsers.add_parser(
        "recover", help="rewrite a cut-off or corrupt recording as a clean MCAP file",
        description="Read IN tolerantly (stopping cleanly at a truncated record, skipping chunks that fail their "
                    "CRC, keeping the complete messages of a cut-off chunk) and write every readable message, schema, "
                    "channel and metadata record to OUT with a fresh summary. OUT appears only when complete and is "
                    "never IN itself (by any name). See docs/damaged_input.md.")
    p.add_argument("src", metavar="IN", help="damaged .mcap file (or bag directory)")
    p.add_argument("dst", metavar="OUT", help="output .mcap file (must not exist unless --force)")
    p.add_argument("--compression", choices=["lz4", "zstd", "none"], default="lz4", help="chunk compression of OUT")
    p.add_argument("--force", action="store_true", help="overwrite OUT if it exists")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Recover and report; exit 0 when OUT was written."""
    from tactile_field_ros_msg_adapters.recording import recover

    report = recover(args.src, args.dst, compression=args.compression, overwrite=args.force)
    for problem in report.problems:
        print(f"found: {problem}")
    print(f"wrote {args.dst}: {report.messages} messages on {report.topics} topics")
    return 0
