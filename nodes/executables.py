# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The node executables' entry points (``ros2 run tactile_field_ros <name>``), light to import.

Why a module of its own: an entry point named ``nodes.field_predictor:main`` imports its module
(torch, OpenCV, numba) before ``main`` can take over the signals, and a Ctrl-C or ``ros2 launch``
stopping in those seconds printed a KeyboardInterrupt traceback and died by the signal. Here the
node's module is imported inside the guard: stopped before it started, a node has nothing to
flush and exits 0, like one stopped later (the rclpy host handles signals from then on).

Once ``main()`` has returned, the exit status is decided, but the interpreter still takes seconds to
unload torch and OpenCV; a SIGINT then (``ros2 launch`` stopping the graph just after a node refused
to start) printed a KeyboardInterrupt traceback or killed the process by the signal, so the status
was lost. From then on SIGINT is ignored (SIGTERM and SIGKILL still end a process that hangs).
"""

from __future__ import annotations

import importlib
import signal
import sys


def _run(module: str) -> int:
    """Import ``module`` and run its ``main()``; a stop during start-up is a clean exit."""
    try:
        status = importlib.import_module(module).main()
    except KeyboardInterrupt:
        print(f"{module.rsplit('.', 1)[-1]}: stopped before it had started", file=sys.stderr)
        status = 0
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the status is decided: a Ctrl-C while unloading keeps it
    return status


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
