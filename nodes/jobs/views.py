# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Posed camera views from a capture recording: images with their camera pose in the object frame.

Camera and object are both tracked by mocap; each image takes the two poses interpolated at its
stamp (tf2-style, with the recording's mocap clock offset), so c2w = inv(world<-object) @
world<-camera. With a field's unit-cube transform the pose is expressed in the field's normalized
frame (uniform scale: rotation unchanged, position mapped), which is what the network is trained on.
"""

from __future__ import annotations

import os
from dataclasses import dataclass

import numpy as np

from tactile_field_ros.fusion import PoseBuffer, PoseBufferParams, UnitCubeTransform
from tactile_field_ros.types import CameraIntrinsics, ImageFrame, PoseSample
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_msg_adapters.recording.topic_names import root_qualified

IMAGE_TOPIC = "camera/color/image_raw"
INFO_TOPIC = "camera/color/camera_info"
CAMERA_POSE_TOPIC = "mocap/camera/pose"
OBJECT_POSE_TOPIC = "mocap/object/pose"


@dataclass
class PosedViews:
    """V images (V, H, W, 3) uint8 with OpenCV camera-to-object poses (V, 4, 4) and intrinsics (V, 3, 3)."""

    images: np.ndarray
    c2w: np.ndarray
    intrinsics: np.ndarray
    stamps: np.ndarray
    skipped: int


def posed_views(recording: str | os.PathLike[str], *, clock_offset_ns: int = 0,
                transform: UnitCubeTransform | None = None, max_gap_ns: int = 50_000_000) -> PosedViews:
    """Every image of the recording whose camera and object poses can be trusted at its stamp."""
    rec = open_recording(recording)
    buf = PoseBufferParams(max_gap_ns=max_gap_ns, clock_offset_ns=clock_offset_ns, max_length=10**7)
    cam, obj = PoseBuffer(buf), PoseBuffer(buf)
    frames: list[ImageFrame] = []
    infos: dict[int, CameraIntrinsics] = {}
    for topic, typename, _, data in rec.messages(topics=[IMAGE_TOPIC, INFO_TOPIC, CAMERA_POSE_TOPIC,
                                                          OBJECT_POSE_TOPIC]):
        topic = root_qualified(topic)[1:]  # '/a/b' (rosbag2, ours now) and 'a/b' (older) alike
        if topic == IMAGE_TOPIC:
            frames.append(registry.decode(data, typename, ImageFrame))
        elif topic == INFO_TOPIC:
            info = registry.decode(data, typename, CameraIntrinsics)
            infos[info.stamp] = info
        else:
            sample = registry.decode(data, typename, PoseSample)
            (cam if topic == CAMERA_POSE_TOPIC else obj).insert(sample)
    if not frames:
        raise ValidationError(f"{recording}: no images on {IMAGE_TOPIC}")
    images, poses, ks, stamps, skipped = [], [], [], [], 0
    for frame in frames:
        world_cam, world_obj = cam.at(frame.stamp), obj.at(frame.stamp)
        info = infos.get(frame.stamp) or (next(iter(infos.values())) if infos else None)
        if world_cam is None or world_obj is None or info is None:
            skipped += 1
            continue
        c2w = (world_obj.inverse() @ world_cam).as_matrix()
        if transform is not None:
            c2w[:3, 3] = transform.to_unit(c2w[:3, 3][None])[0]
        rgb = frame.data if frame.encoding == "rgb8" else frame.data[:, :, ::-1]
        images.append(np.ascontiguousarray(rgb))
        poses.append(c2w)
        ks.append(info.k)
        stamps.append(frame.stamp)
    if not images:
        raise ValidationError(f"{recording}: no image has trusted camera and object poses ({skipped} skipped)")
    return PosedViews(np.stack(images), np.stack(poses), np.stack(ks), np.asarray(stamps, np.int64), skipped)
