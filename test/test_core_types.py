# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Core types and SE(3) maths: construction-time validation and the conventions others rely on."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tactile_field_ros.field_io import load_field, save_field
from tactile_field_ros.geometry import Pose, interpolate_pose, look_at
from tactile_field_ros.types import (
    CameraIntrinsics,
    ImageFrame,
    PlannedPath,
    PoseSample,
    PressureMap,
    TactileCloud,
    ValidationError,
    VoxelGrid,
)


def random_pose(rng: np.random.Generator) -> Pose:
    return Pose(rng.normal(size=3), Rotation.random(random_state=rng.integers(1 << 31)).as_quat())


def test_pose_compose_inverse_and_matrix_agree() -> None:
    rng = np.random.default_rng(0)
    a, b = random_pose(rng), random_pose(rng)
    assert np.allclose((a @ b).as_matrix(), a.as_matrix() @ b.as_matrix())
    assert (a @ a.inverse()).approx_equal(Pose.identity(), atol=1e-12)
    pts = rng.normal(size=(5, 3))
    assert np.allclose(a.transform_points(pts), (a.as_matrix() @ np.c_[pts, np.ones(5)].T).T[:, :3])
    assert Pose.from_matrix(a.as_matrix()).approx_equal(a, atol=1e-12)


def test_quaternion_order_is_xyzw() -> None:
    quarter_turn_z = Pose(np.zeros(3), [0.0, 0.0, np.sin(np.pi / 4), np.cos(np.pi / 4)])
    assert np.allclose(quarter_turn_z.transform_points(np.array([[1.0, 0.0, 0.0]])), [[0.0, 1.0, 0.0]])


def test_pose_refuses_bad_quaternions_and_nan() -> None:
    with pytest.raises(ValidationError, match="orientation.*norm"):
        Pose(np.zeros(3), [0.0, 0.0, 0.0, 2.0])
    with pytest.raises(ValidationError, match="position.*non-finite"):
        Pose([np.nan, 0.0, 0.0], [0.0, 0.0, 0.0, 1.0])
    with pytest.raises(ValidationError, match="orientation.*shape"):
        Pose(np.zeros(3), [0.0, 0.0, 1.0])


def test_slerp_midpoint_and_ends() -> None:
    a = Pose(np.zeros(3), [0, 0, 0, 1])
    b = Pose(np.array([2.0, 0, 0]), Rotation.from_euler("z", 90, degrees=True).as_quat())
    mid = interpolate_pose(a, b, 0.5)
    assert np.allclose(mid.position, [1.0, 0, 0])
    assert np.isclose(mid.rotation.magnitude(), np.pi / 4)
    assert interpolate_pose(a, b, 0.0).approx_equal(a) and interpolate_pose(a, b, 1.0).approx_equal(b)


def test_look_at_gives_rep103_optical_frame() -> None:
    cam = look_at(np.array([0.0, -1.0, 0.0]), np.zeros(3))
    r = cam.rotation.as_matrix()
    assert np.allclose(r[:, 2], [0, 1, 0])  # optical z points at the target
    assert np.allclose(r[:, 1], [0, 0, -1])  # optical y points down (world z up)
    assert np.allclose(r[:, 0], [1, 0, 0])  # x right


def test_image_frame_checks_encoding_dtype_and_shape() -> None:
    ImageFrame(1, "cam", "rgb8", np.zeros((4, 5, 3), np.uint8))
    assert ImageFrame(1, "cam", "32FC1", np.zeros((4, 5, 1), np.float32)).data.shape == (4, 5)
    with pytest.raises(ValidationError, match="encoding.*'yuv422'"):
        ImageFrame(1, "cam", "yuv422", np.zeros((4, 5, 3), np.uint8))
    with pytest.raises(ValidationError, match="needs dtype"):
        ImageFrame(1, "cam", "rgb8", np.zeros((4, 5, 3), np.float32))
    with pytest.raises(ValidationError, match="needs shape"):
        ImageFrame(1, "cam", "rgb8", np.zeros((4, 5), np.uint8))
    with pytest.raises(ValidationError, match="stamp.*integer nanoseconds"):
        ImageFrame(1.5, "cam", "mono8", np.zeros((4, 5), np.uint8))  # type: ignore[arg-type]
    with pytest.raises(ValidationError, match="frame_id"):
        ImageFrame(1, "", "mono8", np.zeros((4, 5), np.uint8))


