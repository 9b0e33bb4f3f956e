# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Training ground truth without tactile images: the capture plan's true pressures through an estimator error model.

The full route (:func:`tactile_field_ros_nodes.jobs.fuse.fuse_recording`) renders every GelSight frame,
records it and runs the classical estimator on it; that is most of a capture's time and bytes. Here,
per press frame of the same :class:`CapturePlan`, the simulator's 24x32 true pressure goes through
the measured :class:`EstimatorErrorModel` (seeded per press), the gelsight node's own
:func:`contact_cloud` turns it into contact points, and the same tactile_fusion node
(:func:`fusion_node`: grid, normalization, density) joins them with the plan's simulated mocap
stream in the local host. The result is a field of the same kind as the full route's.
Evaluation ground truth stays on the full route.

:func:`measure_error_model` measures the model itself on held-out presses: the real estimator on
rendered images vs the simulator's truth of the same frames.
"""

from __future__ import annotations

import hashlib
import heapq
import itertools
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.fusion import GroundTruthField
from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.sensors.estimator_error import EstimatorErrorModel, fit_error_model, load_error_model, press_rng
from tactile_field_ros.synth.capture import (
    GELSIGHT_PERIOD_NS,
    CaptureConfig,
    CapturePlan,
    _mocap_events,
    _press_frames,
    plan_capture,
)
from tactile_field_ros.synth.gelsight_sim import skin_pressure
from tactile_field_ros.synth.objects.base import SynthObject
from tactile_field_ros.types import ImageFrame, PressureMap
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.gelsight import GelSightNode, GelSightParams, contact_cloud
from tactile_field_ros_nodes.jobs.fuse import fusion_node
from tactile_field_ros_nodes.local_host import HostStats, LocalHost
from tactile_field_ros_nodes.tactile_fusion import TactileFusionNode

#: Priority of GelSight frames among equal stamps, as in the capture's own stream (after camera, before mocap).
_GELSIGHT_PRIORITY = 2


def press_truth(plan: CapturePlan, press: int) -> np.ndarray:
    """The simulator's normalized 24x32 pressure of every frame of press ``press``, (frames, 24, 32) float32."""
    cfg = plan.config
    p = plan.presses[press]
    return np.stack([skin_pressure(p.fine_pressure(k), cfg.gelsight.p_max) for k in range(cfg.press.frames_per_press)])


@dataclass
class CheapTruthResult:
    """A field fused from modelled estimates, with the fusion node and what the host counted (cf. FuseResult)."""

    field: GroundTruthField
    fusion: TactileFusionNode
    stats: HostStats
    metadata: dict[str, Any]
    contact_frames: int


def _contact_events(plan: CapturePlan, model: EstimatorErrorModel, seed: int | None, threshold: float,
                    topic: str) -> Iterator[tuple[int, int, str, object]]:
    skin = mini.skin_grid_points().astype(np.float32)
    frame_id = GelSightParams().frame_id
    for index, start in enumerate(plan.press_starts):
        estimates = model.sample_press(press_truth(plan, index), None if seed is None else press_rng(seed, index))
        for k, values in enumerate(estimates):
            stamp = start + k * GELSIGHT_PERIOD_NS
            cloud = contact_cloud(PressureMap(stamp, frame_id, values), skin, threshold)
            if cloud is not None:
                yield stamp, _GELSIGHT_PRIORITY, topic, cloud


