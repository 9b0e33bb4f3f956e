# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The press campaign: where the GelSight is pressed, and how each press unfolds frame by frame.

Press points are found by casting rays at the object from directions spread over the upper sphere,
keeping visible surface points whose outward normal has a clear approach path. Each press approaches
along the normal, presses and releases at 25 Hz. The operator's press is force-controlled: the
commanded force rises to :data:`~tactile_field_ros.synth.tactile.PRESS_FORCE_N` and back, the gel
never goes deeper than :data:`~tactile_field_ros.synth.tactile.MAX_PRESS_DEPTH_M` past first
contact, and a free-standing object only resists up to its friction cap: beyond it the object slides
(horizontally, along the press direction) and the force stays at the cap.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.sensors.gelsight_mini import cell_area_m2
from tactile_field_ros.synth.gelsight_sim import (
    FINE_COLS,
    FINE_ROWS,
    HeightMap,
    height_map,
    plane_for_force,
    pressure_at,
)
from tactile_field_ros.synth.objects.base import SynthObject
from tactile_field_ros.synth.sdf import rotation_align
from tactile_field_ros.synth.tactile import MAX_PRESS_DEPTH_M, PRESS_FORCE_N


@dataclass(frozen=True)
class PressConfig:
    """Timing and force profile of one press."""

    frames_approach: int = 3
    frames_contact: int = 16
    frames_release: int = 3
    standoff_m: float = 0.004  # approach starts this far before first contact
    press_force_n: float = PRESS_FORCE_N
    max_depth_m: float = MAX_PRESS_DEPTH_M
    slide_max_m: float = 0.0015  # how far a light object slides in a press that exceeds its cap
    min_slide_horizontal: float = 0.3  # presses more vertical than this tip the object instead (no slide)

    @property
    def frames_per_press(self) -> int:
        """Frames recorded per press (approach + contact + release)."""
        return self.frames_approach + self.frames_contact + self.frames_release


@dataclass(frozen=True)
class PressPlan:
    """One press, in the object frame, with its per-frame gel-plane positions and object slides.

    ``sensor_ref`` is the gelsight_skin pose (in the object frame) with the gel plane through the
    chosen surface point; frame k has the sensor moved ``planes[k]`` along its own +z. ``slides[k]``
    is how far the object has slid (world frame, along ``slide_dir_world``) since the press began.
    """

    point: np.ndarray
    normal: np.ndarray
    part: int
    sensor_ref: Pose
    hmap: HeightMap
    planes: np.ndarray
    slides: np.ndarray
    slide_dir_world: np.ndarray
    forces: np.ndarray

    def sensor_in_object(self, k: int) -> Pose:
        """gelsight_skin pose in the object frame at frame ``k``."""
        shift = Pose(np.array([0.0, 0.0, self.planes[k]]), np.array([0.0, 0.0, 0.0, 1.0]))
        return self.sensor_ref @ shift

    def fine_pressure(self, k: int) -> np.ndarray:
        """Fine-grid pressure (Pa) at frame ``k``."""
        return pressure_at(self.hmap, float(self.planes[k]))


