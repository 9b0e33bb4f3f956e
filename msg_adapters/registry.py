# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Which ROS 2 message carries which core type, and generic to/from/encode/decode.

Why: hosts wire ports by (topic, core type); they should not know converter names. A port asks
``to_msg(obj)`` / ``from_msg(msg, typename, core_type)`` and the registry picks the converter.
Several core types share one ROS type (ImageFrame and PressureMap are both sensor_msgs/Image;
TactileCloud and VoxelGrid are both PointCloud2), so reading always names the core type.
A list of PoseSample is carried by tf2_msgs/TFMessage.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any

from tactile_field_ros.types import (
    CameraIntrinsics,
    ImageFrame,
    PlannedPath,
    PoseSample,
    PressureMap,
    SuperlevelSet,
    TactileCloud,
    VoxelGrid,
)
from tactile_field_ros_msg_adapters import typestore
from tactile_field_ros_msg_adapters.convert import camera_info, field, image, markers, path, pointcloud, pose

__all__ = ["Conversion", "conversion", "conversions", "decode", "default_typename", "encode", "from_msg", "to_msg",
           "typename_of"]


@dataclass(frozen=True)
class Conversion:
    """One core type <-> one ROS type pair. ``from_msg`` may take keyword options (e.g. child_frame_id).

    ``from_msg`` is None for a one-way pair: a view drawn for people (markers) that no message can be
    read back from.
    """

    core_type: type
    typename: str
    to_msg: Callable[[Any], Any]
    from_msg: Callable[..., Any] | None

    @property
    def readable(self) -> bool:
        """Whether messages of this pair can be read back into the core type."""
        return self.from_msg is not None


_CONVERSIONS: tuple[Conversion, ...] = (
    Conversion(ImageFrame, image.IMAGE_TYPE, image.image_to_msg, image.image_from_msg),
    Conversion(PressureMap, image.IMAGE_TYPE, image.pressure_to_msg, image.pressure_from_msg),
    Conversion(CameraIntrinsics, camera_info.CAMERA_INFO_TYPE, camera_info.camera_info_to_msg,
               camera_info.camera_info_from_msg),
    Conversion(PoseSample, pose.POSE_STAMPED_TYPE, pose.pose_stamped_to_msg, pose.pose_stamped_from_msg),
    Conversion(PoseSample, pose.TRANSFORM_STAMPED_TYPE, pose.transform_stamped_to_msg,
               pose.transform_stamped_from_msg),
    Conversion(PoseSample, pose.TF_MESSAGE_TYPE, pose.tf_message_to_msg, pose.tf_message_from_msg),
    Conversion(TactileCloud, pointcloud.POINTCLOUD2_TYPE, pointcloud.tactile_cloud_to_msg,
               pointcloud.tactile_cloud_from_msg),
    Conversion(VoxelGrid, field.FIELD_TYPE, field.field_to_msg, field.field_from_msg),
    Conversion(PlannedPath, path.PATH_TYPE, path.path_to_msg, path.path_from_msg),
    Conversion(SuperlevelSet, markers.MARKER_ARRAY_TYPE, lambda s: markers.superlevel_markers(s.grid, s.tau), None),
)

#: The ROS type each core type is published as unless a port says otherwise (first listed wins).
_DEFAULTS: dict[type, str] = {}
for _c in _CONVERSIONS:
    _DEFAULTS.setdefault(_c.core_type, _c.typename)


def conversions() -> tuple[Conversion, ...]:
    """Every registered pair (for docs, tests and hosts that list what they can carry)."""
    return _CONVERSIONS


def default_typename(core_type: type) -> str:
    """The ROS type a core type is published as by default."""
    try:
        return _DEFAULTS[core_type]
    except KeyError:
        raise TypeError(f"core_type: no ROS message is registered for {core_type.__name__}") from None


def conversion(core_type: type, typename: str) -> Conversion:
    """The registered pair for ``core_type`` and ``typename`` (legacy ``pkg/Type`` names accepted)."""
    name = typestore.normalize_typename(typename)
    for c in _CONVERSIONS:
        if c.core_type is core_type and c.typename == name:
            return c
    known = sorted(c.typename for c in _CONVERSIONS if c.core_type is core_type)
    raise TypeError(
        f"typename: {name} does not carry {getattr(core_type, '__name__', core_type)}; registered: {known or 'none'}"
    )


def _core_type_of(obj: Any) -> tuple[type, str | None]:
    """The core type of ``obj`` and the typename implied by its form (a list of poses -> TFMessage)."""
    if isinstance(obj, Sequence) and not isinstance(obj, str | bytes):
        kinds = {type(o) for o in obj}
        if kinds <= {PoseSample}:
            return PoseSample, pose.TF_MESSAGE_TYPE
        names = sorted(k.__name__ for k in kinds)
        raise TypeError(f"core_obj: only a list of PoseSample has a message (TFMessage), got a list of {names}")
    return type(obj), None


def typename_of(core_obj: Any) -> str:
    """The ROS type a core object is published as by default (a list of PoseSample -> TFMessage)."""
    core_type, implied = _core_type_of(core_obj)
    return implied or default_typename(core_type)


def to_msg(core_obj: Any, typename: str | None = None) -> Any:
    """The ROS message of a core object (``typename`` defaults to the core type's default)."""
    core_type, implied = _core_type_of(core_obj)
    name = typename or implied or default_typename(core_type)
    return conversion(core_type, name).to_msg(core_obj)


def _reader(core_type: type, typename: str) -> Conversion:
    conv = conversion(core_type, typename)
    if conv.from_msg is None:
        raise TypeError(f"{conv.typename} is drawn from {core_type.__name__} for viewers and cannot be read back")
    return conv


def from_msg(msg: Any, typename: str, core_type: type, **options: Any) -> Any:
    """The core object of ``msg`` read as ``typename``; options go to the converter (see Conversion)."""
    return _reader(core_type, typename).from_msg(msg, **options)


def encode(core_obj: Any, typename: str | None = None) -> bytes:
    """Little-endian CDR bytes (as rclpy publishes them) of a core object."""
    core_type, implied = _core_type_of(core_obj)
    name = typename or implied or default_typename(core_type)
    return typestore.serialize(conversion(core_type, name).to_msg(core_obj), typestore.normalize_typename(name))


def decode(data: bytes | bytearray | memoryview, typename: str, core_type: type, **options: Any) -> Any:
    """The core object of CDR bytes of ``typename`` (either endianness)."""
    conv = _reader(core_type, typename)
    return conv.from_msg(typestore.deserialize(data, conv.typename), **options)
