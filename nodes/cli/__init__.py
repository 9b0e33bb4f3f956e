# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The ``tactile-field`` command-line tool.

Each subcommand lives in its own module of this package and defines ``register(subparsers)``, which
adds its parser and sets ``func`` to a function taking the parsed arguments and returning an exit
status. Modules are discovered, so adding a subcommand never edits this file. Subcommands are thin:
they parse arguments and call library functions that the tests call too.
"""

from __future__ import annotations

import argparse
import importlib
import logging
import pkgutil
import sys
import traceback
from collections.abc import Sequence

from tactile_field_ros_nodes.cli._args import EXIT_USAGE, OneLineParser
from tactile_field_ros_nodes.cli._errors import (
    EXIT_FAILURE,
    EXIT_INTERNAL_ERROR,
    EXIT_INTERRUPTED,
    error_line,
    internal_error_line,
    is_expected,
)


def build_parser() -> argparse.ArgumentParser:
    """The top-level parser with every discovered subcommand."""
    parser = OneLineParser(
        prog="tactile-field",
        description="Neural tactile fields: capture, fusion, prediction, evaluation and planning, with or without ROS.",
        epilog=f"exit status: 0 done; {EXIT_FAILURE} refused or failed (bad input, unreadable or unwritable file, "
               f"no memory or device: one line on stderr); {EXIT_INTERNAL_ERROR} a bug "
               f"(traceback, then a line saying so); {EXIT_INTERRUPTED} interrupted.",
    )
    parser.add_argument("-v", "--verbose", action="store_true", help="log debug messages")
    sub = parser.add_subparsers(dest="command", metavar="COMMAND")
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda m: m.name):
        if info.name.startswith("_"):
            continue
        module = importlib.import_module(f"{__name__}.{info.name}")
        register = getattr(module, "register", None)
        if register is not None:
            register(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    """Entry point: parse, run the subcommand, and apply the error policy of :mod:`tactile_field_ros_nodes.cli._errors`.

    Expected failures (bad input, files, memory, devices) are one line on stderr and exit status 1;
    a bug keeps its traceback, then a line saying it is one, and exit status 70.
    """
    parser = build_parser()
    args = parser.parse_args(argv)
    logging.basicConfig(level=logging.DEBUG if args.verbose else logging.INFO,
                        format="[%(levelname)s] %(name)s: %(message)s")
    if not getattr(args, "func", None):
        parser.print_help()
        return EXIT_USAGE
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print(f"tactile-field {args.command}: interrupted", file=sys.stderr)
        return EXIT_INTERRUPTED
    except Exception as exc:  # noqa: BLE001 - the policy: expected -> one line; a bug -> traceback + a line
        if is_expected(exc):
            print(error_line(args.command, exc), file=sys.stderr)
            return EXIT_FAILURE
        traceback.print_exc()
        print(internal_error_line(args.command, exc), file=sys.stderr)
        return EXIT_INTERNAL_ERROR


if __name__ == "__main__":
    sys.exit(main())
