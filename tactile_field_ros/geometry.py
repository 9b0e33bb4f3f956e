# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Rigid transforms (SE(3)) with ROS conventions.

Quaternions are stored x, y, z, w, the order ROS messages and scipy's ``Rotation`` both use, so no
reordering happens anywhere between a ``geometry_msgs/Quaternion`` and the maths. A ``Pose`` maps
points from its child frame into its parent frame (``p_parent = R p_child + t``), as a tf2
transform ``parent -> child`` does.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from tactile_field_ros.validation import ValidationError, as_finite_array

#: How far a quaternion's norm may stray from 1 before it is refused rather than renormalized.
#: Messages carry float64, but recordings made from float32 sources drift by ~1e-7.
UNIT_QUATERNION_TOLERANCE = 1e-3


def normalize_quaternion(q: np.ndarray, field: str = "orientation") -> np.ndarray:
    """Return ``q`` (x, y, z, w) scaled to unit norm, refusing ones that are far from unit.

    A far-from-unit quaternion almost always means a wrong field order or an uninitialised message,
    so it is refused instead of silently normalized.
    """
    q = as_finite_array(q, field, shape=(4,), dtype=np.float64)
    norm = float(np.linalg.norm(q))
    if abs(norm - 1.0) > UNIT_QUATERNION_TOLERANCE:
        raise ValidationError(f"{field}: quaternion (x, y, z, w) = {q.tolist()} has norm {norm:.6g}, expected 1")
    return q / norm


@dataclass(frozen=True)
class Pose:
    """A rigid transform: ``position`` (3,) in metres and unit quaternion ``orientation`` (x, y, z, w)."""

    position: np.ndarray
    orientation: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "position", as_finite_array(self.position, "Pose.position", shape=(3,)))
        object.__setattr__(self, "orientation", normalize_quaternion(self.orientation, "Pose.orientation"))

    @classmethod
    def identity(cls) -> Pose:
        """The transform that changes nothing."""
        return cls(np.zeros(3), np.array([0.0, 0.0, 0.0, 1.0]))

    @classmethod
    def from_matrix(cls, matrix: np.ndarray) -> Pose:
        """Build from a 4x4 homogeneous matrix (its rotation block must be orthonormal)."""
        m = as_finite_array(matrix, "Pose matrix", shape=(4, 4))
        rot = m[:3, :3]
        if not np.allclose(rot @ rot.T, np.eye(3), atol=1e-5) or np.linalg.det(rot) < 0:
            raise ValidationError("Pose matrix: the 3x3 block is not a proper rotation")
        return cls(m[:3, 3].copy(), Rotation.from_matrix(rot).as_quat())

    @property
    def rotation(self) -> Rotation:
        """The orientation as a scipy ``Rotation``."""
        return Rotation.from_quat(self.orientation)

    def as_matrix(self) -> np.ndarray:
        """The 4x4 homogeneous matrix."""
        m = np.eye(4)
        m[:3, :3] = self.rotation.as_matrix()
        m[:3, 3] = self.position
        return m

    def inverse(self) -> Pose:
        """The transform going the other way (child <- parent)."""
        inv_rot = self.rotation.inv()
        return Pose(-inv_rot.apply(self.position), inv_rot.as_quat())

    def __matmul__(self, other: Pose) -> Pose:
        """Compose: ``(a @ b)`` applies ``b`` first, then ``a`` (matrix order)."""
        rot = self.rotation
        return Pose(self.position + rot.apply(other.position), (rot * other.rotation).as_quat())

    def transform_points(self, points: np.ndarray) -> np.ndarray:
        """Map (N, 3) points from the child frame into the parent frame."""
        pts = np.asarray(points, dtype=np.float64)
        if pts.ndim != 2 or pts.shape[1] != 3:
            raise ValidationError(f"points: expected shape (N, 3), got {pts.shape}")
        return pts @ self.rotation.as_matrix().T + self.position

    def approx_equal(self, other: Pose, atol: float = 1e-9) -> bool:
        """Equal up to ``atol``, treating q and -q as the same rotation."""
        same_q = np.allclose(self.orientation, other.orientation, atol=atol) or np.allclose(
            self.orientation, -other.orientation, atol=atol
        )
        return same_q and np.allclose(self.position, other.position, atol=atol)


def interpolate_pose(p0: Pose, p1: Pose, alpha: float) -> Pose:
    """Pose a fraction ``alpha`` of the way from ``p0`` to ``p1``: linear in position, slerp in rotation.

    ``alpha`` outside [0, 1] extrapolates the position only and clamps the rotation, because slerp
    beyond its ends is rarely what a pose buffer should do.
    """
    if not np.isfinite(alpha):
        raise ValidationError(f"alpha: must be finite, got {alpha}")
    position = (1.0 - alpha) * p0.position + alpha * p1.position
    rots = Rotation.from_quat(np.stack([p0.orientation, p1.orientation]))
    quat = Slerp([0.0, 1.0], rots)(float(np.clip(alpha, 0.0, 1.0))).as_quat()
    return Pose(position, quat)


def look_at(eye: np.ndarray, target: np.ndarray, up: np.ndarray | None = None) -> Pose:
    """Pose of an optical frame (REP-103: z forward, x right, y down) at ``eye`` looking at ``target``.

    The returned pose maps camera-optical coordinates into the world frame.
    """
    eye = as_finite_array(eye, "eye", shape=(3,))
    target = as_finite_array(target, "target", shape=(3,))
    up = as_finite_array([0.0, 0.0, 1.0] if up is None else up, "up", shape=(3,))
    z = target - eye
    if np.linalg.norm(z) < 1e-12:
        raise ValidationError("look_at: eye and target coincide")
    z = z / np.linalg.norm(z)
    x = np.cross(z, up)
    if np.linalg.norm(x) < 1e-9:  # looking straight along `up`: pick any perpendicular
        x = np.cross(z, np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0]))
    x = x / np.linalg.norm(x)
    y = np.cross(z, x)
    m = np.eye(4)
    m[:3, 0], m[:3, 1], m[:3, 2], m[:3, 3] = x, y, z, eye
    return Pose.from_matrix(m)
