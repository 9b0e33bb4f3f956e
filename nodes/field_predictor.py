# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""field_predictor: one RGB image -> the predicted tactile field on the normalized [-1, 1]^3 grid.

Runs the LRM-style network (paper §III-B) on ``camera/color/image_raw`` and publishes
``tactile/predicted_field`` latched, so planners that subscribe later still get the latest field.
When the camera's pose in the object frame is known (``camera/pose_in_object``, metres) and the
object's box is given, the field is expressed in the object's normalized frame, as the paper
evaluates it (view-aligned); otherwise in the network's canonical frame (frame ``tactile_field_view``).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from nodes.component import Component, In, Out, param
from nodes.rclpy_host import run_component
from nodes.share import model_weights_dir
from tactile_field_ros.types import CameraIntrinsics, ImageFrame, PoseSample, VoxelGrid
from tactile_field_ros.validation import ValidationError

#: The trained tiny checkpoint shipped with the package.
DEFAULT_CHECKPOINT = model_weights_dir() / "tiny_tactile"
VIEW_FRAME = "tactile_field_view"


@dataclass(frozen=True)
class PredictorParams:
    """Parameters of the field predictor."""

    checkpoint: str = param("", "model checkpoint stem (<stem>.safetensors + <stem>.json); empty: the shipped one")
    device: str = param("cpu", "torch device: cpu, cuda or cuda:N")
    grid_size: int = param(100, "voxels per axis of the predicted field", low=4, high=512, live=True)
    every_n_images: int = param(1, "predict on every Nth image (prediction takes about a second on CPU)",
                                low=1, high=10**6, live=True)
    object_bbox_min: list[float] = param([], "object box min x y z (m) for view-aligned output; empty: network frame")
    object_bbox_max: list[float] = param([], "object box max x y z (m)")
    object_frame: str = param("object", "frame of the view-aligned field", live=True)


class FieldPredictorNode(Component):
    """See the module docstring."""

    name = "field_predictor"
    Params = PredictorParams
    image = In("camera/color/image_raw", ImageFrame, qos="sensor")
    camera_info = In("camera/color/camera_info", CameraIntrinsics, qos="sensor")
    camera_pose = In("camera/pose_in_object", PoseSample)
    field = Out("tactile/predicted_field", VoxelGrid, latched=True)

    def __init__(self, params: PredictorParams | None = None, *, model: Any = None, **kwargs: Any) -> None:
        super().__init__(params, **kwargs)
        p = self.params
        if bool(p.object_bbox_min) != bool(p.object_bbox_max) or (p.object_bbox_min and (
                len(p.object_bbox_min) != 3 or len(p.object_bbox_max) != 3)):
            raise ValidationError("parameters 'object_bbox_min'/'object_bbox_max': give both as x y z, or neither")
        self.transform = None
        if p.object_bbox_min:
            from tactile_field_ros.fusion import unit_cube_transform

            self.transform = unit_cube_transform(np.asarray(p.object_bbox_min, float),
                                                 np.asarray(p.object_bbox_max, float))
        self.model = model if model is not None else self._load()
        self._intrinsics: CameraIntrinsics | None = None
        self._pose: PoseSample | None = None
        self.images = 0
        self.predictions = 0
        self.last_field: VoxelGrid | None = None

    def _load(self) -> Any:
        from tactile_field_ros.model.checkpoint import load_checkpoint

        stem = self.params.checkpoint or str(DEFAULT_CHECKPOINT)
        model, _ = load_checkpoint(stem, device=self.params.device)
        return model.eval()

    def on_camera_info(self, info: CameraIntrinsics) -> None:
        """Keep the latest intrinsics."""
        self._intrinsics = info

    def on_camera_pose(self, sample: PoseSample) -> None:
        """Keep the latest camera pose in the object frame."""
        self._pose = sample

    def on_image(self, frame: ImageFrame) -> None:
        """Predict the field of every Nth image."""
        self.images += 1
        if (self.images - 1) % self.params.every_n_images:
            return
        grid = self.predict(frame)
        self.predictions += 1
        self.last_field = grid
        self.field.publish(grid)

    def predict(self, frame: ImageFrame) -> VoxelGrid:
        """The field of one image (resized to the model's input size)."""
        import cv2

        from tactile_field_ros.model.predict import SourceCamera, predict_field

        if frame.encoding not in ("rgb8", "bgr8"):
            raise ValidationError(f"image encoding {frame.encoding!r}: the predictor needs rgb8 or bgr8")
        rgb = frame.data if frame.encoding == "rgb8" else frame.data[:, :, ::-1]
        size = int(self.model.config.image_size)
        small = cv2.resize(np.ascontiguousarray(rgb), (size, size), interpolation=cv2.INTER_AREA)
        camera, frame_id = None, VIEW_FRAME
        if self.transform is not None and self._pose is not None and self._intrinsics is not None:
            c2w = self._pose.pose.as_matrix()
            c2w[:3, 3] = self.transform.to_unit(c2w[:3, 3][None])[0]
            k = self._intrinsics.scaled(size, size).k
            camera, frame_id = SourceCamera(c2w, k, size, size), self.params.object_frame
        values = predict_field(self.model, small, camera, (self.params.grid_size,) * 3)
        return VoxelGrid.unit_cube(values, frame_id, frame.stamp)


def main() -> int:
    """``ros2 run tactile_field_ros field_predictor``."""
    return run_component(FieldPredictorNode)
