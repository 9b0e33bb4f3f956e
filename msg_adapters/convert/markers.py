# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""visualization_msgs/MarkerArray of a field's superlevel set {S > tau}, for RViz and Foxglove.

Why markers as well as the field message: the full field cloud holds every voxel; the superlevel
set is what a person wants to see (the region the planner treats as contact). The array's first
marker is DELETEALL in the same namespace, so a new set replaces the previous one instead of
piling up; then one CUBE_LIST with a cube per voxel (scale = voxel size) coloured blue (S = tau)
to red (S = the set's maximum). An empty set publishes only the DELETEALL marker.
This is one-way: the markers do not carry the field (use the field message for that).
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.types import ValidationError, VoxelGrid
from tactile_field_ros_msg_adapters.convert._backend import make, plain_factory
from tactile_field_ros_msg_adapters.convert.pose import pose_msg
from tactile_field_ros_msg_adapters.convert.stamps import header_msg

__all__ = ["MARKER_ARRAY_TYPE", "superlevel_colors", "superlevel_markers"]

MARKER_ARRAY_TYPE = "visualization_msgs/msg/MarkerArray"
_MARKER = "visualization_msgs/msg/Marker"
_CUBE_LIST, _ADD, _DELETEALL = 6, 0, 3


def superlevel_colors(values: np.ndarray, tau: float) -> np.ndarray:
    """RGBA (N, 4) in [0, 1]: blue at ``tau``, red at the largest value, linear in between."""
    v = np.asarray(values, dtype=np.float64).reshape(-1)
    top = float(v.max()) if v.size else tau
    t = np.clip((v - tau) / (top - tau), 0.0, 1.0) if top > tau else np.ones_like(v)
    return np.stack([t, np.zeros_like(t), 1.0 - t, np.ones_like(t)], axis=1)


def superlevel_markers(grid: VoxelGrid, tau: float, stamp: int | None = None, ns: str = "superlevel") -> Any:
    """MarkerArray: DELETEALL, then a CUBE_LIST of the voxels with value > ``tau`` (grid frame)."""
    if not np.isfinite(tau):
        raise ValidationError(f"tau: must be finite, got {tau!r}")
    stamp = grid.stamp if stamp is None else stamp
    header = header_msg(stamp, grid.frame_id)
    markers = [make(_MARKER, header=header, ns=ns, id=0, action=_DELETEALL)]
    mask = grid.values > tau
    if mask.any():
        idx = np.nonzero(mask)
        axes = grid.axis_centres()
        centres = np.stack([axes[a][idx[a]] for a in range(3)], axis=1)
        colors = superlevel_colors(grid.values[mask], float(tau))
        point_cls = plain_factory("geometry_msgs/msg/Point")
        color_cls = plain_factory("std_msgs/msg/ColorRGBA")
        size = grid.voxel_size
        markers.append(make(
            _MARKER,
            header=header,
            ns=ns,
            id=0,
            type=_CUBE_LIST,
            action=_ADD,
            pose=pose_msg(Pose.identity()),
            scale=make("geometry_msgs/msg/Vector3", x=float(size[0]), y=float(size[1]), z=float(size[2])),
            color=color_cls(r=1.0, g=1.0, b=1.0, a=1.0),
            frame_locked=False,
            points=[point_cls(x=x, y=y, z=z) for x, y, z in centres.tolist()],
            colors=[color_cls(r=r, g=g, b=b, a=a) for r, g, b, a in colors.tolist()],
        ))
    return make(MARKER_ARRAY_TYPE, markers=markers)
