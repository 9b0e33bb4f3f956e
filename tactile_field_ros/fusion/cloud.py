# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The tactile point cloud P = {(p_i, s_i)} of paper eq. 4: skin points of every frame in the object frame.

Frame chain for one GelSight frame at stamp t:
``p_object = object_from_world @ world_from_body(t) @ body_from_skin @ u_j``, where world_from_body(t)
is the mocap pose of the sensor's rigid body synced to t (:class:`PoseBuffer`), body_from_skin the
fixed calibration from that rigid body to the ``gelsight_skin`` frame, and world_from_object the
object's (NeRF frame's) pose in the mocap world. Frames without a trusted pose are left out.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from tactile_field_ros.fusion.pose_sync import PoseBuffer
from tactile_field_ros.geometry import Pose
from tactile_field_ros.sensors.gelsight_mini import skin_grid_points
from tactile_field_ros.types import PressureMap, TactileCloud
from tactile_field_ros.validation import ValidationError, as_finite_array


def synced_sensor_poses(frames: Sequence[PressureMap], buffer: PoseBuffer) -> list[Pose | None]:
    """The sensor body's world pose at each frame's stamp (None where the buffer refuses one)."""
    return [buffer.at(f.stamp) for f in frames]


def frame_points_in_object(
    frame: PressureMap, object_from_skin: Pose, skin: np.ndarray, min_pressure: float | None = None
) -> tuple[np.ndarray, np.ndarray]:
    """One frame's skin points (J, 3) in the object frame with their pressures (J,), optionally thresholded."""
    values = frame.values.reshape(-1)
    if values.shape[0] != skin.shape[0]:
        raise ValidationError(
            f"PressureMap.values: {frame.values.shape} gives {values.shape[0]} cells, skin grid has {skin.shape[0]}"
        )
    pts = object_from_skin.transform_points(skin)
    if min_pressure is not None:
        keep = values > min_pressure
        return pts[keep], values[keep]
    return pts, values


def tactile_cloud_from_frames(
    frames: Sequence[PressureMap],
    sensor_poses: Sequence[Pose | None] | PoseBuffer,
    *,
    skin: np.ndarray | None = None,
    world_from_object: Pose | None = None,
    body_from_skin: Pose | None = None,
    min_pressure: float | None = None,
    frame_id: str = "object",
) -> TactileCloud:
    """All frames' skin points in the object frame (eq. 4).

    ``sensor_poses`` is one world pose of the sensor body per frame (None = no trusted pose, frame
    skipped) or a :class:`PoseBuffer` to sync from. ``skin`` (J, 3) defaults to the GelSight Mini grid
    sized to the frames' pressure maps. ``min_pressure`` drops points with s <= it; the default keeps
    every skin point, as the paper transforms "all skin points across time".
    """
    poses = synced_sensor_poses(frames, sensor_poses) if isinstance(sensor_poses, PoseBuffer) else list(sensor_poses)
    if len(poses) != len(frames):
        raise ValidationError(f"sensor_poses: {len(poses)} poses for {len(frames)} frames")
    if skin is None:
        rows, cols = frames[0].values.shape if frames else (24, 32)
        skin = skin_grid_points(rows, cols)
    skin = as_finite_array(skin, "skin", shape=(None, 3))
    object_from_world = (world_from_object or Pose.identity()).inverse()
    body_from_skin = body_from_skin or Pose.identity()
    pts_parts, s_parts = [], []
    for frame, pose in zip(frames, poses):
        if pose is None:
            continue
        pts, s = frame_points_in_object(frame, object_from_world @ pose @ body_from_skin, skin, min_pressure)
        pts_parts.append(pts)
        s_parts.append(s)
    stamp = max((f.stamp for f in frames), default=0)
    if not pts_parts:
        return TactileCloud(stamp, frame_id, np.zeros((0, 3), np.float32), np.zeros(0, np.float32))
    return TactileCloud(stamp, frame_id, np.concatenate(pts_parts).astype(np.float32),
                        np.concatenate(s_parts).astype(np.float32))