def cheap_truth_field(plan: CapturePlan, *, model: EstimatorErrorModel | None = None, seed: int | None = 0,
                      grid_size: int = 100, fusion_overrides: dict[str, Any] | None = None) -> CheapTruthResult:
    """The ground-truth field of ``plan`` from modelled estimates (no tactile image rendered); see the module doc.

    ``seed`` picks the estimator errors (press i draws from ``press_rng(seed, i)``): the same plan, model
    and seed give the same field. ``seed=None`` takes the model's conditional medians instead of draws.
    """
    if not isinstance(plan, CapturePlan):
        raise ValidationError(f"plan: expected a CapturePlan, got {type(plan).__name__}")
    if seed is not None and (isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0):
        raise ValidationError(f"seed: expected an integer >= 0 or None, got {seed!r}")
    model = model if model is not None else load_error_model()
    meta = plan.metadata()
    fusion = fusion_node(meta, grid_size=grid_size, fusion_overrides=fusion_overrides)
    threshold = GelSightParams().contact_threshold
    counter = itertools.count()
    contacts = _contact_events(plan, model, None if seed is None else int(seed), threshold, GelSightNode.contacts.topic)
    frames = {"n": 0}

    def counted(events: Iterable[tuple[int, int, str, object]]) -> Iterator[tuple[int, int, str, object]]:
        for event in events:
            frames["n"] += 1
            yield event

    streams = [((t, prio, next(counter), topic, msg) for t, prio, topic, msg in gen)
               for gen in (counted(contacts), _mocap_events(plan))]
    host = LocalHost([fusion])
    host.add_source((topic, t, msg) for t, _prio, _n, topic, msg in heapq.merge(*streams))
    try:
        stats = host.run()
    finally:
        host.close()
    if fusion.result is None:
        raise ValidationError(f"{plan.obj.name}: no contact frame could be fused "
                              f"(dropped: {dict(fusion.frames_dropped)})")
    return CheapTruthResult(fusion.result, fusion, stats, meta, frames["n"])


# -- measuring the error model --------------------------------------------------------------------


def press_pairs(plan: CapturePlan, estimator: Any) -> Iterator[tuple[np.ndarray, np.ndarray]]:
    """(truth, estimate) of every press of ``plan``: the capture's own rendered images through ``estimator``."""
    state = {"cfg": plan.config}
    for index, (start, press) in enumerate(zip(plan.press_starts, plan.presses)):
        frames = _press_frames(state, (index, press))
        truth = np.stack([t for _image, t in frames])
        est = np.stack([estimator.estimate(ImageFrame(start + k * GELSIGHT_PERIOD_NS, mini.SKIN_FRAME, "rgb8",
                                                      image)).values for k, (image, _t) in enumerate(frames)])
        yield truth, est


def file_sha256(path: str | Path) -> str:
    """Hex SHA-256 of a file (names the exact calibration a model was measured with)."""
    return hashlib.sha256(Path(path).read_bytes()).hexdigest()


def measure_error_model(objects: Iterable[SynthObject], calibration: str | Path, config: CaptureConfig,
                        seeds: Iterable[int], calibration_recipe: str = "") -> EstimatorErrorModel:
    """Measure the classical estimator's error model on the presses of ``objects`` (capture seed per object).

    The objects must not be the ones a validation compares fields on: the model would then be fitted
    to the errors it is judged by. ``calibration_recipe`` says how the calibration was made (recorded
    in the model's ``measured_on`` with the file's SHA-256).
    """
    from tactile_field_ros.sensors.classical import ClassicalPressureEstimator

    estimator = ClassicalPressureEstimator.from_file(str(calibration))
    names: list[dict[str, Any]] = []

    def pairs() -> Iterator[tuple[np.ndarray, np.ndarray]]:
        for obj, seed in zip(objects, seeds, strict=True):
            plan = plan_capture(obj, replace(config, seed=int(seed)))
            names.append({"name": obj.name, "kind": obj.kind, "seed": obj.seed, "capture_seed": int(seed),
                          "presses": len(plan.presses)})
            yield from press_pairs(plan, estimator)

    model = fit_error_model(pairs())
    measured_on = {"estimator": "classical", "calibration_sha256": file_sha256(calibration),
                   "calibration_recipe": calibration_recipe,
                   "objects": names, "gelsight_frames_per_object": config.gelsight_frames,
                   "frames_per_press": config.press.frames_per_press}
    return replace(model, measured_on=measured_on)


__all__ = ["CheapTruthResult", "cheap_truth_field", "file_sha256", "measure_error_model", "press_pairs",
           "press_truth"]
