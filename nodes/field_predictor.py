# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""field_predictor: one RGB image -> the predicted tactile field on the normalized [-1, 1]^3 grid.

Runs the LRM-style network (paper §III-B) on ``camera/color/image_raw`` and publishes
``tactile/predicted_field`` latched, so planners that subscribe later still get the latest field.
When the camera's pose in the object frame is known (``camera/pose_in_object``, metres) and the
object's box is given, the field is expressed in the object's normalized frame, as the paper
evaluates it (view-aligned); otherwise in the network's canonical frame (frame ``tactile_field_view``).

The network expects the object on white, as its training renders (and OpenLRM's segmented inputs) show
it; a live camera sees it on a table. ``segmentation`` makes that input from the camera image with the
object's box, the camera pose and camera_info (``tactile_field_ros.sensors.segmentation``, no learned
weights): ``grabcut`` from colour with the box projected into the image as the prior, ``depth`` from an
aligned depth image (``camera/aligned_depth_to_color/image_raw``, 16UC1 mm or 32FC1 m, as
realsense2_camera publishes with ``align_depth.enable``), ``auto`` depth-seeded GrabCut when a depth image
in sync with the colour image has arrived, else GrabCut. An image that cannot be segmented (no pose or
camera_info yet, the box out of view, no object found) is dropped and counted, never predicted from.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass
from typing import Any

import numpy as np

from tactile_field_ros.fusion.pose_sync import PoseBuffer
from tactile_field_ros.sensors import segmentation as seg
from tactile_field_ros.types import CameraIntrinsics, ImageFrame, PoseSample, VoxelGrid
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.component import Component, In, Out, param
from tactile_field_ros_nodes.rclpy_host import run_component
from tactile_field_ros_nodes.share import model_weights_dir

#: The trained tiny checkpoint shipped with the package.
DEFAULT_CHECKPOINT = model_weights_dir() / "tiny_tactile"
VIEW_FRAME = "tactile_field_view"
SEGMENTATION_MODES = ("none", "grabcut", "depth", "auto")
DEPTH_ENCODINGS = ("16UC1", "32FC1")
#: Depth images kept to pair with colour images by stamp (aligned depth arrives at the colour rate).
DEPTH_BUFFER = 8
#: Camera poses kept to find the one at an image's stamp (two seconds of 120 Hz mocap).
POSE_BUFFER = 240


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
    segmentation: str = param("none", "make the white-background input from a scene image: none (already "
                              "segmented), grabcut (colour, projected object box as prior), depth (aligned depth "
                              "inside the box), auto (depth-seeded GrabCut with depth in sync, else grabcut); all "
                              "but none need object_bbox_min/max, camera_info and the camera pose",
                              choices=SEGMENTATION_MODES)
    segmentation_work_px: int = param(seg.DEFAULT_WORK_PX, "GrabCut works on the object's crop scaled to this "
                                      "many pixels on its longer side (bench/segmentation.py)", low=16, high=4096,
                                      live=True)
    segmentation_iterations: int = param(seg.DEFAULT_ITERATIONS, "GrabCut iterations", low=1, high=20, live=True)
    pose_max_gap_s: float = param(0.05, "largest spacing (s) of the two camera poses an image's pose is "
                                  "interpolated between (an exact stamp match always counts)", low=1e-6, high=10.0)
    depth_sync_s: float = param(0.05, "largest stamp difference (s) between a colour image and the depth image "
                                "segmented with it", low=0.0, high=10.0, live=True)


