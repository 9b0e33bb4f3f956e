# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""IoU / Chamfer / F1 of superlevel sets over tau (paper eqs. 8-15), reports and plots."""

from tactile_field_ros.evaluation.metrics import (
    DEFAULT_DISTANCE_THRESHOLD,
    boundary_voxels,
    chamfer_distance,
    chamfer_from_distances,
    f1_from_distances,
    f1_score,
    iou,
    mean_over_taus,
    metrics_over_taus,
    nearest_neighbour_distances,
    superlevel_metrics,
    superlevel_set,
    superlevel_surface,
)

__all__ = [
    "DEFAULT_DISTANCE_THRESHOLD",
    "boundary_voxels",
    "chamfer_distance",
    "chamfer_from_distances",
    "f1_from_distances",
    "f1_score",
    "iou",
    "mean_over_taus",
    "metrics_over_taus",
    "nearest_neighbour_distances",
    "superlevel_metrics",
    "superlevel_set",
    "superlevel_surface",
]
