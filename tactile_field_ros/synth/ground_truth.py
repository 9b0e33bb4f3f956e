# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Ground truth of an object, for evaluation only: geometry density sigma(x) and the true tactile field.

Nothing in the pipeline may read these; they exist so that fusion, prediction and planning can be
scored against what the world really is. The true tactile response of a part is the mean normalized
pressure that the standard press of the capture (same force profile, depth limit and friction cap)
produces over its contact patch, measured by simulating a few such presses on the part; points
inside the object take the level of the part they are in, points outside are 0.
"""

from __future__ import annotations

import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.sensors.gelsight_mini import SENSING_HEIGHT_M, SENSING_WIDTH_M
from tactile_field_ros.synth.gelsight_sim import plane_for_force, pressure_at, skin_pressure
from tactile_field_ros.synth.objects.base import SynthObject
from tactile_field_ros.synth.press import PressConfig, PressPlan, plan_press, sample_press_points
from tactile_field_ros.synth.tactile import P_MAX, effective_stiffness
from tactile_field_ros.types import VoxelGrid

#: sigma ramps from 0 at the surface to 1 this deep inside (metres).
SIGMA_RAMP_M = 0.001


def sigma(obj: SynthObject, points: np.ndarray) -> np.ndarray:
    """Geometry density at (N, 3) object-frame points: > 0 exactly inside, ramping to 1 over 1 mm."""
    return np.clip(-obj.sdf(points) / SIGMA_RAMP_M, 0.0, 1.0)


def _flat_press_level(obj: SynthObject, part: int, cfg: PressConfig) -> float:
    """Level of a flat, full-pad press on a part: force-limited or depth-limited, whichever comes first."""
    area = SENSING_WIDTH_M * SENSING_HEIGHT_M
    k = float(effective_stiffness(obj.parts[part].material.stiffness))
    pressure = min(min(cfg.press_force_n, obj.force_cap_n) / area, k * cfg.max_depth_m)
    return float(min(pressure / P_MAX, 1.0))


def _measure_levels(obj: SynthObject, presses_per_part: int) -> tuple[float, ...]:
    cfg = PressConfig()
    rng = np.random.default_rng(np.random.SeedSequence([obj.seed, 0x67]))
    pts, normals, parts = sample_press_points(obj, max(64, presses_per_part * len(obj.parts) * 3), rng)
    levels = []
    for index in range(len(obj.parts)):
        values = []
        for i in np.flatnonzero(parts == index)[:presses_per_part]:
            plan = plan_press(obj, pts[i], normals[i], index, float(rng.uniform(0, 2 * np.pi)), Pose.identity(), cfg)
            if plan is None:
                continue
            peak = plan_force_peak(plan, obj, cfg)
            s = skin_pressure(peak)
            if np.any(s > 0):
                values.append(float(s[s > 0].mean()))
        levels.append(float(np.median(values)) if values else _flat_press_level(obj, index, cfg))
    return tuple(levels)


def plan_force_peak(plan: PressPlan, obj: SynthObject, cfg: PressConfig) -> np.ndarray:
    """Fine-grid pressure at the peak of a standard press (force up to the cap, depth-limited)."""
    force = min(cfg.press_force_n, obj.force_cap_n)
    plane = plane_for_force(plan.hmap, force, plan.hmap.first_contact + cfg.max_depth_m)
    return pressure_at(plan.hmap, plane)


def part_tactile_levels(obj: SynthObject, presses_per_part: int = 6) -> np.ndarray:
    """True tactile level in [0, 1] of every part (measured once, then kept in ``obj.extra``)."""
    key = f"tactile_levels_{presses_per_part}"
    if key not in obj.extra:
        obj.extra[key] = _measure_levels(obj, presses_per_part)
    return np.asarray(obj.extra[key])


def true_tactile_response(obj: SynthObject, points: np.ndarray) -> np.ndarray:
    """True tactile field at (N, 3) object-frame points: the containing part's level inside, 0 outside."""
    pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    dist = obj.part_distances(pts)
    inside = dist.min(axis=1) < 0.0
    levels = part_tactile_levels(obj)
    return np.where(inside, levels[dist.argmin(axis=1)], 0.0)


def true_field_grid(obj: SynthObject, shape: tuple[int, int, int] = (100, 100, 100), margin: float = 0.01,
                    chunk: int = 200_000) -> VoxelGrid:
    """The true tactile field sampled on a VoxelGrid over the object's bbox (+ ``margin`` metres), object frame.

    Metric bounds keep this free of any normalization convention; a caller wanting the paper's
    [-1, 1]^3 cube rescales the bounds it gets here.
    """
    lo, hi = obj.bbox
    empty = VoxelGrid(np.zeros(shape, dtype=np.float32), lo - margin, hi + margin, frame_id="object")
    centres = empty.centres()
    values = np.concatenate([true_tactile_response(obj, centres[i:i + chunk])
                             for i in range(0, centres.shape[0], chunk)])
    return VoxelGrid(values.reshape(shape).astype(np.float32), empty.bounds_min, empty.bounds_max, frame_id="object")
