# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The planner and tactile_fusion components run in the local host on real messages."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.geometry import Pose
from tactile_field_ros.planning.scenes import synthetic_field
from tactile_field_ros.types import PlannedPath, PoseSample, SuperlevelSet, TactileCloud, ValidationError, VoxelGrid
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_nodes.local_host import LocalHost, RawMessage
from tactile_field_ros_nodes.planner import PlannerNode, PlannerParams
from tactile_field_ros_nodes.tactile_fusion import MAX_PENDING_FRAMES, FusionParams, TactileFusionNode


def test_planner_node_plans_around_the_field_and_publishes_a_path() -> None:
    grid = synthetic_field("heavy", n=32, seed=0)
    planner = PlannerNode(PlannerParams(tau=0.09, time_limit=0.5))
    host = LocalHost([planner], strict_cdr=True)
    paths: list[PlannedPath] = []
    host.add_sink(type("S", (), {"wants": lambda s, t: t == "/planner/path",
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


def test_fusion_drops_frames_across_a_pose_gap() -> None:
    fusion = TactileFusionNode(FusionParams(use_object_pose=False, max_pose_gap_s=0.01))
    host = LocalHost([fusion])
    frame = TactileCloud(50_000_000, "gelsight_skin", np.zeros((1, 3)), np.array([0.5]))
    host.add_source([("mocap/gelsight/pose", 0, _sensor_pose(0, 0.0)),
                     ("gelsight/contact_points", 50_000_000, frame),
                     ("mocap/gelsight/pose", 100_000_000, _sensor_pose(100_000_000, 0.0))])
    host.run()
    host.close()
    assert fusion.frames_fused == 0 and dict(fusion.frames_dropped) == {"untrusted_pose": 1}


MS = 1_000_000


def _frame(stamp: int) -> TactileCloud:
    return TactileCloud(stamp, "gelsight_skin", np.zeros((1, 3)), np.array([0.5]))


def _pose_stream(start_ms: int, end_ms: int, step_ms: int = 10) -> list[tuple[str, int, PoseSample]]:
    """Sensor poses whose z equals their time in seconds, so a fused point's z says which stamp it took."""
    return [("mocap/gelsight/pose", t * MS, _sensor_pose(t * MS, t / 1000))
            for t in range(start_ms, end_ms + 1, step_ms)]


def _run_fusion(messages: list[tuple[str, int, object]], **params: object) -> tuple[TactileFusionNode, object]:
    fusion = TactileFusionNode(FusionParams(use_object_pose=False, **params))
    host = LocalHost([fusion])
    host.add_source(sorted(messages, key=lambda m: m[1]))
    stats = host.run()
    host.close()
    return fusion, stats


def test_one_frame_stamped_in_the_future_is_dropped_and_fusion_goes_on() -> None:
    # 19 frames at 10 Hz, each delivered 20 ms after its stamp; the second one claims a stamp 10 s ahead.
    stamps = [100 * MS * (k + 1) for k in range(19)]
    claimed = [s + 10_000 * MS if k == 1 else s for k, s in enumerate(stamps)]
    frames = [("gelsight/contact_points", s + 20 * MS, _frame(c)) for s, c in zip(stamps, claimed)]
    fusion, stats = _run_fusion(_pose_stream(0, 2000) + frames)
    assert fusion.frames_fused == 18
    assert dict(fusion.frames_dropped) == {"future_stamp": 1}
    assert stats.dropped_total == 0
    expected = [s / 1e9 for k, s in enumerate(stamps) if k != 1]
    np.testing.assert_allclose(fusion.cloud().points[:, 2], expected, atol=1e-6)


def test_frames_out_of_order_within_the_window_are_fused_and_older_ones_are_stale() -> None:
    frames = [("gelsight/contact_points", 60 * MS, _frame(55 * MS)),
              ("gelsight/contact_points", 61 * MS, _frame(35 * MS)),  # older than the previous frame: still joined
              ("gelsight/contact_points", 62 * MS, _frame(5 * MS))]  # before the first buffered pose
    fusion, stats = _run_fusion(_pose_stream(20, 100) + frames, max_pose_gap_s=0.015)
    assert fusion.frames_fused == 2 and dict(fusion.frames_dropped) == {"stale_stamp": 1}
    np.testing.assert_allclose(fusion.cloud().points[:, 2], [0.055, 0.035], atol=1e-9)
    assert fusion.cloud().stamp == 55 * MS and stats.dropped_total == 0


def test_a_future_frame_that_arrives_before_any_pose_is_judged_once_poses_arrive() -> None:
    frames = [("gelsight/contact_points", 0, _frame(5_000 * MS)), ("gelsight/contact_points", 1, _frame(50 * MS))]
    fusion, _ = _run_fusion(_pose_stream(10, 100) + frames, max_future_s=0.5)
    assert fusion.frames_fused == 1 and dict(fusion.frames_dropped) == {"future_stamp": 1}


def test_frames_waiting_for_poses_are_bounded() -> None:
    fusion = TactileFusionNode(FusionParams(use_object_pose=False))
    for k in range(MAX_PENDING_FRAMES + 5):
        fusion.on_contacts(_frame(k))
    assert len(fusion._pending) == MAX_PENDING_FRAMES
    assert fusion.frames_dropped == {"no_pose_in_time": 5} and fusion._pending[0].stamp == 5


def test_one_pose_stamped_in_the_future_does_not_move_the_window() -> None:
    # Mocap arrives 30 ms late, contact frames 5 ms late, so each frame waits for the pose after it;
    # one pose packet claims a stamp 10 s ahead.
    poses = [(topic, t + 30 * MS, p) for topic, t, p in _pose_stream(0, 2000)]
    poses.append(("mocap/gelsight/pose", 500 * MS, _sensor_pose(10_000 * MS, 99.0)))
    stamps = [100 * MS * (k + 1) for k in range(19)]
    frames = [("gelsight/contact_points", s + 5 * MS, _frame(s)) for s in stamps]
    fusion, stats = _run_fusion(poses + frames)
    assert fusion.frames_fused == 19 and not fusion.frames_dropped and stats.dropped_total == 0
    assert fusion.sensor_poses.outliers == 1
    np.testing.assert_allclose(fusion.cloud().points[:, 2], [s / 1e9 for s in stamps], atol=1e-6)


def test_frames_time_out_when_the_object_is_never_tracked() -> None:
    frames = [("gelsight/contact_points", t * MS, _frame(t * MS)) for t in range(100, 2001, 100)]
    fusion = TactileFusionNode(FusionParams(use_object_pose=True, max_wait_s=0.5))
    host = LocalHost([fusion])
    host.add_source(sorted(_pose_stream(0, 2000) + frames, key=lambda m: m[1]))
    host.run()
    host.close()
    assert fusion.frames_fused == 0 and len(fusion._pending) <= 6  # frames within 0.5 s of the last pose wait
    assert fusion.frames_dropped == {"no_pose_in_time": 20 - len(fusion._pending)}


def test_planner_draws_the_avoided_set_once_per_field_not_per_goal() -> None:
    values = np.zeros((16, 16, 16), np.float32)
    values[6:10, 6:10, 6:10] = 0.8
    field = VoxelGrid.unit_cube(values, "object", 1_000)
    planner = PlannerNode(PlannerParams(tau=0.5, start=[-0.9, 0, 0], goal=[0.9, 0, 0], time_limit=0.05))
    drawn: list[SuperlevelSet] = []
    host = LocalHost([planner])
    host.add_sink(type("Seen", (), {"wants": lambda self, t: t == "/tactile/superlevel",
                                    "write": lambda self, t, n, s, m: drawn.append(m), "close": lambda self: None})())
    goal = PoseSample(2_000, "object", "goal", Pose(np.array([0.9, 0.5, 0.0]), np.array([0.0, 0.0, 0.0, 1.0])))
    host.add_source([("tactile/predicted_field", 1_000, field), ("planner/goal", 2_000, goal),
                     ("planner/goal", 3_000, goal)])
    with host:
        host.run()
    assert len(drawn) == 1 and drawn[0].grid is field and drawn[0].tau == 0.5
