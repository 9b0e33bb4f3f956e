# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Reading GelSight frames (and pressure truth) out of MCAP recordings for the sensor subcommands.

A helper module (leading underscore: not a subcommand). It is the only place where the GelSight
commands touch recordings, so the core estimators stay free of message types.
"""

from __future__ import annotations

import os

import numpy as np

from tactile_field_ros.types import ImageFrame, PressureMap, ValidationError
from tactile_field_ros.validation import json_object


def recording_metadata(path: str | os.PathLike[str], key: str) -> dict | None:
    """The JSON object stored under ``key`` in the recording's ``tactile_field_ros`` metadata (None if absent)."""
    from tactile_field_ros_msg_adapters.recording import open_recording
    from tactile_field_ros_msg_adapters.recording.writer import OBJECT_METADATA_NAME

    text = open_recording(path).metadata().get(OBJECT_METADATA_NAME, {}).get(key)
    if text is None:
        return None
    return json_object(text, f"{path}: metadata {key!r}")


def read_frames(path: str | os.PathLike[str], image_topic: str,
                truth_topic: str | None = None) -> tuple[list[int], np.ndarray, dict[int, np.ndarray]]:
    """Stamps and (N, H, W, 3) RGB frames on ``image_topic``, plus truth maps by stamp on ``truth_topic``."""
    from tactile_field_ros_msg_adapters.recording import open_recording
    from tactile_field_ros_msg_adapters.recording.topic_names import root_qualified
    from tactile_field_ros_msg_adapters.registry import decode

    topics = [image_topic] + ([truth_topic] if truth_topic else [])
    stamps: list[int] = []
    frames: list[np.ndarray] = []
    truth: dict[int, np.ndarray] = {}
    for topic, typename, _log_ns, data in open_recording(path).messages(topics=topics):
        if root_qualified(topic) == root_qualified(image_topic):  # '/a/b' and 'a/b' name one topic
            img = decode(data, typename, ImageFrame)
            if img.encoding not in ("rgb8", "bgr8"):
                raise ValidationError(f"{path}: {image_topic} has encoding {img.encoding!r}, expected rgb8 or bgr8")
            stamps.append(img.stamp)
            frames.append(img.data if img.encoding == "rgb8" else img.data[:, :, ::-1])
        else:
            pm = decode(data, typename, PressureMap)
            truth[pm.stamp] = pm.values
    if not frames:
        raise ValidationError(f"{path}: no messages on {image_topic}")
    return stamps, np.stack(frames), truth
