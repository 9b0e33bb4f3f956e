# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The core data types that flow between components.

They are small frozen dataclasses around numpy arrays. Each one validates itself on construction
(shape, dtype, finite values, unit quaternions, monotonic stamps) so bad data is refused at the
boundary with an error naming the field. Stamps are integer nanoseconds; units are SI.
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.validation import (
    ValidationError,
    as_array,
    as_finite_array,
    check_frame_id,
    check_range,
    check_stamp,
)

__all__ = [
    "IMAGE_ENCODINGS",
    "CameraIntrinsics",
    "ImageFrame",
    "PlannedPath",
    "PoseSample",
    "PressureMap",
    "SuperlevelSet",
    "TactileCloud",
    "ValidationError",
    "VoxelGrid",
]

#: Image encodings the core understands: name -> (numpy dtype, channels).
IMAGE_ENCODINGS: dict[str, tuple[np.dtype, int]] = {
    "rgb8": (np.dtype(np.uint8), 3),
    "bgr8": (np.dtype(np.uint8), 3),
    "mono8": (np.dtype(np.uint8), 1),
    "32FC1": (np.dtype(np.float32), 1),
    "16UC1": (np.dtype(np.uint16), 1),
}


def _freeze(obj: object, name: str, value: object) -> None:
    object.__setattr__(obj, name, value)


@dataclass(frozen=True)
class ImageFrame:
    """An image as (H, W, C) or (H, W) array in one of :data:`IMAGE_ENCODINGS`."""

    stamp: int
    frame_id: str
    encoding: str
    data: np.ndarray

    def __post_init__(self) -> None:
        _freeze(self, "stamp", check_stamp(self.stamp, "ImageFrame.stamp"))
        _freeze(self, "frame_id", check_frame_id(self.frame_id, "ImageFrame.frame_id"))
        if self.encoding not in IMAGE_ENCODINGS:
            raise ValidationError(
                f"ImageFrame.encoding: unsupported {self.encoding!r}, expected one of {sorted(IMAGE_ENCODINGS)}"
            )
        dtype, channels = IMAGE_ENCODINGS[self.encoding]
        data = np.asarray(self.data)
        if data.dtype != dtype:
            raise ValidationError(f"ImageFrame.data: encoding {self.encoding} needs dtype {dtype}, got {data.dtype}")
        if channels == 1 and data.ndim == 3 and data.shape[2] == 1:
            data = data[:, :, 0]
        want_ndim = 2 if channels == 1 else 3
        if data.ndim != want_ndim or (channels > 1 and data.shape[2] != channels):
            raise ValidationError(
                f"ImageFrame.data: encoding {self.encoding} needs shape (H, W{'' if channels == 1 else ', 3'}), "
                f"got {data.shape}"
            )
        if data.shape[0] == 0 or data.shape[1] == 0:
            raise ValidationError(f"ImageFrame.data: empty image of shape {data.shape}")
        _freeze(self, "data", data)

    @property
    def height(self) -> int:
        """Rows."""
        return int(self.data.shape[0])

    @property
    def width(self) -> int:
        """Columns."""
        return int(self.data.shape[1])


