# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""camera: colour images + camera_info from a UVC/RealSense device, an image folder, or the synthetic world.

Publishes ``camera/color/image_raw`` (rgb8, ``camera_color_optical_frame``) and
``camera/color/camera_info`` at ``rate_hz``, as realsense2_camera does under the ``camera``
namespace. ``source: synthetic`` renders a procedural object from views on an orbit around it and
also publishes the camera's pose in the object frame (``camera/pose_in_object``), which the field
predictor uses when no mocap is running.
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.types import CameraIntrinsics, ImageFrame, PoseSample
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.component import Component, Out, param
from tactile_field_ros_nodes.rclpy_host import run_component
from tactile_field_ros_nodes.video_device import open_video_device

OPTICAL_FRAME = "camera_color_optical_frame"
IMAGE_SUFFIXES = (".png", ".jpg", ".jpeg", ".bmp")


@dataclass(frozen=True)
class CameraParams:
    """Parameters of the camera node."""

    source: str = param("synthetic", "device (OpenCV/UVC), folder (images in name order) or synthetic",
                        choices=("device", "folder", "synthetic"))
    device_index: int = param(0, "OpenCV camera index (source: device)", low=0, high=64)
    folder: str = param("", "image folder (source: folder)")
    width: int = param(640, "image width in pixels", low=8, high=4096)
    height: int = param(480, "image height in pixels", low=8, high=4096)
    fx: float = param(615.0, "focal length x in pixels at 640x480 (D435 colour)", low=1.0, high=1e5)
    fy: float = param(615.0, "focal length y in pixels at 640x480", low=1.0, high=1e5)
    rate_hz: float = param(30.0, "publishing rate", low=0.01, high=240.0)
    frame_id: str = param(OPTICAL_FRAME, "optical frame of the images (REP-103: z forward, x right, y down)")
    synthetic_kind: str = param("plant", "synthetic object kind", choices=("plant", "light", "heavy"))
    synthetic_seed: int = param(0, "synthetic object seed", low=0, high=2**31 - 1)
    synthetic_views: int = param(120, "views on the orbit around the synthetic object", low=1, high=10000)
    max_frames: int = param(0, "stop publishing after this many frames (0: no limit)", low=0, high=10**9, live=True)
    synthetic_background: str = param("white", "synthetic: white (segmented, what the predictor expects, as "
                                       "OpenLRM removes backgrounds) or scene (table and backdrop)",
                                       choices=("white", "scene"), live=True)


class CameraNode(Component):
    """See the module docstring."""

    name = "camera"
    Params = CameraParams
    image = Out("camera/color/image_raw", ImageFrame, qos="sensor")
    info = Out("camera/color/camera_info", CameraIntrinsics, qos="sensor")
    pose = Out("camera/pose_in_object", PoseSample, qos="reliable")

    def __init__(self, params: CameraParams | None = None, **kwargs: Any) -> None:
        super().__init__(params, **kwargs)
        p = self.params
        k = np.array([[p.fx, 0.0, 320.0], [0.0, p.fy, 240.0], [0.0, 0.0, 1.0]])
        self.intrinsics = CameraIntrinsics(0, p.frame_id, 640, 480, k).scaled(p.width, p.height)
        self.frames = 0
        self._capture = None
        self._files: list[Path] = []
        self._world = None

    @property
    def timer_period_s(self) -> float:  # type: ignore[override]
        """One frame per tick."""
        return 1.0 / self.params.rate_hz

    def on_start(self) -> None:
        """Open the device, list the folder, or build the synthetic scene."""
        p = self.params
        if p.source == "device":
            self._capture = open_video_device(p.device_index)
            if not self._capture.isOpened():
                raise ValidationError(f"parameter 'device_index': cannot open camera {p.device_index}")
        elif p.source == "folder":
            folder = Path(p.folder)
            if not folder.is_dir():
                raise ValidationError(f"parameter 'folder': {folder} is not a directory")
            self._files = sorted(f for f in folder.iterdir() if f.suffix.lower() in IMAGE_SUFFIXES)
            if not self._files:
                raise ValidationError(f"parameter 'folder': no {IMAGE_SUFFIXES} images in {folder}")
        else:
            from tactile_field_ros.synth.camera_sweep import evaluation_views
            from tactile_field_ros.synth.objects import make_object

            obj = make_object(p.synthetic_kind, p.synthetic_seed)
            home = Pose.identity()
            self._world = (obj, home, evaluation_views(obj, home, self.intrinsics, p.synthetic_views))

    def next_rgb(self, now_ns: int) -> tuple[np.ndarray, Pose | None] | None:
        """The next frame as an RGB array (and its pose in the object frame when known)."""
        import cv2

        p = self.params
        if p.source == "device":
            ok, bgr = self._capture.read()
            return (cv2.cvtColor(cv2.resize(bgr, (p.width, p.height)), cv2.COLOR_BGR2RGB), None) if ok else None
        if p.source == "folder":
            path = self._files[self.frames % len(self._files)]
            bgr = cv2.imread(str(path), cv2.IMREAD_COLOR)
            if bgr is None:
                raise ValidationError(f"camera: cannot read image {path}")
            return cv2.cvtColor(cv2.resize(bgr, (p.width, p.height)), cv2.COLOR_BGR2RGB), None
        from tactile_field_ros.synth.render import render_view

        obj, home, views = self._world
        view = views[self.frames % len(views)]
        rng = np.random.default_rng([p.synthetic_seed, self.frames])
        res = render_view(obj, self.intrinsics, view, home, rng=rng)
        rgb = np.array(res.rgb, dtype=np.uint8, copy=True)
        if p.synthetic_background == "white":
            rgb[~res.silhouette.astype(bool)] = 255
        return rgb, view

    def on_timer(self, now_ns: int) -> None:
        """Publish one image, its camera_info and (synthetic) pose."""
        if self.params.max_frames and self.frames >= self.params.max_frames:
            return
        frame = self.next_rgb(now_ns)
        if frame is None:
            self.log.warning("camera: no frame from device %d", self.params.device_index)
            return
        rgb, pose = frame
        self.frames += 1
        self.image.publish(ImageFrame(now_ns, self.params.frame_id, "rgb8", np.ascontiguousarray(rgb)))
        c = self.intrinsics
        self.info.publish(CameraIntrinsics(now_ns, c.frame_id, c.width, c.height, c.k, c.distortion_model, c.d))
        if pose is not None:
            self.pose.publish(PoseSample(now_ns, "object", self.params.frame_id, pose))

    def on_shutdown(self) -> None:
        """Release the device."""
        if self._capture is not None:
            self._capture.release()


def main() -> int:
    """``ros2 run tactile_field_ros camera``."""
    return run_component(CameraNode)
