# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The node executables' entry points (``ros2 run tactile_field_ros <name>``), light to import.

Why a module of its own: an entry point named ``nodes.field_predictor:main`` imports its module
(torch, OpenCV, numba) before ``main`` can take over the signals, and a Ctrl-C or ``ros2 launch``
stopping in those seconds printed a KeyboardInterrupt traceback and died by the signal. Here the
node's module is imported inside the guard: stopped before it started, a node has nothing to
flush and exits 0, like one stopped later (the rclpy host handles signals from then on).
"""

from __future__ import annotations

import importlib
import sys


def _run(module: str) -> int:
    """Import ``module`` and run its ``main()``; a stop during start-up is a clean exit."""
    try:
        return importlib.import_module(module).main()
    except KeyboardInterrupt:
        print(f"{module.rsplit('.', 1)[-1]}: stopped before it had started", file=sys.stderr)
        return 0


def camera() -> int:
    """``ros2 run tactile_field_ros camera``."""
    return _run("nodes.camera")


def gelsight() -> int:
    """``ros2 run tactile_field_ros gelsight``."""
    return _run("nodes.gelsight")


def mocap_relay() -> int:
    """``ros2 run tactile_field_ros mocap_relay``."""
    return _run("nodes.mocap_relay")


def tactile_fusion() -> int:
    """``ros2 run tactile_field_ros tactile_fusion``."""
    return _run("nodes.tactile_fusion")


def field_predictor() -> int:
    """``ros2 run tactile_field_ros field_predictor``."""
    return _run("nodes.field_predictor")


def planner() -> int:
    """``ros2 run tactile_field_ros planner``."""
    return _run("nodes.planner")


def recorder() -> int:
    """``ros2 run tactile_field_ros recorder``."""
    return _run("nodes.recorder")