class FieldPredictorNode(Component):
    """See the module docstring."""

    name = "field_predictor"
    Params = PredictorParams
    image = In("camera/color/image_raw", ImageFrame, qos="sensor")
    camera_info = In("camera/color/camera_info", CameraIntrinsics, qos="sensor")
    camera_pose = In("camera/pose_in_object", PoseSample)
    depth = In("camera/aligned_depth_to_color/image_raw", ImageFrame, qos="sensor")
    field = Out("tactile/predicted_field", VoxelGrid, latched=True)

    def __init__(self, params: PredictorParams | None = None, *, model: Any = None, **kwargs: Any) -> None:
        super().__init__(params, **kwargs)
        p = self.params
        if bool(p.object_bbox_min) != bool(p.object_bbox_max) or (p.object_bbox_min and (
                len(p.object_bbox_min) != 3 or len(p.object_bbox_max) != 3)):
            raise ValidationError("parameters 'object_bbox_min'/'object_bbox_max': give both as x y z, or neither")
        if p.segmentation != "none" and not p.object_bbox_min:
            raise ValidationError(f"parameter 'segmentation': {p.segmentation!r} needs the object's box "
                                  "(object_bbox_min/object_bbox_max)")
        self.box = None
        if p.segmentation != "none":
            try:
                self.box = seg.ObjectBox(np.asarray(p.object_bbox_min, float), np.asarray(p.object_bbox_max, float))
            except ValidationError as exc:
                raise ValidationError(f"parameters 'object_bbox_min'/'object_bbox_max': {exc}") from None
        self.transform = None
        if p.object_bbox_min:
            from tactile_field_ros.fusion import unit_cube_transform

            self.transform = unit_cube_transform(np.asarray(p.object_bbox_min, float),
                                                 np.asarray(p.object_bbox_max, float))
        self.model = model if model is not None else self._load()
        self._intrinsics: CameraIntrinsics | None = None
        self._poses = PoseBuffer(max_gap_ns=int(round(p.pose_max_gap_s * 1e9)), max_length=POSE_BUFFER)
        self._waiting: ImageFrame | None = None  # an image stamped after the newest pose, until its pose comes
        self._depths: deque[ImageFrame] = deque(maxlen=DEPTH_BUFFER)
        self.images = 0
        self.predictions = 0
        self.segmented = 0
        self.replaced = 0  # images that waited for a pose and were replaced by a newer one
        self.dropped_images = 0  # images that could not be predicted from (bad encoding, not segmentable)
        self.last_field: VoxelGrid | None = None
        self.last_mask: np.ndarray | None = None

    def _load(self) -> Any:
        from tactile_field_ros.model.checkpoint import load_checkpoint

        stem = self.params.checkpoint or str(DEFAULT_CHECKPOINT)
        model, _ = load_checkpoint(stem, device=self.params.device)
        return model.eval()

    def on_camera_info(self, info: CameraIntrinsics) -> None:
        """Keep the latest intrinsics."""
        self._intrinsics = info

    def on_camera_pose(self, sample: PoseSample) -> None:
        """Buffer the camera pose in the object frame; predict the image that waited for it."""
        self._poses.insert(sample)
        waiting = self._waiting
        if waiting is not None and self._poses.newest_stamp() >= waiting.stamp:
            self._waiting = None
            self._predict_and_publish(waiting)

    def on_depth(self, frame: ImageFrame) -> None:
        """Keep recent aligned depth images (only segmentation uses them)."""
        if frame.encoding not in DEPTH_ENCODINGS:
            raise ValidationError(f"depth image encoding {frame.encoding!r}: expected one of {DEPTH_ENCODINGS}")
        self._depths.append(frame)

    def on_image(self, frame: ImageFrame) -> None:
        """Predict the field of every Nth image, with the camera pose at its stamp.

        Images and poses come on separate topics in either order (tf2's message filters wait the same
        way): when the image needs a pose (segmentation, or the view-aligned output while poses arrive)
        and none is buffered up to its stamp yet, it waits for one; a newer image replaces a waiting one.
        """
        self.images += 1
        if (self.images - 1) % self.params.every_n_images:
            return
        needs_pose = self.box is not None or (self.transform is not None and len(self._poses) > 0)
        newest = self._poses.newest_stamp()
        if needs_pose and (newest is None or newest < frame.stamp):
            if self._waiting is not None:
                self.replaced += 1
            self._waiting = frame
            return
        self._predict_and_publish(frame)

    def _predict_and_publish(self, frame: ImageFrame) -> None:
        """Predict and publish; an image that cannot be used is dropped here, counted and logged in one line.

        Counted here rather than by the host because an image that waited is handled in the pose handler,
        and the pose it came with was good.
        """
        try:
            grid = self.predict(frame)
        except ValidationError as exc:
            self.dropped_images += 1
            self.log.warning("field_predictor: dropped image at %d ns: %s", frame.stamp, exc)
            return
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
        if self.box is not None:
            rgb = self.segment(frame.stamp, np.ascontiguousarray(rgb))
        size = int(self.model.config.image_size)
        small = cv2.resize(np.ascontiguousarray(rgb), (size, size), interpolation=cv2.INTER_AREA)
        camera, frame_id = None, VIEW_FRAME
        pose = self._poses.at(frame.stamp) if len(self._poses) else None
        if self.transform is not None and pose is not None and self._intrinsics is not None:
            c2w = pose.as_matrix()
            c2w[:3, 3] = self.transform.to_unit(c2w[:3, 3][None])[0]
            k = self._intrinsics.scaled(size, size).k
            camera, frame_id = SourceCamera(c2w, k, size, size), self.params.object_frame
        values = predict_field(self.model, small, camera, (self.params.grid_size,) * 3)
        return VoxelGrid.unit_cube(values, frame_id, frame.stamp)

    def synced_depth(self, stamp: int) -> ImageFrame | None:
        """The buffered depth image nearest in time to ``stamp``, if within ``depth_sync_s``."""
        if not self._depths:
            return None
        best = min(self._depths, key=lambda d: abs(d.stamp - stamp))
        return best if abs(best.stamp - stamp) <= self.params.depth_sync_s * 1e9 else None

    def segment(self, stamp: int, rgb: np.ndarray) -> np.ndarray:
        """The image with everything but the object white; refuses (ValidationError) what it cannot segment."""
        p = self.params
        pose = self._poses.at(stamp) if len(self._poses) else None
        if pose is None or self._intrinsics is None:
            raise ValidationError(f"segmentation {p.segmentation!r}: needs camera_info and the camera pose "
                                  f"(camera/pose_in_object) at the image's stamp; "
                                  f"{'no camera_info yet' if self._intrinsics is None else 'no pose there'}")
        h, w = rgb.shape[:2]
        info = self._intrinsics
        k = info.k if (info.width, info.height) == (w, h) else info.scaled(w, h).k
        c2o = pose.as_matrix()
        depth = self.synced_depth(stamp) if p.segmentation in ("depth", "auto") else None
        if p.segmentation == "depth" and depth is None:
            raise ValidationError(f"segmentation 'depth': no depth image within {p.depth_sync_s} s of the image")
        if depth is not None and depth.data.shape != (h, w):
            raise ValidationError(f"depth image of {depth.data.shape[1]}x{depth.data.shape[0]} is not aligned to "
                                  f"the {w}x{h} colour image")
        cut = {"work_px": p.segmentation_work_px, "iterations": p.segmentation_iterations}
        if p.segmentation == "depth":
            mask = seg.depth_mask(depth.data, self.box, c2o, k)
        elif depth is not None:
            mask = seg.depth_grabcut_mask(rgb, depth.data, self.box, c2o, k, **cut)
        else:
            mask = seg.grabcut_mask(rgb, self.box, c2o, k, **cut)
        if mask is None:
            raise ValidationError("segmentation: the object's box is not in front of the camera or out of view")
        if not mask.any():
            raise ValidationError("segmentation: no object pixel found in the object's box")
        self.segmented += 1
        self.last_mask = mask
        return seg.whiten(rgb, mask)


def main() -> int:
    """``ros2 run tactile_field_ros field_predictor``."""
    return run_component(FieldPredictorNode)
