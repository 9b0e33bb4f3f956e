# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""CameraIntrinsics <-> sensor_msgs/CameraInfo.

Why R and P are derived: the core models one monocular pinhole camera, so the rectification R is
the identity and the projection P is [K | 0] (what camera_calibration writes for a mono camera).
Reading keeps K, D, the distortion model and the resolution; R, P, binning and ROI are not kept.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tactile_field_ros.types import CameraIntrinsics, ValidationError
from tactile_field_ros_msg_adapters.convert._backend import as_numpy, make
from tactile_field_ros_msg_adapters.convert.stamps import header_msg, read_header

__all__ = ["CAMERA_INFO_TYPE", "camera_info_from_msg", "camera_info_to_msg"]

CAMERA_INFO_TYPE = "sensor_msgs/msg/CameraInfo"


def camera_info_to_msg(cam: CameraIntrinsics) -> Any:
    """CameraInfo with K, D, the model and size from ``cam``; R = I and P = [K | 0]."""
    p = np.zeros((3, 4))
    p[:, :3] = cam.k
    return make(
        CAMERA_INFO_TYPE,
        header=header_msg(cam.stamp, cam.frame_id),
        height=cam.height,
        width=cam.width,
        distortion_model=cam.distortion_model,
        d=np.asarray(cam.d, dtype=np.float64),
        k=cam.k.reshape(-1),
        r=np.eye(3).reshape(-1),
        p=p.reshape(-1),
        binning_x=0,
        binning_y=0,
    )


def camera_info_from_msg(msg: Any) -> CameraIntrinsics:
    """CameraIntrinsics of a CameraInfo; an uncalibrated (all-zero K) message is refused."""
    stamp, frame_id = read_header(msg.header, "CameraInfo.header")
    k = as_numpy(msg.k, np.float64)
    if k.size != 9:
        raise ValidationError(f"CameraInfo.k: expected 9 values, got {k.size}")
    if not np.any(k):
        raise ValidationError("CameraInfo.k: all zero, the camera is uncalibrated")
    return CameraIntrinsics(
        stamp,
        frame_id,
        int(msg.width),
        int(msg.height),
        k.reshape(3, 3).copy(),
        str(msg.distortion_model),
        as_numpy(msg.d, np.float64).copy(),
    )
