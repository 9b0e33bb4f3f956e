# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The normalized cube [-1, 1]^3: voxel centres, and the map between metres and cube units.

The paper centres the field on the object's bounding-box centre and rescales it into [-1, 1]^3. The
scale is uniform (one factor for all axes) so shapes keep their aspect ratio: the longest bounding-box
side spans the cube (less an optional margin), the others are centred inside it.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactile_field_ros.validation import ValidationError, as_finite_array


def check_grid_shape(shape: object, field: str = "shape") -> tuple[int, int, int]:
    """A (D, H, W) tuple of positive ints."""
    try:
        dims = tuple(int(d) for d in shape)  # type: ignore[union-attr]
    except (TypeError, ValueError) as exc:
        raise ValidationError(f"{field}: expected three positive integers, got {shape!r}") from exc
    if len(dims) != 3 or min(dims) < 1:
        raise ValidationError(f"{field}: expected three positive integers, got {shape!r}")
    return dims  # type: ignore[return-value]


def axis_centres(n: int) -> np.ndarray:
    """Voxel-centre coordinates along one axis of n voxels over [-1, 1]: -1 + (i + 0.5) * 2 / n."""
    return -1.0 + (np.arange(n) + 0.5) * (2.0 / n)


def voxel_centres(shape: tuple[int, int, int]) -> np.ndarray:
    """All voxel centres of a (D, H, W) grid over [-1, 1]^3 as (D*H*W, 3), in C order of the field."""
    d, h, w = check_grid_shape(shape)
    xs, ys, zs = axis_centres(d), axis_centres(h), axis_centres(w)
    return np.stack(np.meshgrid(xs, ys, zs, indexing="ij"), axis=-1).reshape(-1, 3)


@dataclass(frozen=True)
class UnitCubeTransform:
    """``x_unit = (x_metric - center) * scale``: metres in the object frame -> normalized cube units."""

    center: np.ndarray
    scale: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", as_finite_array(self.center, "UnitCubeTransform.center", shape=(3,)))
        if not (np.isfinite(self.scale) and self.scale > 0):
            raise ValidationError(f"UnitCubeTransform.scale: must be finite and > 0, got {self.scale!r}")
        object.__setattr__(self, "scale", float(self.scale))

    def to_unit(self, points: np.ndarray) -> np.ndarray:
        """(N, 3) metres -> cube units."""
        return (np.asarray(points, dtype=np.float64) - self.center) * self.scale

    def to_metric(self, points: np.ndarray) -> np.ndarray:
        """(N, 3) cube units -> metres."""
        return np.asarray(points, dtype=np.float64) / self.scale + self.center

    @property
    def metric_bounds(self) -> tuple[np.ndarray, np.ndarray]:
        """The cube [-1, 1]^3 in metres (what a VoxelGrid's bounds record)."""
        half = 1.0 / self.scale
        return self.center - half, self.center + half

    def as_metadata(self) -> dict[str, object]:
        """JSON-ready record, so a saved field can be mapped back to metres."""
        return {"unit_cube_center_m": self.center.tolist(), "unit_cube_scale_per_m": self.scale}


def unit_cube_transform(bbox_min: np.ndarray, bbox_max: np.ndarray, margin: float = 0.0) -> UnitCubeTransform:
    """The uniform map putting the box's centre at 0 and its longest side on [-(1 - margin), 1 - margin]."""
    lo = as_finite_array(bbox_min, "bbox_min", shape=(3,))
    hi = as_finite_array(bbox_max, "bbox_max", shape=(3,))
    if np.any(hi < lo):
        raise ValidationError(f"bbox_max: must be >= bbox_min on every axis, got {lo} .. {hi}")
    extent = float(np.max(hi - lo))
    if extent <= 0:
        raise ValidationError("bbox_min/bbox_max: the bounding box is a single point")
    if not 0.0 <= margin < 1.0:
        raise ValidationError(f"margin: must lie in [0, 1), got {margin!r}")
    return UnitCubeTransform((lo + hi) / 2.0, 2.0 * (1.0 - margin) / extent)


def normalize_to_unit_cube(
    points: np.ndarray, bbox_min: np.ndarray, bbox_max: np.ndarray, margin: float = 0.0
) -> tuple[np.ndarray, UnitCubeTransform]:
    """Points (N, 3) in metres -> cube units about the bounding-box centre, with the transform used."""
    tf = unit_cube_transform(bbox_min, bbox_max, margin)
    pts = as_finite_array(points, "points", shape=(None, 3))
    return tf.to_unit(pts), tf
