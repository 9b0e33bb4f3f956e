# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Argument parsing shared by the subcommands: one-line usage errors and option types.

A helper module (leading underscore: not a subcommand).
"""

from __future__ import annotations

import argparse
import math
import sys
from typing import NoReturn

#: Exit status of a command line that does not parse (argparse's own).
EXIT_USAGE = 2


class OneLineParser(argparse.ArgumentParser):
    """An ArgumentParser whose usage errors are one line (argparse prints the whole usage block first).

    Subparsers inherit the class, so every subcommand's bad option is one line too.
    """

    def error(self, message: str) -> NoReturn:
        """Print ``prog: error: message (see --help)`` and exit with status 2, as argparse does."""
        print(f"{self.prog}: error: {message} (see {self.prog} --help)", file=sys.stderr)
        sys.exit(EXIT_USAGE)


def check_like_parameter(option: str, value: object, params_cls: type, name: str) -> None:
    """Refuse an option value that the node parameter ``params_cls.name`` would refuse (type, range, finite).

    The option means the same as the parameter, so its limits have one home: the node's declaration.
    """
    import dataclasses

    from tactile_field_ros.validation import ValidationError
    from tactile_field_ros_nodes.component import field_problem

    spec = next(f for f in dataclasses.fields(params_cls) if f.name == name)
    problem = field_problem(spec, value)
    if problem:
        raise ValidationError(f"{option}: {problem}")


def check_grid_option(option: str, value: int) -> None:
    """Refuse a voxels-per-axis option outside the fusion node's own range (a typo must not cube into terabytes)."""
    from tactile_field_ros_nodes.tactile_fusion import FusionParams

    check_like_parameter(option, value, FusionParams, "grid_size")


def finite_float(text: str) -> float:
    """An option value that is a finite number: ``float()`` alone takes 'nan' and 'inf', which no option means."""
    try:
        value = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a number, got {text!r}") from None
    if not math.isfinite(value):
        raise argparse.ArgumentTypeError(f"expected a finite number, got {text!r}")
    return value
