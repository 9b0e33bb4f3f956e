# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Pairs of (tactile image, true 24x32 pressure) from simulated press campaigns.

Training the learned estimator and scoring both estimators needs images with known pressure; on
the bench that is what the synthetic world provides. The pairs come from the public capture
stream (the same messages a recording of the session holds, joined by stamp), so nothing here
reaches into how the simulator makes them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from tactile_field_ros.synth.capture import TOPICS, CaptureConfig, capture_stream
from tactile_field_ros.synth.objects import make_objects


@dataclass(frozen=True)
class PressurePairs:
    """``images`` (N, 240, 320, 3) uint8 RGB, ``truth`` (N, 24, 32) float32 s in [0, 1], ``source`` per frame."""

    images: np.ndarray
    truth: np.ndarray
    source: list[str]

    def __len__(self) -> int:
        return int(self.images.shape[0])

    def subset(self, index: np.ndarray | Sequence[int]) -> PressurePairs:
        """The pairs at ``index``."""
        idx = np.asarray(index)
        return PressurePairs(self.images[idx], self.truth[idx], [self.source[i] for i in idx])

    @staticmethod
    def concat(parts: Sequence[PressurePairs]) -> PressurePairs:
        """All pairs of ``parts`` in order."""
        return PressurePairs(np.concatenate([p.images for p in parts]), np.concatenate([p.truth for p in parts]),
                             [s for p in parts for s in p.source])


def pairs_from_stream(stream, image_topic: str = TOPICS["gelsight_image"],
                      truth_topic: str = TOPICS["pressure_truth"], source: str = "") -> PressurePairs:
    """Join image and truth messages of a (topic, stamp, message) stream by stamp."""
    images: dict[int, np.ndarray] = {}
    truth: dict[int, np.ndarray] = {}
    for topic, _log_ns, msg in stream:
        if topic == image_topic:
            images[msg.stamp] = msg.data
        elif topic == truth_topic:
            truth[msg.stamp] = msg.values
    stamps = sorted(set(images) & set(truth))
    if not stamps:
        raise ValueError(f"pairs_from_stream({source}): no stamps with both {image_topic} and {truth_topic}")
    return PressurePairs(np.stack([images[s] for s in stamps]), np.stack([truth[s] for s in stamps]),
                         [source] * len(stamps))


def simulated_pairs(objects: int, frames_per_object: int, seed: int, kind: str = "all",
                    progress=None) -> PressurePairs:
    """Pairs from press campaigns on ``objects`` procedural objects with seeds ``seed, seed + 1, ...``.

    Objects and capture seeds never overlap between two calls whose seed ranges do not, which is how
    training and held-out sets are kept apart. ``progress`` (e.g. ``tqdm.update``) is called per object.
    """
    parts = []
    for i, obj in enumerate(make_objects(objects, kind, seed)):
        cfg = CaptureConfig(seed=seed + i, views=1, image_width=64, image_height=48, gelsight_frames=frames_per_object)
        stream = (item for item in capture_stream(obj, cfg) if item[0].startswith("gelsight/"))
        parts.append(pairs_from_stream(stream, source=obj.name))
        if progress is not None:
            progress(1)
    return PressurePairs.concat(parts)
