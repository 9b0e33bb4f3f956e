# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""tactile_fusion: GelSight contact points + mocap poses -> object-frame tactile cloud -> field S(x).

Streams are joined the way tf2 does it: mocap poses (fast) go into pose buffers and each contact
frame (slow) waits until both buffers reach past its stamp, then takes poses interpolated there.
A frame whose poses never become trustworthy (gap, lost tracking, too old) is dropped and counted.
The field (paper eq. 5, voxelized on the normalized cube) is published latched every
``field_every_n_frames`` frames and once more at shutdown.
"""

from __future__ import annotations

import collections
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import numpy as np

from nodes.component import Component, In, Out, param
from nodes.rclpy_host import run_component
from tactile_field_ros.fusion import (
    DEFAULT_EPS,
    DEFAULT_K,
    DEFAULT_RADIUS,
    GroundTruthField,
    PoseBuffer,
    PoseBufferParams,
    build_ground_truth_field,
    load_density_grid,
)
from tactile_field_ros.geometry import Pose
from tactile_field_ros.types import PoseSample, TactileCloud, VoxelGrid
from tactile_field_ros.validation import ValidationError


@dataclass(frozen=True)
class FusionParams:
    """Parameters of tactile_fusion (see the fusion library for the meaning of r, K and eps)."""

    radius: float = param(DEFAULT_RADIUS, "neighbourhood radius r of eq. 5, normalized-cube units", low=1e-4, high=1.0)
    k: int = param(DEFAULT_K, "K: how many of the largest pressures within r are averaged", low=1, high=1024)
    eps: float = param(DEFAULT_EPS, "value where the object is but no touch is near", low=0.0, high=1.0)
    grid_size: int = param(100, "voxels per axis of the field", low=4, high=512)
    margin: float = param(0.0, "extra border around the object's box before normalizing, metres", low=0.0, high=1.0)
    density_file: str = param("", "geometry density grid (.npz, see fusion.density); empty: given in code")
    density_threshold: float = param(0.0, "sigma above which a point counts as inside the object", low=0.0, high=1e9)
    max_pose_gap_s: float = param(0.05, "refuse a frame when its neighbouring poses are further apart", low=1e-4,
                                  high=10.0)
    clock_offset_ns: int = param(0, "mocap clock minus sensor clock, ns", low=-10**12, high=10**12)
    max_wait_s: float = param(1.0, "drop a frame whose poses have not arrived within this time", low=0.0, high=60.0)
    use_object_pose: bool = param(True, "track the object with mocap (else the object frame is the world)")
    skin_in_body: list = param([0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
                               "gelsight_skin pose in the sensor's rigid body: x y z qx qy qz qw")
    field_every_n_frames: int = param(0, "publish the field every N fused frames (0: only at shutdown)", low=0,
                                      high=10**9)
    object_frame: str = param("object", "frame of the fused cloud and field")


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
        buf = PoseBufferParams(max_gap_ns=int(p.max_pose_gap_s * 1e9), clock_offset_ns=p.clock_offset_ns)
        self.sensor_poses = PoseBuffer(buf)
        self.object_poses = PoseBuffer(buf)
        self.sigma = sigma if sigma is not None else (load_density_grid(p.density_file) if p.density_file else None)
        self.bbox = bbox
        self._pending: collections.deque[TactileCloud] = collections.deque()
        self._points: list[np.ndarray] = []
        self._pressures: list[np.ndarray] = []
        self.frames_fused = 0
        self.frames_dropped: collections.Counter[str] = collections.Counter()
        self.result: GroundTruthField | None = None
        self._last_stamp = 0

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
        if cloud.stamp < self._last_stamp:
            raise ValidationError(f"contact frame at {cloud.stamp} ns is older than the last one ({self._last_stamp})")
        self._last_stamp = cloud.stamp
        self._pending.append(cloud)
        self._resolve()

    # -- joining by time ---------------------------------------------------------------------

    def _resolve(self) -> None:
        """Fuse every pending frame whose pose buffers now reach past its stamp."""
        wait_ns = int(self.params.max_wait_s * 1e9)
        while self._pending:
            frame = self._pending[0]
            covered = [self.sensor_poses.newest_stamp()]
            if self.params.use_object_pose:
                covered.append(self.object_poses.newest_stamp())
            newest = max((c for c in covered if c is not None), default=None)
            if all(c is not None and c >= frame.stamp for c in covered):
                self._pending.popleft()
                self._fuse(frame)
            elif newest is not None and newest - frame.stamp > wait_ns:
                self._pending.popleft()
                self.frames_dropped["no_pose_in_time"] += 1
            else:
                return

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
        self.points.publish(TactileCloud(frame.stamp, self.params.object_frame, pts, frame.pressures))
        n = self.params.field_every_n_frames
        if n and self.frames_fused % n == 0:
            self.publish_field()

    # -- the field -----------------------------------------------------------------------------

    def cloud(self) -> TactileCloud:
        """Everything fused so far, in the object frame."""
        if not self._points:
            return TactileCloud(self._last_stamp, self.params.object_frame, np.zeros((0, 3)), np.zeros(0))
        return TactileCloud(self._last_stamp, self.params.object_frame, np.concatenate(self._points),
                            np.concatenate(self._pressures))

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
