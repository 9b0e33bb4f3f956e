# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Pose sync, tactile point clouds and the ground-truth tactile field S(x) (paper eq. 5)."""

from tactile_field_ros.fusion.cloud import frame_points_in_object, synced_sensor_poses, tactile_cloud_from_frames
from tactile_field_ros.fusion.density import DensityGrid, load_density_grid, occupancy, save_density_grid
from tactile_field_ros.fusion.field import (
    DEFAULT_EPS,
    DEFAULT_K,
    DEFAULT_RADIUS,
    tactile_field,
    tactile_field_on_grid,
    warm_up_kernels,
)
from tactile_field_ros.fusion.grid import (
    UnitCubeTransform,
    axis_centres,
    normalize_to_unit_cube,
    unit_cube_transform,
    voxel_centres,
)
from tactile_field_ros.fusion.ground_truth import GroundTruthField, build_ground_truth_field
from tactile_field_ros.fusion.pose_sync import PoseBuffer, PoseBufferParams
from tactile_field_ros.sensors.gelsight_mini import skin_grid_points

__all__ = [
    "DEFAULT_EPS",
    "DEFAULT_K",
    "DEFAULT_RADIUS",
    "DensityGrid",
    "GroundTruthField",
    "PoseBuffer",
    "PoseBufferParams",
    "UnitCubeTransform",
    "axis_centres",
    "build_ground_truth_field",
    "frame_points_in_object",
    "load_density_grid",
    "normalize_to_unit_cube",
    "occupancy",
    "save_density_grid",
    "skin_grid_points",
    "synced_sensor_poses",
    "tactile_cloud_from_frames",
    "tactile_field",
    "tactile_field_on_grid",
    "unit_cube_transform",
    "voxel_centres",
    "warm_up_kernels",
]
