# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Build the ground-truth tactile field grid (paper §III-A): cloud + sigma -> normalized 100^3 VoxelGrid.

Steps, as the paper orders them: take the object's bounding box (from the density, or given), map
everything uniformly into [-1, 1]^3 about its centre, evaluate sigma at every voxel centre (in metres,
through the inverse map), and evaluate eq. 5 there. The radius is in cube units (it is a grid-scale
choice: see :mod:`tactile_field_ros.fusion.field`). The returned grid's bounds are the cube in metres,
so a subscriber maps it back to the object frame from the grid alone.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tactile_field_ros.fusion.density import DensityFn, DensityGrid, occupancy
from tactile_field_ros.fusion.field import DEFAULT_EPS, DEFAULT_K, DEFAULT_RADIUS, tactile_field_on_grid
from tactile_field_ros.fusion.grid import UnitCubeTransform, check_grid_shape, unit_cube_transform, voxel_centres
from tactile_field_ros.types import TactileCloud, VoxelGrid
from tactile_field_ros.validation import ValidationError


@dataclass(frozen=True)
class GroundTruthField:
    """The unit-cube field (bounds [-1, 1]^3 on ``grid``) and the map back to metres."""

    grid: VoxelGrid
    transform: UnitCubeTransform
    metadata: dict[str, object] = field(default_factory=dict)

    def metric_grid(self) -> VoxelGrid:
        """The same values with metric bounds in the object frame (for RViz / planning in metres)."""
        lo, hi = self.transform.metric_bounds
        return VoxelGrid(self.grid.values, lo, hi, self.grid.frame_id, self.grid.stamp)


def build_ground_truth_field(
    cloud: TactileCloud,
    sigma: DensityFn | DensityGrid,
    *,
    bbox: tuple[np.ndarray, np.ndarray] | None = None,
    shape: tuple[int, int, int] = (100, 100, 100),
    radius: float = DEFAULT_RADIUS,
    k: int = DEFAULT_K,
    eps: float = DEFAULT_EPS,
    density_threshold: float = 0.0,
    margin: float = 0.0,
    workers: int = 2,
) -> GroundTruthField:
    """Eq. 5 voxelized on the normalized cube from an object-frame tactile cloud and a density.

    ``bbox`` (min, max in metres) defaults to the cells of a DensityGrid above ``density_threshold``;
    with a plain callable sigma it must be given.
    """
    shape = check_grid_shape(shape)
    if isinstance(sigma, DensityGrid) and cloud.frame_id != sigma.frame_id:
        raise ValidationError(f"cloud.frame_id: {cloud.frame_id!r} differs from the density's {sigma.frame_id!r}")
    if bbox is None:
        if not isinstance(sigma, DensityGrid):
            raise ValidationError("bbox: needed when sigma is a callable (no grid to take the object's box from)")
        bbox = sigma.occupied_bounds(density_threshold)
    tf = unit_cube_transform(bbox[0], bbox[1], margin)
    centres_unit = voxel_centres(shape)
    occ = occupancy(sigma, tf.to_metric(centres_unit), density_threshold).reshape(shape)
    values = tactile_field_on_grid(tf.to_unit(cloud.points), cloud.pressures, occ, radius, k, eps, workers=workers)
    meta = {
        **tf.as_metadata(),
        "radius_unit": radius,
        "k": k,
        "eps": eps,
        "density_threshold": density_threshold,
        "n_points": len(cloud),
        "equation": "paper eq. 5",
    }
    return GroundTruthField(VoxelGrid.unit_cube(values, cloud.frame_id, cloud.stamp), tf, meta)
