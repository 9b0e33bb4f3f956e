# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""PoseSample <-> geometry_msgs/PoseStamped, geometry_msgs/TransformStamped and tf2_msgs/TFMessage.

Why these rules: ROS pose messages have no "tracking valid" flag, so an invalid sample cannot be
published honestly; converting one is refused (the mocap relay drops them) and every sample read
from a message is valid. PoseStamped has no child frame either: the reader takes it as an argument
(hosts pass the tracked body's name, :data:`DEFAULT_CHILD_FRAME` otherwise).
"""

from __future__ import annotations

from collections.abc import Iterable
from typing import Any

import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.types import PoseSample, ValidationError
from tactile_field_ros_msg_adapters.convert._backend import make
from tactile_field_ros_msg_adapters.convert.stamps import header_msg, read_header

__all__ = [
    "DEFAULT_CHILD_FRAME",
    "POSE_STAMPED_TYPE",
    "TF_MESSAGE_TYPE",
    "TRANSFORM_STAMPED_TYPE",
    "pose_from_msg",
    "pose_msg",
    "pose_stamped_from_msg",
    "pose_stamped_to_msg",
    "tf_message_from_msg",
    "tf_message_to_msg",
    "transform_stamped_from_msg",
    "transform_stamped_to_msg",
]

POSE_STAMPED_TYPE = "geometry_msgs/msg/PoseStamped"
TRANSFORM_STAMPED_TYPE = "geometry_msgs/msg/TransformStamped"
TF_MESSAGE_TYPE = "tf2_msgs/msg/TFMessage"
#: child_frame_id given to samples read from a PoseStamped when the caller names none.
DEFAULT_CHILD_FRAME = "body"


def _quaternion(q: np.ndarray) -> Any:
    return make("geometry_msgs/msg/Quaternion", x=float(q[0]), y=float(q[1]), z=float(q[2]), w=float(q[3]))


def pose_msg(pose: Pose) -> Any:
    """geometry_msgs/Pose of a core Pose."""
    p = pose.position
    return make(
        "geometry_msgs/msg/Pose",
        position=make("geometry_msgs/msg/Point", x=float(p[0]), y=float(p[1]), z=float(p[2])),
        orientation=_quaternion(pose.orientation),
    )


def pose_from_msg(msg: Any, field: str = "pose") -> Pose:
    """Core Pose of a geometry_msgs/Pose (orientation must be a unit quaternion, x y z w)."""
    p, q = msg.position, msg.orientation
    try:
        return Pose(np.array([p.x, p.y, p.z], dtype=np.float64), np.array([q.x, q.y, q.z, q.w], dtype=np.float64))
    except ValidationError as exc:
        raise ValidationError(f"{field}: {exc}") from exc


def _transform_from_msg(msg: Any, field: str) -> Pose:
    t, q = msg.translation, msg.rotation
    try:
        return Pose(np.array([t.x, t.y, t.z], dtype=np.float64), np.array([q.x, q.y, q.z, q.w], dtype=np.float64))
    except ValidationError as exc:
        raise ValidationError(f"{field}: {exc}") from exc


def _require_valid(sample: PoseSample, typename: str) -> None:
    if not isinstance(sample, PoseSample):
        raise TypeError(f"sample: expected a PoseSample, got {type(sample).__name__}")
    if not sample.tracking_valid:
        raise ValidationError(
            f"PoseSample.tracking_valid: False at stamp {sample.stamp}; {typename} has no validity flag, "
            "so invalid samples are dropped, not published"
        )


def pose_stamped_to_msg(sample: PoseSample) -> Any:
    """PoseStamped (header.frame_id = sample.frame_id); the child frame is not carried."""
    _require_valid(sample, POSE_STAMPED_TYPE)
    return make(POSE_STAMPED_TYPE, header=header_msg(sample.stamp, sample.frame_id), pose=pose_msg(sample.pose))


def pose_stamped_from_msg(msg: Any, child_frame_id: str = DEFAULT_CHILD_FRAME) -> PoseSample:
    """PoseSample of a PoseStamped; ``child_frame_id`` names the tracked body (not in the message)."""
    stamp, frame_id = read_header(msg.header, "PoseStamped.header")
    return PoseSample(stamp, frame_id, child_frame_id, pose_from_msg(msg.pose, "PoseStamped.pose"))


def transform_stamped_to_msg(sample: PoseSample) -> Any:
    """TransformStamped frame_id -> child_frame_id (the sample's pose maps child into parent)."""
    _require_valid(sample, TRANSFORM_STAMPED_TYPE)
    p = sample.pose.position
    transform = make(
        "geometry_msgs/msg/Transform",
        translation=make("geometry_msgs/msg/Vector3", x=float(p[0]), y=float(p[1]), z=float(p[2])),
        rotation=_quaternion(sample.pose.orientation),
    )
    return make(
        TRANSFORM_STAMPED_TYPE,
        header=header_msg(sample.stamp, sample.frame_id),
        child_frame_id=sample.child_frame_id,
        transform=transform,
    )


def transform_stamped_from_msg(msg: Any) -> PoseSample:
    """PoseSample of a TransformStamped."""
    stamp, frame_id = read_header(msg.header, "TransformStamped.header")
    pose = _transform_from_msg(msg.transform, "TransformStamped.transform")
    return PoseSample(stamp, frame_id, str(msg.child_frame_id), pose)


def tf_message_to_msg(samples: PoseSample | Iterable[PoseSample]) -> Any:
    """tf2_msgs/TFMessage holding one transform per sample (a single sample is accepted too)."""
    items = [samples] if isinstance(samples, PoseSample) else list(samples)
    return make(TF_MESSAGE_TYPE, transforms=[transform_stamped_to_msg(s) for s in items])


def tf_message_from_msg(msg: Any) -> list[PoseSample]:
    """One PoseSample per transform of a tf2_msgs/TFMessage, in message order."""
    out = []
    for i, t in enumerate(msg.transforms):
        try:
            out.append(transform_stamped_from_msg(t))
        except ValidationError as exc:
            raise ValidationError(f"TFMessage.transforms[{i}]: {exc}") from exc
    return out