def sample_press_points(obj: SynthObject, count: int, rng: np.random.Generator, clearance: float = 0.03,
                        min_height: float = 0.004) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``count`` visible surface points with outward normals and part indices, spread over the object.

    Directions come from the sphere down to slightly below the horizon (the table hides the rest);
    a point is kept if its normal faces the approach, leaves ``clearance`` metres free along it, and
    it is not so low that the sensor would hit the table.
    """
    lo, hi = obj.bbox
    radius = obj.bounding_radius
    pts_out, nrm_out, part_out = [], [], []
    have = 0
    for _attempt in range(20):
        m = max(64, 3 * (count - have))
        z = rng.uniform(-0.1, 1.0, m)
        az = rng.uniform(0.0, 2 * np.pi, m)
        u = np.stack([np.sqrt(1 - z * z) * np.cos(az), np.sqrt(1 - z * z) * np.sin(az), z], axis=1)
        aim = lo + rng.uniform(size=(m, 3)) * (hi - lo)
        origins = aim + u * (2.5 * radius)
        hits = obj.raycast(origins, -u)
        ok = hits.hit
        pts = origins[ok] + hits.t[ok, None] * -u[ok]
        parts = hits.part[ok]
        normals = obj.normals(pts, parts)
        facing = np.einsum("ij,ij->i", normals, u[ok]) > 0.3
        high = (pts[:, 2] > min_height) | (normals[:, 2] > 0.7)
        keep = facing & high & (normals[:, 2] > -0.5)
        pts, normals, parts = pts[keep], normals[keep], parts[keep]
        if pts.shape[0]:
            free = ~obj.raycast(pts + normals * 1e-3, normals, t_max=clearance).hit
            pts, normals, parts = pts[free], normals[free], parts[free]
        pts_out.append(pts)
        nrm_out.append(normals)
        part_out.append(parts)
        have += pts.shape[0]
        if have >= count:
            break
    pts = np.concatenate(pts_out)[:count]
    if pts.shape[0] < count:
        raise RuntimeError(f"sample_press_points: found only {pts.shape[0]} of {count} reachable points on {obj.name}")
    return pts, np.concatenate(nrm_out)[:count], np.concatenate(part_out)[:count]


def _force_profile(n: int, peak: float) -> np.ndarray:
    """Commanded force over the contact frames: a smooth rise and fall peaking at ``peak``."""
    return peak * np.sin(np.pi * (np.arange(n) + 1.0) / (n + 1.0)) ** 2


def plan_press(obj: SynthObject, point: np.ndarray, normal: np.ndarray, part: int, roll: float,
               object_in_world: Pose, cfg: PressConfig) -> PressPlan | None:
    """Simulate one press at a surface point; None when the sensor would never touch anything."""
    rot = rotation_align(-normal, roll)
    sensor_ref = Pose.from_matrix(np.block([[rot, point[:, None]], [np.zeros((1, 3)), np.ones((1, 1))]]))
    hmap = height_map(obj, sensor_ref)
    a0 = hmap.first_contact
    if not np.isfinite(a0):
        return None
    deepest = a0 + cfg.max_depth_m
    cap = obj.force_cap_n
    commanded = _force_profile(cfg.frames_contact, cfg.press_force_n)
    applied = np.minimum(commanded, cap)
    contact_planes = np.array([plane_for_force(hmap, float(f), deepest) for f in applied])
    forces = np.array([float(pressure_at(hmap, p).sum()) for p in contact_planes])
    press_dir_world = object_in_world.rotation.apply(rot[:, 2])
    horizontal = np.array([press_dir_world[0], press_dir_world[1], 0.0])
    slides = np.zeros(cfg.frames_contact)
    slide_dir = np.zeros(3)
    if np.isfinite(cap) and cap < cfg.press_force_n and np.linalg.norm(horizontal) >= cfg.min_slide_horizontal:
        slide_dir = horizontal / np.linalg.norm(horizontal)
        excess = np.clip((commanded - cap) / (cfg.press_force_n - cap), 0.0, 1.0)
        slides = np.maximum.accumulate(excess * cfg.slide_max_m)
    approach = a0 - cfg.standoff_m * (1.0 - np.arange(cfg.frames_approach) / max(cfg.frames_approach, 1))
    release = a0 - cfg.standoff_m * (np.arange(1, cfg.frames_release + 1) / max(cfg.frames_release, 1))
    planes = np.concatenate([approach, contact_planes, release])
    all_slides = np.concatenate([np.zeros(cfg.frames_approach), slides, np.full(cfg.frames_release, slides[-1])])
    cell = cell_area_m2(FINE_ROWS, FINE_COLS)
    all_forces = np.concatenate([np.zeros(cfg.frames_approach), forces * cell, np.zeros(cfg.frames_release)])
    return PressPlan(np.asarray(point, dtype=np.float64), np.asarray(normal, dtype=np.float64), int(part),
                     sensor_ref, hmap, planes, all_slides, slide_dir, all_forces)
