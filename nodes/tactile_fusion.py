# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""tactile_fusion: GelSight contact points + mocap poses -> object-frame tactile cloud -> field S(x).

Streams are joined the way tf2 does it: mocap poses (fast) go into pose buffers and each contact
frame (slow) waits until both buffers reach past its stamp, then takes poses interpolated there.
Frames may arrive in any order; each is judged against a bounded window, as tf2's message filters
do, never against the newest frame stamp seen (one frame stamped in the future would then make
every later frame look old): a frame older than the pose buffers hold is stale, one stamped more
than ``max_future_s`` ahead of the newest pose is in the future; both are dropped and counted, and
fusion goes on. A lone pose that far ahead does not move the window until the next confirms it.
A frame whose poses never become trustworthy (gap, lost tracking, not arrived within
``max_wait_s``) is dropped and counted too.
The field (paper eq. 5, voxelized on the normalized cube) is published latched every
``field_every_n_frames`` frames and once more at shutdown.
"""

from __future__ import annotations

import bisect
import collections
from collections.abc import Callable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.fusion import (
    DEFAULT_EPS,
    DEFAULT_K,
    DEFAULT_RADIUS,
    DensityGrid,
    GroundTruthField,
    PoseBuffer,
    PoseBufferParams,
    build_ground_truth_field,
    load_density_grid,
    warm_up_kernels,
)
from tactile_field_ros.geometry import Pose
from tactile_field_ros.types import PoseSample, TactileCloud, VoxelGrid
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.component import Component, In, Out, param
from tactile_field_ros_nodes.rclpy_host import run_component

#: Frames kept waiting for their poses at most (mocap down): the oldest is dropped past this.
MAX_PENDING_FRAMES = 1000


@dataclass(frozen=True)
class FusionParams:
    """Parameters of tactile_fusion (see the fusion library for the meaning of r, K and eps)."""

    radius: float = param(DEFAULT_RADIUS, "neighbourhood radius r of eq. 5, normalized-cube units", low=1e-4, high=1.0,
                          live=True)
    k: int = param(DEFAULT_K, "K: how many of the largest pressures within r are averaged", low=1, high=1024, live=True)
    eps: float = param(DEFAULT_EPS, "value where the object is but no touch is near", low=0.0, high=1.0, live=True)
    grid_size: int = param(100, "voxels per axis of the field", low=4, high=512, live=True)
    margin: float = param(0.0, "extra border around the object's box before normalizing, metres", low=0.0, high=1.0,
                          live=True)
    density_file: str = param("", "geometry density grid (.npz, see fusion.density); empty: given in code")
    density_threshold: float = param(0.0, "sigma above which a point counts as inside the object", low=0.0, high=1e9,
                                     live=True)
    max_pose_gap_s: float = param(0.05, "refuse a frame when its neighbouring poses are further apart", low=1e-4,
                                  high=10.0)
    clock_offset_ns: int = param(0, "mocap clock minus sensor clock, ns", low=-10**12, high=10**12)
    max_wait_s: float = param(1.0, "drop a frame whose poses have not arrived within this time", low=0.0, high=60.0,
                              live=True)
    max_future_s: float = param(1.0, "drop a frame stamped further than this ahead of the newest pose (a lone pose "
                                "that far ahead waits for the next to confirm it)", low=0.01, high=60.0)
    use_object_pose: bool = param(True, "track the object with mocap (else the object frame is the world)")
    skin_in_body: list[float] = param([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
                               "gelsight_skin pose in the sensor's rigid body: x y z qx qy qz qw")
    field_every_n_frames: int = param(0, "publish the field every N fused frames (0: only at shutdown)", low=0,
                                      high=10**9, live=True)
    object_frame: str = param("object", "frame of the fused cloud and field")


def load_density_file(path: str) -> DensityGrid:
    """The ``density_file`` parameter's grid, refused in one line naming the parameter when absent.

    Checked at start so the node stops with the parameter to fix (the replay launch sets it with
    density:=FILE) instead of a loader's error that does not say which setting was wrong.
    """
    if not Path(path).is_file():
        raise ValidationError(f"parameter 'density_file': file not found: {Path(path).resolve()} "
                              "(a density grid .npz, see fusion.density; replay.launch.py takes density:=FILE)")
    return load_density_grid(path)


class TactileFusionNode(Component):
    """See the module docstring."""

    name = "tactile_fusion"
    Params = FusionParams
    contacts = In("gelsight/contact_points", TactileCloud, qos="sensor")
    sensor_pose = In("mocap/gelsight/pose", PoseSample, qos="sensor")
    object_pose = In("mocap/object/pose", PoseSample, qos="sensor")
    points = Out("tactile/points", TactileCloud)
    field = Out("tactile/field", VoxelGrid, latched=True)

    def __init__(self, params: FusionParams | None = None, *, sigma: Callable[[np.ndarray], np.ndarray] | None = None,
                 bbox: tuple[np.ndarray, np.ndarray] | None = None, **kwargs: Any) -> None:
        super().__init__(params, **kwargs)
        p = self.params
        if len(p.skin_in_body) != 7:
            raise ValidationError(
                f"parameter 'skin_in_body': expected 7 numbers x y z qx qy qz qw, got {p.skin_in_body}")
        self.body_from_skin = Pose(np.asarray(p.skin_in_body[:3], float), np.asarray(p.skin_in_body[3:], float))
        buf = PoseBufferParams(max_gap_ns=int(p.max_pose_gap_s * 1e9), clock_offset_ns=p.clock_offset_ns,
                               max_jump_ns=int(p.max_future_s * 1e9))
        self.sensor_poses = PoseBuffer(buf)
        self.object_poses = PoseBuffer(buf)
        self.sigma = sigma if sigma is not None else (load_density_file(p.density_file) if p.density_file else None)
        self.bbox = bbox
        self._pending: list[TactileCloud] = []  # waiting for poses, sorted by stamp
        self._points: list[np.ndarray] = []
        self._pressures: list[np.ndarray] = []
        self.frames_fused = 0
        self.frames_dropped: collections.Counter[str] = collections.Counter()
        self.result: GroundTruthField | None = None
        self._newest_fused_stamp = 0

    # -- inputs ------------------------------------------------------------------------------

    def on_sensor_pose(self, sample: PoseSample) -> None:
        """Buffer a pose of the sensor's rigid body."""
        self.sensor_poses.insert(sample)
        self._resolve()

    def on_object_pose(self, sample: PoseSample) -> None:
        """Buffer a pose of the object (when tracked)."""
        if self.params.use_object_pose:
            self.object_poses.insert(sample)
            self._resolve()

    def on_contacts(self, cloud: TactileCloud) -> None:
        """Queue one frame of contact points (sensor frame) until its poses are known."""
        bisect.insort(self._pending, cloud, key=lambda frame: frame.stamp)
        if len(self._pending) > MAX_PENDING_FRAMES:
            self._drop(self._pending.pop(0), "no_pose_in_time", "no pose arrived while the queue filled up")
        self._resolve()

    # -- joining by time ---------------------------------------------------------------------

    def _pose_buffers(self) -> list[PoseBuffer]:
        return [self.sensor_poses, self.object_poses] if self.params.use_object_pose else [self.sensor_poses]

    def _resolve(self) -> None:
        """Fuse, keep or drop each pending frame by where its stamp lies in the pose buffers' window."""
        filled = [b for b in self._pose_buffers() if len(b)]
        if not filled:
            return  # no window yet: nothing can be judged
        oldest = max(b.oldest_stamp() for b in filled)
        reference = max(b.newest_stamp() for b in filled)
        # A frame is joined once every buffer reaches past it; with one still empty (the object never
        # tracked) none is, and frames time out against the other one.
        complete = len(filled) == len(self._pose_buffers())
        covered = min(b.newest_stamp() for b in filled) if complete else None
        future_ns = int(self.params.max_future_s * 1e9)
        wait_ns = int(self.params.max_wait_s * 1e9)
        waiting = []
        for frame in self._pending:
            if frame.stamp > reference + future_ns:
                self._drop(frame, "future_stamp", f"more than {self.params.max_future_s} s ahead of the newest "
                                                  f"pose ({reference} ns)")
            elif frame.stamp < oldest:
                self._drop(frame, "stale_stamp", f"older than the oldest buffered pose ({oldest} ns)")
            elif covered is not None and frame.stamp <= covered:
                self._fuse(frame)
            elif reference - frame.stamp > wait_ns:
                self._drop(frame, "no_pose_in_time", f"poses did not arrive within {self.params.max_wait_s} s")
            else:
                waiting.append(frame)
        self._pending = waiting

    def _drop(self, frame: TactileCloud, reason: str, why: str) -> None:
        self.frames_dropped[reason] += 1
        self.log.warning("tactile_fusion: dropped the contact frame at %d ns (%s): %s", frame.stamp, reason, why)

    def _fuse(self, frame: TactileCloud) -> None:
        world_from_body = self.sensor_poses.at(frame.stamp)
        world_from_object = self.object_poses.at(frame.stamp) if self.params.use_object_pose else Pose.identity()
        if world_from_body is None or world_from_object is None:
            self.frames_dropped["untrusted_pose"] += 1
            return
        object_from_skin = world_from_object.inverse() @ world_from_body @ self.body_from_skin
        pts = object_from_skin.transform_points(frame.points).astype(np.float32)
        self._points.append(pts)
        self._pressures.append(frame.pressures)
        self.frames_fused += 1
        self._newest_fused_stamp = max(self._newest_fused_stamp, frame.stamp)
        self.points.publish(TactileCloud(frame.stamp, self.params.object_frame, pts, frame.pressures))
        n = self.params.field_every_n_frames
        if n and self.frames_fused % n == 0:
            self.publish_field()

    # -- the field -----------------------------------------------------------------------------

    def cloud(self) -> TactileCloud:
        """Everything fused so far, in the object frame."""
        if not self._points:
            return TactileCloud(self._newest_fused_stamp, self.params.object_frame, np.zeros((0, 3)), np.zeros(0))
        return TactileCloud(self._newest_fused_stamp, self.params.object_frame, np.concatenate(self._points),
                            np.concatenate(self._pressures))

    def on_start(self) -> None:
        """Compile the field's loops before the first frame when fields are published while streaming."""
        if self.params.field_every_n_frames and self.sigma is not None:
            warm_up_kernels()

    def compute_field(self) -> GroundTruthField:
        """Eq. 5 on the normalized grid from the cloud fused so far."""
        if self.sigma is None:
            raise ValidationError("tactile_fusion: no geometry density (set 'density_file' or pass sigma)")
        p = self.params
        return build_ground_truth_field(self.cloud(), self.sigma, bbox=self.bbox, shape=(p.grid_size,) * 3,
                                        radius=p.radius, k=p.k, eps=p.eps, density_threshold=p.density_threshold,
                                        margin=p.margin)

    def publish_field(self) -> None:
        """Compute and publish the field in metres (the file keeps the normalized grid + transform)."""
        self.result = self.compute_field()
        self.field.publish(self.result.metric_grid())

    def on_shutdown(self) -> None:
        """Report what was fused and publish the final field."""
        dropped = sum(self.frames_dropped.values()) + len(self._pending)
        self.log.info("fused %d contact frames (%d dropped: %s, %d still waiting for poses)", self.frames_fused,
                      dropped, dict(self.frames_dropped), len(self._pending))
        if self.sigma is not None and self.frames_fused:
            self.publish_field()


def main() -> int:
    """``ros2 run tactile_field_ros tactile_fusion``."""
    return run_component(TactileFusionNode)
