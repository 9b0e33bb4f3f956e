# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The node executables' entry points (``ros2 run tactile_field_ros <name>``), light to import.

Why a module of its own: an entry point named ``tactile_field_ros_nodes.field_predictor:main`` imports its module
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
from collections.abc import Callable


def _run(module: str) -> int:
    """Import ``module`` and run its ``main()``; a stop during start-up is a clean exit."""
    try:
        status = importlib.import_module(module).main()
    except KeyboardInterrupt:
        print(f"{module.rsplit('.', 1)[-1]}: stopped before it had started", file=sys.stderr)
        status = 0
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the status is decided: a Ctrl-C while unloading keeps it
    return status


def _entry(name: str) -> Callable[[], int]:
    """The console-script function of the node executable ``name`` (its module is ``nodes.<name>``)."""

    def main() -> int:
        return _run(f"{__package__}.{name}")

    main.__name__ = main.__qualname__ = name
    main.__doc__ = f"``ros2 run tactile_field_ros {name}``."
    return main


#: The node executables, in the order setup.py lists them (each is ``tactile_field_ros_nodes.executables:<name>``).
NODE_EXECUTABLES = ("camera", "gelsight", "mocap_relay", "tactile_fusion", "field_predictor", "planner", "recorder")
camera, gelsight, mocap_relay, tactile_fusion, field_predictor, planner, recorder = map(_entry, NODE_EXECUTABLES)