def test_pressure_and_cloud_ranges() -> None:
    PressureMap(0, "gelsight_skin", np.zeros((24, 32)))
    with pytest.raises(ValidationError, match=r"PressureMap.values.*\[0.0, 1.0\]"):
        PressureMap(0, "gelsight_skin", np.full((24, 32), 1.5))
    with pytest.raises(ValidationError, match="3 values for 2 points"):
        TactileCloud(0, "object", np.zeros((2, 3)), np.zeros(3))
    with pytest.raises(ValidationError, match="non-finite"):
        TactileCloud(0, "object", np.array([[np.inf, 0, 0]]), np.zeros(1))


def test_voxel_grid_centres_follow_the_grid_convention() -> None:
    grid = VoxelGrid.unit_cube(np.zeros((4, 2, 5)))
    xs, ys, zs = grid.axis_centres()
    assert np.allclose(xs, -1 + (np.arange(4) + 0.5) * 2 / 4)
    assert np.allclose(zs, -1 + (np.arange(5) + 0.5) * 2 / 5)
    values = np.arange(40, dtype=np.float32).reshape(4, 2, 5)
    grid = VoxelGrid.unit_cube(values)
    assert np.array_equal(grid.sample_nearest(grid.centres()), values.ravel())
    assert grid.sample_nearest(np.array([[3.0, 0, 0]]), outside=-1.0)[0] == -1.0
    with pytest.raises(ValidationError, match="bounds_max"):
        VoxelGrid(values, np.ones(3), np.ones(3))


def test_planned_path_stamps_monotonic() -> None:
    PlannedPath(np.zeros((3, 3)), np.array([0, 1, 1]))
    with pytest.raises(ValidationError, match="not monotonic at waypoint 2"):
        PlannedPath(np.zeros((3, 3)), np.array([0, 2, 1]))
    assert PlannedPath.from_points(np.array([[0, 0, 0], [3, 4, 0.0]])).length() == pytest.approx(5.0)


def test_camera_intrinsics_and_pose_sample() -> None:
    cam = CameraIntrinsics.from_fov(640, 480, 615.0)
    assert (cam.cx, cam.cy) == (320.0, 240.0)
    assert cam.scaled(128, 128).fx == pytest.approx(615.0 * 128 / 640)
    with pytest.raises(ValidationError, match="focal"):
        CameraIntrinsics(0, "cam", 640, 480, np.diag([0.0, 1.0, 1.0]))
    with pytest.raises(ValidationError, match="PoseSample.pose"):
        PoseSample(0, "world", "gelsight", "not a pose")  # type: ignore[arg-type]


def test_field_file_round_trip_and_refusals(tmp_path) -> None:
    grid = VoxelGrid(np.random.default_rng(1).random((3, 4, 5)), [-1, -2, -3], [1, 2, 3], "object", 42)
    path = save_field(tmp_path / "f.npz", grid, {"kind": "plant"})
    back, meta = load_field(path)
    assert np.array_equal(back.values, grid.values) and np.array_equal(back.bounds_max, grid.bounds_max)
    assert meta["kind"] == "plant" and back.stamp == 42
    np.savez(tmp_path / "other.npz", x=np.zeros(3))
    with pytest.raises(ValidationError, match="not a tactile field file"):
        load_field(tmp_path / "other.npz")
    with pytest.raises(FileNotFoundError):
        load_field(tmp_path / "missing.npz")
