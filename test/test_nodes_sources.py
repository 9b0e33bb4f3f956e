# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Source nodes in the local host (camera: synthetic and folder), parameter refusals, rclpy-host descriptors."""

from __future__ import annotations

import cv2
import numpy as np
import pytest

from tactile_field_ros.types import CameraIntrinsics, ImageFrame, PoseSample, ValidationError
from tactile_field_ros_nodes.camera import CameraNode, CameraParams
from tactile_field_ros_nodes.gelsight import GelSightNode, GelSightParams
from tactile_field_ros_nodes.local_host import LocalHost
from tactile_field_ros_nodes.rclpy_host import QOS_SETTINGS, parameter_descriptors
from tactile_field_ros_nodes.tactile_fusion import FusionParams


class Collect:
    def __init__(self) -> None:
        self.items: list[tuple[str, object]] = []

    def wants(self, topic: str) -> bool:
        return True

    def write(self, topic: str, typename: str, stamp: int, payload: object) -> None:
        self.items.append((topic, payload))

    def close(self) -> None:
        pass


def run_camera(params: CameraParams, seconds: float) -> list[tuple[str, object]]:
    host = LocalHost([CameraNode(params)], strict_cdr=True)
    sink = Collect()
    host.add_sink(sink)
    with host:
        host.run(until_ns=int(seconds * 1e9))
    return sink.items


def test_synthetic_camera_renders_the_object_with_intrinsics_and_pose() -> None:
    items = run_camera(CameraParams(source="synthetic", synthetic_kind="light", width=96, height=72, rate_hz=10.0,
                                    max_frames=2), 0.5)
    images = [p for t, p in items if t == "/camera/color/image_raw"]
    infos = [p for t, p in items if t == "/camera/color/camera_info"]
    poses = [p for t, p in items if t == "/camera/pose_in_object"]
    assert len(images) == len(infos) == len(poses) == 2
    assert isinstance(images[0], ImageFrame) and images[0].data.shape == (72, 96, 3)
    assert isinstance(infos[0], CameraIntrinsics) and infos[0].fx == pytest.approx(615.0 * 96 / 640)
    assert isinstance(poses[0], PoseSample) and poses[0].child_frame_id == "camera_color_optical_frame"
    assert images[0].data.std() > 5  # an object in front of a background, not a flat frame
    # The optical axis points at the object (REP-103: z forward).
    z_axis = poses[0].pose.rotation.as_matrix()[:, 2]
    assert np.dot(z_axis, -poses[0].pose.position / np.linalg.norm(poses[0].pose.position)) > 0.9


def test_folder_camera_cycles_through_images(tmp_path) -> None:
    for i, colour in enumerate((10, 200)):
        cv2.imwrite(str(tmp_path / f"{i}.png"), np.full((30, 40, 3), colour, np.uint8))
    items = run_camera(CameraParams(source="folder", folder=str(tmp_path), width=40, height=30, rate_hz=10.0), 0.25)
    means = [float(p.data.mean()) for t, p in items if t == "/camera/color/image_raw"]
    assert means == [10.0, 200.0, 10.0]
    with pytest.raises(ValidationError, match="'folder'"):
        CameraNode(CameraParams(source="folder", folder=str(tmp_path / "missing"))).on_start()


def test_gelsight_without_calibration_names_the_parameter() -> None:
    with pytest.raises(ValidationError, match="'calibration_file'"):
        GelSightNode(GelSightParams(estimator="classical"))
    with pytest.raises(ValidationError, match="'weights_file'"):
        GelSightNode(GelSightParams(estimator="learned"))


def test_rclpy_host_declares_every_parameter_with_description_and_range() -> None:
    declared = {name: (default, meta) for name, default, meta in parameter_descriptors(FusionParams)}
    default, meta = declared["radius"]
    assert isinstance(default, float) and meta["description"] and meta["low"] < default < meta["high"]
    assert declared["skin_in_body"][0] == [0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]
    assert QOS_SETTINGS["sensor"]["reliability"] == "best_effort"
    assert QOS_SETTINGS["latched"]["durability"] == "transient_local"
