# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Camera poses around an object: the capture orbits (about 70 views) and evaluation spheres (120 views).

Poses are optical frames (REP-103) built with :func:`tactile_field_ros.geometry.look_at`, aimed at
the centre of the object's bounding box, at a distance where the whole object fits in the image.
"""

from __future__ import annotations

import numpy as np

from tactile_field_ros.geometry import Pose, look_at
from tactile_field_ros.synth.objects.base import SynthObject
from tactile_field_ros.types import CameraIntrinsics


def viewing_distance(radius: float, intr: CameraIntrinsics, margin: float = 1.25) -> float:
    """Distance at which a sphere of ``radius`` fits the narrower field of view, times ``margin``."""
    half_fov = min(np.arctan(intr.width / (2.0 * intr.fx)), np.arctan(intr.height / (2.0 * intr.fy)))
    return margin * radius / np.sin(half_fov)


def object_centre_world(obj: SynthObject, object_in_world: Pose) -> np.ndarray:
    """Centre of the object's bounding box in the world frame."""
    lo, hi = obj.bbox
    return object_in_world.transform_points(((lo + hi) / 2.0)[None])[0]


def orbit_views(centre: np.ndarray, distance: float, count: int, elevations_deg: tuple[float, ...] = (10, 30, 50, 70),
                phase: float = 0.0) -> list[Pose]:
    """``count`` views on rings of the given elevations, most views on the lower rings, sorted ring by ring.

    Consecutive views are neighbours, so a camera carried along the list moves smoothly (as a
    person walking around the object would).
    """
    if count <= 0:
        raise ValueError(f"count: must be positive, got {count}")
    weights = np.cos(np.radians(elevations_deg))
    per_ring = np.maximum(1, np.floor(count * weights / weights.sum())).astype(int)
    per_ring[0] += count - per_ring.sum()
    poses: list[Pose] = []
    for ring, (elev, n) in enumerate(zip(elevations_deg, per_ring)):
        el = np.radians(elev)
        for k in range(n):
            az = phase + 2 * np.pi * k / n + ring * 0.37
            eye = centre + distance * np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
            poses.append(look_at(eye, centre))
    return poses


def sphere_views(centre: np.ndarray, distance: float, count: int, min_elevation_deg: float = 5.0) -> list[Pose]:
    """``count`` views spread evenly (Fibonacci lattice) over the sphere cap above ``min_elevation_deg``."""
    if count <= 0:
        raise ValueError(f"count: must be positive, got {count}")
    z_lo = np.sin(np.radians(min_elevation_deg))
    golden = np.pi * (3.0 - np.sqrt(5.0))
    poses = []
    for k in range(count):
        z = z_lo + (1.0 - z_lo) * (k + 0.5) / count * 0.98
        r = np.sqrt(1.0 - z * z)
        az = golden * k
        eye = centre + distance * np.array([r * np.cos(az), r * np.sin(az), z])
        poses.append(look_at(eye, centre))
    return poses


def capture_views(obj: SynthObject, object_in_world: Pose, intr: CameraIntrinsics, count: int = 70) -> list[Pose]:
    """The paper's capture protocol: ~70 views on orbits around the object."""
    centre = object_centre_world(obj, object_in_world)
    return orbit_views(centre, viewing_distance(obj.bounding_radius, intr), count)


def evaluation_views(obj: SynthObject, object_in_world: Pose, intr: CameraIntrinsics, count: int = 120) -> list[Pose]:
    """The paper's evaluation protocol: 120 views spread over a sphere around the object."""
    centre = object_centre_world(obj, object_in_world)
    return sphere_views(centre, viewing_distance(obj.bounding_radius, intr), count)
