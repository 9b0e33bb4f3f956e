# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Train the learned GelSight pressure estimator (small FEATS-style U-Net) and save it with its config.

Pairs of tactile image and true 24x32 pressure come from simulated press campaigns on procedural
objects, or from recordings that carry ``gelsight/image_raw`` and ``gelsight/pressure_truth`` (a
rig with a reference sensor, or a synthetic capture). The weights and the JSON config beside them are
written whole or not at all.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Sequence
from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.sensors.sim_data import PressurePairs, simulated_pairs
from tactile_field_ros_nodes.jobs.gelsight_frames import read_frames
from tactile_field_ros_nodes.jobs.outputs import atomic_output, check_output_file

IMAGE_TOPIC = "gelsight/image_raw"
TRUTH_TOPIC = "gelsight/pressure_truth"


def recorded_pairs(recording: str | Path) -> PressurePairs:
    """The (image, truth) pairs of one recording: frames whose stamp has a truth message."""
    stamps, frames, truth = read_frames(recording, IMAGE_TOPIC, TRUTH_TOPIC)
    keep = [i for i, s in enumerate(stamps) if s in truth]
    if not keep:
        raise ValueError(f"{recording}: no frame has a pressure truth message with the same stamp")
    return PressurePairs(frames[keep], np.stack([truth[stamps[i]] for i in keep]), [str(recording)] * len(keep))


def training_pairs(objects: int, frames_per_object: int, seed: int, recordings: Sequence[str | Path] = (),
                   progress: Callable[[int], object] | None = None) -> PressurePairs:
    """Simulated pairs of ``objects`` procedural objects (seeds from ``seed``) plus those of ``recordings``."""
    parts = []
    if objects:
        parts.append(simulated_pairs(objects, frames_per_object, seed, progress=progress))
    parts += [recorded_pairs(rec) for rec in recordings]
    if not parts:
        raise ValueError("no training pairs: give simulated objects or recordings")
    return PressurePairs.concat(parts)


def train_pressure_estimator(pairs: PressurePairs, out: str | Path, settings: Any, *, command: str = "",
                             progress: Callable[[int, float], object] | None = None) -> list[float]:
    """Train on ``pairs`` with ``settings`` (``sensors.learned.TrainSettings``), save to ``out``; the losses."""
    from tactile_field_ros.sensors.learned import config_path, save_model, train_unet

    out = Path(out)
    check_output_file(out)
    check_output_file(config_path(out))
    if out.suffix != ".safetensors":  # save_model's rule, checked before the training rather than after
        raise ValueError(f"--out {out}: use the .safetensors suffix")
    model, cfg, losses = train_unet(pairs.images, pairs.truth, settings, progress=progress)
    cfg.training["command"] = command
    cfg.training["objects"] = sorted(set(pairs.source))
    with atomic_output(out) as partial, atomic_output(config_path(out)) as partial_config:
        save_model(model, cfg, partial)
        os.replace(config_path(partial), partial_config)
    return losses


__all__ = ["IMAGE_TOPIC", "TRUTH_TOPIC", "recorded_pairs", "train_pressure_estimator", "training_pairs"]
