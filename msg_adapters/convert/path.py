# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""PlannedPath <-> nav_msgs/Path.

Why orientations along the tangent: RViz draws a Path's poses as axes/arrows, and a probe following
the path moves along it, so each pose's x axis points to the next waypoint (the last one keeps the
previous direction; roll is zero). Repeated waypoints keep the previous direction; a path that
never moves has identity orientations. The core PlannedPath has no orientations, so reading ignores
them. ``header.stamp`` is the first waypoint's stamp; each pose carries its own stamp and the path's
frame. Reading accepts poses whose frame_id is empty or the path's frame and refuses others (the
adapters do not transform between frames).
"""

from __future__ import annotations

from typing import Any

import numpy as np
from scipy.spatial.transform import Rotation

from tactile_field_ros.types import PlannedPath, ValidationError
from tactile_field_ros_msg_adapters.convert._backend import make
from tactile_field_ros_msg_adapters.convert.pose import POSE_STAMPED_TYPE, _quaternion
from tactile_field_ros_msg_adapters.convert.stamps import header_msg, read_header

__all__ = ["PATH_TYPE", "path_from_msg", "path_to_msg", "tangent_orientations"]

PATH_TYPE = "nav_msgs/msg/Path"


def tangent_orientations(points: np.ndarray) -> np.ndarray:
    """Quaternions (N, 4) x y z w whose x axis points along the path (zero roll)."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    n = pts.shape[0]
    quats = np.tile([0.0, 0.0, 0.0, 1.0], (n, 1))
    if n < 2:
        return quats
    seg = np.diff(pts, axis=0)
    moving = np.linalg.norm(seg, axis=1) > 0
    if not moving.any():
        return quats
    # Each waypoint looks along its outgoing segment; stationary segments reuse the last moving one
    # (forward fill), leading stationary ones the first moving one; the last waypoint its incoming.
    idx = np.where(moving, np.arange(n - 1), -1)
    idx = np.maximum.accumulate(idx)
    idx[idx < 0] = int(np.argmax(moving))
    direction = seg[np.append(idx, idx[-1])]
    yaw = np.arctan2(direction[:, 1], direction[:, 0])
    pitch = -np.arctan2(direction[:, 2], np.hypot(direction[:, 0], direction[:, 1]))
    return Rotation.from_euler("ZY", np.stack([yaw, pitch], axis=1)).as_quat()


def path_to_msg(path: PlannedPath) -> Any:
    """nav_msgs/Path with one PoseStamped per waypoint, oriented along the path."""
    quats = tangent_orientations(path.points)
    poses = []
    for p, q, stamp in zip(path.points, quats, path.stamps):
        pose = make(
            "geometry_msgs/msg/Pose",
            position=make("geometry_msgs/msg/Point", x=float(p[0]), y=float(p[1]), z=float(p[2])),
            orientation=_quaternion(q),
        )
        poses.append(make(POSE_STAMPED_TYPE, header=header_msg(int(stamp), path.frame_id), pose=pose))
    return make(PATH_TYPE, header=header_msg(int(path.stamps[0]), path.frame_id), poses=poses)


def path_from_msg(msg: Any) -> PlannedPath:
    """PlannedPath of a nav_msgs/Path (positions and stamps; orientations are not kept)."""
    _, frame_id = read_header(msg.header, "Path.header")
    points, stamps = [], []
    for i, ps in enumerate(msg.poses):
        stamp, pose_frame = read_header(ps.header, f"Path.poses[{i}].header")
        if pose_frame not in ("", frame_id):
            raise ValidationError(
                f"Path.poses[{i}].header.frame_id: {pose_frame!r} differs from the path frame {frame_id!r}"
            )
        p = ps.pose.position
        points.append((p.x, p.y, p.z))
        stamps.append(stamp)
    return PlannedPath(np.array(points, dtype=np.float64).reshape(-1, 3), np.array(stamps, dtype=np.int64), frame_id)
