# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""gelsight: tactile images -> normalized pressure maps (paper eq. 3) and contact points.

With ``source: topic`` it estimates pressure for every image on ``gelsight/image_raw`` (from a
bag, or from another driver); with ``source: device`` it reads the GelSight Mini's UVC stream
itself (OpenCV), publishes the image and processes it. The estimator is the classical one
(calibration file, no weights) or the learned U-Net (a safetensors file).
"""

from __future__ import annotations

from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.types import ImageFrame, PressureMap, TactileCloud
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.component import Component, In, Out, param
from tactile_field_ros_nodes.rclpy_host import run_component
from tactile_field_ros_nodes.video_device import open_video_device


@dataclass(frozen=True)
class GelSightParams:
    """Parameters of the gelsight node."""

    source: str = param("topic", "topic: estimate images from gelsight/image_raw; device: read the UVC camera",
                        choices=("topic", "device"))
    device_index: int = param(0, "OpenCV index of the GelSight Mini's UVC camera (source: device)", low=0, high=64)
    estimator: str = param("classical", "pressure estimator", choices=("classical", "learned"))
    calibration_file: str = param("", "calibration of the classical estimator (tactile-field calibrate-gelsight)")
    weights_file: str = param("", "weights of the learned estimator (.safetensors with its .json config)")
    rezero_frames: int = param(0, "use the first N frames as the no-contact reference (0: the calibration's)",
                               low=0, high=1000)
    contact_threshold: float = param(0.0, "publish skin points with s above this as contact points", low=0.0,
                                     high=1.0, live=True)
    frame_id: str = param(mini.SKIN_FRAME, "frame of the pressure map and contact points", live=True)
    rate_hz: float = param(mini.FRAME_RATE_HZ, "frame rate when reading the device", low=0.1, high=200.0)


#: How each estimator's file is made, and how the replay launch sets it (for the start-up refusal).
ESTIMATOR_FILES = {
    "classical": ("calibration_file", "build one with `tactile-field calibrate-gelsight`; "
                                      "replay.launch.py takes calibration:=FILE"),
    "learned": ("weights_file", "train one with `tactile-field train-pressure`"),
}


def estimator_file(params: GelSightParams) -> str:
    """The configured estimator's file, refused in one line naming the parameter when unset or absent.

    Checked before loading so the node stops at start with the parameter to fix, not with a loader's
    traceback; a path is resolved against the node's working directory (the launch's).
    """
    name, remedy = ESTIMATOR_FILES[params.estimator]
    value = getattr(params, name)
    if not value:
        raise ValidationError(f"parameter '{name}': required by the {params.estimator} estimator ({remedy})")
    if not Path(value).is_file():
        raise ValidationError(f"parameter '{name}': file not found: {Path(value).resolve()} ({remedy})")
    return value


def make_estimator(params: GelSightParams) -> Any:
    """The configured estimator, or a clear error naming the missing file parameter."""
    path = estimator_file(params)
    if params.estimator == "classical":
        from tactile_field_ros.sensors.classical import ClassicalPressureEstimator

        return ClassicalPressureEstimator.from_file(path)
    from tactile_field_ros.sensors.learned import LearnedPressureEstimator

    return LearnedPressureEstimator.from_file(path)


def contact_cloud(pm: PressureMap, skin: np.ndarray, threshold: float) -> TactileCloud | None:
    """The skin points whose pressure exceeds ``threshold``, with their pressures (None: nothing touches).

    One function so that every route from pressure maps to a field (the node, the cheap ground
    truth of ``jobs.cheap_truth``) picks contact points the same way.
    """
    s = pm.values.reshape(-1)
    keep = s > threshold
    if not np.any(keep):
        return None
    return TactileCloud(pm.stamp, pm.frame_id, skin[keep], s[keep])


class GelSightNode(Component):
    """See the module docstring."""

    name = "gelsight"
    Params = GelSightParams
    image = In("gelsight/image_raw", ImageFrame, qos="sensor")
    image_out = Out("gelsight/image_raw", ImageFrame, qos="sensor")
    pressure = Out("gelsight/pressure", PressureMap, qos="sensor")
    contacts = Out("gelsight/contact_points", TactileCloud, qos="sensor")

    def __init__(self, params: GelSightParams | None = None, *, estimator: Any = None, **kwargs: Any) -> None:
        super().__init__(params, **kwargs)
        self.estimator = estimator if estimator is not None else make_estimator(self.params)
        self.skin = mini.skin_grid_points().astype(np.float32)
        self._zero_frames: list[np.ndarray] = []
        self._capture = None
        self.frames = 0

    @property
    def timer_period_s(self) -> float | None:  # type: ignore[override]
        """Poll the camera only when reading the device."""
        return 1.0 / self.params.rate_hz if self.params.source == "device" else None

    def on_start(self) -> None:
        """Open the UVC device when reading it directly."""
        if self.params.source == "device":
            self._capture = open_video_device(self.params.device_index)
            if not self._capture.isOpened():
                raise ValidationError(f"parameter 'device_index': cannot open camera {self.params.device_index}")

    def on_timer(self, now_ns: int) -> None:
        """Grab one device frame, publish it and its pressure."""
        import cv2

        ok, bgr = self._capture.read()
        if not ok:
            self.log.warning("gelsight: no frame from device %d", self.params.device_index)
            return
        rgb = cv2.cvtColor(cv2.resize(bgr, (mini.IMAGE_WIDTH, mini.IMAGE_HEIGHT)), cv2.COLOR_BGR2RGB)
        frame = ImageFrame(now_ns, self.params.frame_id, "rgb8", rgb)
        self.image_out.publish(frame)
        self.process(frame)

    def on_image(self, frame: ImageFrame) -> None:
        """Estimate the pressure of an image from the topic."""
        if self.params.source == "topic":
            self.process(frame)

    def process(self, frame: ImageFrame) -> None:
        """Pressure map and contact points of one tactile image."""
        if len(self._zero_frames) < self.params.rezero_frames:
            self._zero_frames.append(np.asarray(frame.data))
            if len(self._zero_frames) == self.params.rezero_frames:
                self.estimator.rezero(self._zero_frames)
            return
        pm = self.estimator.estimate(frame)
        pm = PressureMap(frame.stamp, self.params.frame_id, pm.values)
        self.frames += 1
        self.pressure.publish(pm)
        cloud = contact_cloud(pm, self.skin, self.params.contact_threshold)
        if cloud is not None:
            self.contacts.publish(cloud)

    def on_shutdown(self) -> None:
        """Release the device."""
        if self._capture is not None:
            self._capture.release()


def main() -> int:
    """``ros2 run tactile_field_ros gelsight``."""
    return run_component(GelSightNode)
