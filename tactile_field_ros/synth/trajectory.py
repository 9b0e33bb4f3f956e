# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Piecewise rigid-body trajectories: keyframed poses, interpolated linearly in position, slerp in rotation.

The capture script keyframes where each tracked body truly is (camera views, every GelSight frame,
object slides); the mocap simulator samples these at its own rate.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial.transform import Rotation, Slerp

from tactile_field_ros.geometry import Pose


class Trajectory:
    """Keyframes (stamps in ns, poses); held constant before the first and after the last keyframe."""

    def __init__(self) -> None:
        self._t: list[int] = []
        self._p: list[np.ndarray] = []
        self._q: list[np.ndarray] = []

    def add(self, stamp_ns: int, pose: Pose) -> None:
        """Append a keyframe; stamps must not go backwards (an equal stamp replaces the last keyframe)."""
        stamp_ns = int(stamp_ns)
        if self._t and stamp_ns < self._t[-1]:
            raise ValueError(f"Trajectory.add: stamp {stamp_ns} before the last keyframe {self._t[-1]}")
        if self._t and stamp_ns == self._t[-1]:
            self._p[-1], self._q[-1] = pose.position, pose.orientation
            return
        self._t.append(stamp_ns)
        self._p.append(pose.position)
        self._q.append(pose.orientation)

    def __len__(self) -> int:
        return len(self._t)

    @property
    def last(self) -> Pose:
        """The latest keyframe pose."""
        return Pose(self._p[-1], self._q[-1])

    @property
    def end_ns(self) -> int:
        """Stamp of the last keyframe."""
        return self._t[-1]

    def sample(self, stamps_ns: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Positions (N, 3) and quaternions (N, 4, xyzw) at the given stamps."""
        if not self._t:
            raise ValueError("Trajectory.sample: no keyframes")
        stamps = np.asarray(stamps_ns, dtype=np.int64)
        t = np.asarray(self._t, dtype=np.int64)
        p = np.stack(self._p)
        if t.size == 1:
            return np.repeat(p, stamps.size, axis=0), np.repeat(np.stack(self._q), stamps.size, axis=0)
        tf = (t - t[0]).astype(np.float64)
        sf = np.clip((stamps - t[0]).astype(np.float64), tf[0], tf[-1])
        pos = np.stack([np.interp(sf, tf, p[:, a]) for a in range(3)], axis=1)
        rots = Slerp(tf, Rotation.from_quat(np.stack(self._q)))(sf)
        return pos, rots.as_quat()
