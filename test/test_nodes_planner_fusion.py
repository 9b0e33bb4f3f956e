# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The planner and tactile_fusion components run in the local host on real messages."""

from __future__ import annotations

import numpy as np
import pytest

from msg_adapters import registry
from nodes.local_host import LocalHost, RawMessage
from nodes.planner import PlannerNode, PlannerParams
from nodes.tactile_fusion import FusionParams, TactileFusionNode
from tactile_field_ros.geometry import Pose
from tactile_field_ros.planning.scenes import synthetic_field
from tactile_field_ros.types import PlannedPath, PoseSample, TactileCloud, ValidationError


def test_planner_node_plans_around_the_field_and_publishes_a_path() -> None:
    grid = synthetic_field("heavy", n=32, seed=0)
    planner = PlannerNode(PlannerParams(tau=0.09, time_limit=0.5))
    host = LocalHost([planner], strict_cdr=True)
    paths: list[PlannedPath] = []
    host.add_sink(type("S", (), {"wants": lambda s, t: t == "planner/path",
                                 "write": lambda s, t, ty, st, p: paths.append(p), "close": lambda s: None})())
    host.add_source([("tactile/predicted_field", 0, RawMessage("sensor_msgs/msg/PointCloud2", registry.encode(grid)))])
    host.run()
    host.close()
    assert len(paths) == 1
    pts = paths[0].points
    assert np.allclose(pts[0], [-1.5, 0, 0]) and np.allclose(pts[-1], [1.5, 0, 0])
    dense = np.concatenate([np.linspace(a, b, 50) for a, b in zip(pts[:-1], pts[1:])])
    assert np.all(grid.sample_nearest(dense) <= 0.09)


def test_planner_params_refuse_bad_start() -> None:
    with pytest.raises(ValidationError, match="'start'"):
        PlannerNode(PlannerParams(start=[0.0, 1.0]))


def _sensor_pose(stamp: int, z: float) -> PoseSample:
    return PoseSample(stamp, "world", "gelsight", Pose(np.array([0.0, 0.0, z]), [0, 0, 0, 1]))


def test_fusion_joins_frames_with_interpolated_poses_and_waits_for_late_mocap() -> None:
    fusion = TactileFusionNode(FusionParams(use_object_pose=False, grid_size=8))
    host = LocalHost([fusion])
    contact = TactileCloud(150, "gelsight_skin", np.array([[0.0, 0.0, 0.0]]), np.array([0.5]))
    # The frame arrives before the mocap sample that brackets it (mocap latency): it must wait.
    host.add_source([("mocap/gelsight/pose", 100, _sensor_pose(100, 1.0)),
                     ("gelsight/contact_points", 150, contact),
                     ("mocap/gelsight/pose", 200, _sensor_pose(200, 2.0))])
    host.run()
    host.close()
    cloud = fusion.cloud()
    assert len(cloud) == 1 and np.allclose(cloud.points[0], [0, 0, 1.5])


def test_fusion_drops_frames_across_a_pose_gap_and_out_of_order_frames() -> None:
    fusion = TactileFusionNode(FusionParams(use_object_pose=False, max_pose_gap_s=0.01))
    host = LocalHost([fusion])
    frame = TactileCloud(50_000_000, "gelsight_skin", np.zeros((1, 3)), np.array([0.5]))
    old = TactileCloud(10, "gelsight_skin", np.zeros((1, 3)), np.array([0.5]))
    host.add_source([("mocap/gelsight/pose", 0, _sensor_pose(0, 0.0)),
                     ("gelsight/contact_points", 50_000_000, frame),
                     ("gelsight/contact_points", 50_000_001, old),
                     ("mocap/gelsight/pose", 100_000_000, _sensor_pose(100_000_000, 0.0))])
    stats = host.run()
    host.close()
    assert fusion.frames_fused == 0 and fusion.frames_dropped["untrusted_pose"] == 1
    assert stats.dropped_total == 1  # the out-of-order frame, refused by the handler