@dataclass(frozen=True)
class CameraIntrinsics:
    """A pinhole camera (sensor_msgs/CameraInfo's K and distortion) at a given resolution."""

    stamp: int
    frame_id: str
    width: int
    height: int
    k: np.ndarray
    distortion_model: str = "plumb_bob"
    d: np.ndarray = field(default_factory=lambda: np.zeros(5))

    def __post_init__(self) -> None:
        _freeze(self, "stamp", check_stamp(self.stamp, "CameraIntrinsics.stamp"))
        _freeze(self, "frame_id", check_frame_id(self.frame_id, "CameraIntrinsics.frame_id"))
        for name in ("width", "height"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value <= 0:
                raise ValidationError(f"CameraIntrinsics.{name}: expected a positive integer, got {value!r}")
            _freeze(self, name, int(value))
        k = as_finite_array(self.k, "CameraIntrinsics.k", shape=(3, 3))
        if k[0, 0] <= 0 or k[1, 1] <= 0:
            raise ValidationError(f"CameraIntrinsics.k: focal lengths must be positive, got fx={k[0, 0]}, fy={k[1, 1]}")
        _freeze(self, "k", k)
        _freeze(self, "d", as_finite_array(self.d, "CameraIntrinsics.d", ndim=1))

    @classmethod
    def from_fov(cls, width: int, height: int, fx: float, fy: float | None = None, *, stamp: int = 0,
                 frame_id: str = "camera_color_optical_frame") -> CameraIntrinsics:
        """A distortion-free camera with the principal point at the image centre."""
        fy = fx if fy is None else fy
        k = np.array([[fx, 0.0, width / 2.0], [0.0, fy, height / 2.0], [0.0, 0.0, 1.0]])
        return cls(stamp, frame_id, width, height, k)

    @property
    def fx(self) -> float:
        """Focal length along x in pixels."""
        return float(self.k[0, 0])

    @property
    def fy(self) -> float:
        """Focal length along y in pixels."""
        return float(self.k[1, 1])

    @property
    def cx(self) -> float:
        """Principal point x in pixels."""
        return float(self.k[0, 2])

    @property
    def cy(self) -> float:
        """Principal point y in pixels."""
        return float(self.k[1, 2])

    def scaled(self, width: int, height: int) -> CameraIntrinsics:
        """The same camera resampled to another resolution (for training-size renders)."""
        sx, sy = width / self.width, height / self.height
        k = self.k.copy()
        k[0] *= sx
        k[1] *= sy
        return CameraIntrinsics(self.stamp, self.frame_id, width, height, k, self.distortion_model, self.d)


@dataclass(frozen=True)
class PoseSample:
    """A tracked rigid-body pose: ``pose`` maps ``child_frame_id`` coordinates into ``frame_id``."""

    stamp: int
    frame_id: str
    child_frame_id: str
    pose: Pose
    tracking_valid: bool = True

    def __post_init__(self) -> None:
        _freeze(self, "stamp", check_stamp(self.stamp, "PoseSample.stamp"))
        _freeze(self, "frame_id", check_frame_id(self.frame_id, "PoseSample.frame_id"))
        _freeze(self, "child_frame_id", check_frame_id(self.child_frame_id, "PoseSample.child_frame_id"))
        if not isinstance(self.pose, Pose):
            raise ValidationError(f"PoseSample.pose: expected a Pose, got {type(self.pose).__name__}")
        _freeze(self, "tracking_valid", bool(self.tracking_valid))


@dataclass(frozen=True)
class PressureMap:
    """Normalized pressures s_j = P_j / P_max on the sensor's skin grid (paper eq. 3), rows x cols."""

    stamp: int
    frame_id: str
    values: np.ndarray

    def __post_init__(self) -> None:
        _freeze(self, "stamp", check_stamp(self.stamp, "PressureMap.stamp"))
        _freeze(self, "frame_id", check_frame_id(self.frame_id, "PressureMap.frame_id"))
        values = as_finite_array(self.values, "PressureMap.values", ndim=2, dtype=np.float32)
        check_range(values, "PressureMap.values", 0.0, 1.0)
        _freeze(self, "values", values)


@dataclass(frozen=True)
class TactileCloud:
    """Points (N, 3) in metres with their normalized pressures (N,) in [0, 1] (paper eq. 4)."""

    stamp: int
    frame_id: str
    points: np.ndarray
    pressures: np.ndarray

    def __post_init__(self) -> None:
        _freeze(self, "stamp", check_stamp(self.stamp, "TactileCloud.stamp"))
        _freeze(self, "frame_id", check_frame_id(self.frame_id, "TactileCloud.frame_id"))
        points = as_finite_array(self.points, "TactileCloud.points", shape=(None, 3), dtype=np.float32)
        pressures = as_finite_array(self.pressures, "TactileCloud.pressures", ndim=1, dtype=np.float32)
        if pressures.shape[0] != points.shape[0]:
            raise ValidationError(
                f"TactileCloud.pressures: {pressures.shape[0]} values for {points.shape[0]} points"
            )
        check_range(pressures, "TactileCloud.pressures", 0.0, 1.0)
        _freeze(self, "points", points)
        _freeze(self, "pressures", pressures)

    def __len__(self) -> int:
        return int(self.points.shape[0])


@dataclass(frozen=True)
class VoxelGrid:
    """A scalar field sampled at voxel centres of an axis-aligned box.

    ``values[i, j, k]`` is the value at ``bounds_min + (idx + 0.5) * (bounds_max - bounds_min) / shape``
    for idx = (i, j, k) along (x, y, z). With bounds [-1, 1]^3 this is the paper's normalized grid.
    """

    values: np.ndarray
    bounds_min: np.ndarray
    bounds_max: np.ndarray
    frame_id: str = "object"
    stamp: int = 0

    def __post_init__(self) -> None:
        values = as_finite_array(self.values, "VoxelGrid.values", ndim=3, dtype=np.float32)
        if min(values.shape) == 0:
            raise ValidationError(f"VoxelGrid.values: empty grid of shape {values.shape}")
        lo = as_finite_array(self.bounds_min, "VoxelGrid.bounds_min", shape=(3,))
        hi = as_finite_array(self.bounds_max, "VoxelGrid.bounds_max", shape=(3,))
        if np.any(hi <= lo):
            raise ValidationError(f"VoxelGrid.bounds_max: must exceed bounds_min on every axis, got {lo} .. {hi}")
        _freeze(self, "values", values)
        _freeze(self, "bounds_min", lo)
        _freeze(self, "bounds_max", hi)
        _freeze(self, "frame_id", check_frame_id(self.frame_id, "VoxelGrid.frame_id"))
        _freeze(self, "stamp", check_stamp(self.stamp, "VoxelGrid.stamp"))

    @classmethod
    def unit_cube(cls, values: np.ndarray, frame_id: str = "object", stamp: int = 0) -> VoxelGrid:
        """A grid over the paper's normalized cube [-1, 1]^3."""
        return cls(values, -np.ones(3), np.ones(3), frame_id, stamp)

    @property
    def shape(self) -> tuple[int, int, int]:
        """Voxels along x, y, z."""
        return tuple(int(s) for s in self.values.shape)  # type: ignore[return-value]

    @property
    def voxel_size(self) -> np.ndarray:
        """Edge lengths of one voxel (3,)."""
        return (self.bounds_max - self.bounds_min) / np.asarray(self.values.shape, dtype=np.float64)

    def axis_centres(self) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Voxel-centre coordinates along x, y and z."""
        size = self.voxel_size
        return tuple(  # type: ignore[return-value]
            self.bounds_min[a] + (np.arange(self.values.shape[a]) + 0.5) * size[a] for a in range(3)
        )

    def centres(self) -> np.ndarray:
        """All voxel centres, (D*H*W, 3), in C order of ``values``."""
        xs, ys, zs = self.axis_centres()
        grid = np.stack(np.meshgrid(xs, ys, zs, indexing="ij"), axis=-1)
        return grid.reshape(-1, 3)

    def index_of(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Nearest-voxel indices (N, 3) of points and a mask of the points inside the box."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        idx = np.floor((pts - self.bounds_min) / self.voxel_size).astype(np.int64)
        inside = np.all((idx >= 0) & (idx < np.asarray(self.values.shape)), axis=1)
        return idx, inside

    def sample_nearest(self, points: np.ndarray, outside: float = 0.0) -> np.ndarray:
        """Field values at points by nearest voxel; ``outside`` where a point leaves the box."""
        idx, inside = self.index_of(points)
        out = np.full(idx.shape[0], outside, dtype=np.float32)
        i = idx[inside]
        out[inside] = self.values[i[:, 0], i[:, 1], i[:, 2]]
        return out


@dataclass(frozen=True)
class SuperlevelSet:
    """{S > tau} of a field, for people to look at (RViz / Foxglove markers), not for planners.

    Why a type of its own: the region a planner treats as contact is what a user wants to see beside
    the path; it travels as markers, which cannot be read back into a field (subscribe to the field
    for data), so it keeps the whole grid and the threshold and the adapter draws it.
    """

    grid: VoxelGrid
    tau: float

    def __post_init__(self) -> None:
        if not isinstance(self.grid, VoxelGrid):
            raise ValidationError(f"SuperlevelSet.grid: expected a VoxelGrid, got {type(self.grid).__name__}")
        if isinstance(self.tau, bool) or not isinstance(self.tau, int | float) or not np.isfinite(self.tau):
            raise ValidationError(f"SuperlevelSet.tau: expected a finite number, got {self.tau!r}")

    @property
    def stamp(self) -> int:
        """The field's stamp."""
        return self.grid.stamp

    @property
    def frame_id(self) -> str:
        """The field's frame."""
        return self.grid.frame_id


@dataclass(frozen=True)
class PlannedPath:
    """Waypoints (N, 3) in metres in ``frame_id``, with non-decreasing integer-ns stamps (N,)."""

    points: np.ndarray
    stamps: np.ndarray
    frame_id: str = "object"

    def __post_init__(self) -> None:
        points = as_finite_array(self.points, "PlannedPath.points", shape=(None, 3))
        if points.shape[0] == 0:
            raise ValidationError("PlannedPath.points: a path needs at least one waypoint")
        stamps = as_array(self.stamps, "PlannedPath.stamps", ndim=1)
        if stamps.shape[0] != points.shape[0]:
            raise ValidationError(f"PlannedPath.stamps: {stamps.shape[0]} stamps for {points.shape[0]} waypoints")
        if not np.issubdtype(stamps.dtype, np.integer):
            raise ValidationError(f"PlannedPath.stamps: expected integer nanoseconds, got dtype {stamps.dtype}")
        stamps = stamps.astype(np.int64)
        if np.any(stamps < 0):
            raise ValidationError("PlannedPath.stamps: must be >= 0 ns")
        if np.any(np.diff(stamps) < 0):
            first = int(np.argmax(np.diff(stamps) < 0))
            raise ValidationError(
                f"PlannedPath.stamps: not monotonic at waypoint {first + 1} ({stamps[first]} -> {stamps[first + 1]})"
            )
        _freeze(self, "points", points)
        _freeze(self, "stamps", stamps)
        _freeze(self, "frame_id", check_frame_id(self.frame_id, "PlannedPath.frame_id"))

    @classmethod
    def from_points(cls, points: np.ndarray, stamp: int = 0, frame_id: str = "object") -> PlannedPath:
        """A path whose waypoints all carry one stamp (a geometric plan, not a trajectory)."""
        pts = np.asarray(points, dtype=np.float64)
        return cls(pts, np.full(pts.shape[0] if pts.ndim == 2 else 0, check_stamp(stamp), dtype=np.int64), frame_id)

    def length(self) -> float:
        """Total Euclidean length in metres."""
        return float(np.linalg.norm(np.diff(self.points, axis=0), axis=1).sum())
