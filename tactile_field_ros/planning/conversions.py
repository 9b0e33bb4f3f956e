# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Planner output as the core :class:`PlannedPath` (which msg_adapters turns into nav_msgs/Path)."""

from __future__ import annotations

import numpy as np

from tactile_field_ros.types import PlannedPath

__all__ = ["path_to_planned_path"]


def path_to_planned_path(points: np.ndarray, frame_id: str = "object", stamp: int = 0) -> PlannedPath:
    """Wrap (N, 3) waypoints in metres in ``frame_id`` as a geometric plan with one ``stamp`` (ns)."""
    return PlannedPath.from_points(np.asarray(points, dtype=np.float64), stamp=stamp, frame_id=frame_id)
