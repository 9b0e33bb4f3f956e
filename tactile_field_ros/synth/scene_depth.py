# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A D435-like aligned depth image of a rendered scene: the object, the table it stands on, no backdrop.

``render_view`` gives depth on the object only; a depth camera also sees the table (the world plane
z = 0), and nothing it can range on the backdrop. Noise follows a stereo camera's: its standard deviation
grows with the square of the distance (``noise_per_m2``: about 1.5 mm at 0.6 m, a D435 at 848x480 and
close range), and readings are quantized to millimetres in a 16UC1 image (0: no reading), as
``realsense2_camera`` publishes ``aligned_depth_to_color/image_raw``.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.synth.objects.base import SynthObject
from tactile_field_ros.synth.render import RenderResult, pixel_rays, render_view
from tactile_field_ros.synth.sdf import rows_times
from tactile_field_ros.types import CameraIntrinsics

#: Depth noise standard deviation per squared metre of range (sigma = noise_per_m2 * z^2).
NOISE_PER_M2 = 0.004
#: Farthest reading (m); the D435's useful range ends near here.
MAX_RANGE_M = 6.0


def scene_depth_mm(render: RenderResult, intr: CameraIntrinsics, camera_in_world: Pose,
                   rng: np.random.Generator | None = None, noise_per_m2: float = NOISE_PER_M2) -> np.ndarray:
    """(H, W) uint16 millimetres along the optical axis: the object where it was hit, else the table plane."""
    dirs = pixel_rays(intr)
    dirs_w = rows_times(dirs, camera_in_world.rotation.as_matrix().T)
    eye_z = float(camera_in_world.position[2])
    with np.errstate(divide="ignore", invalid="ignore"):
        t = np.where(dirs_w[:, 2] < -1e-6, -eye_z / dirs_w[:, 2], np.inf) if eye_z > 0 else np.full(len(dirs), np.inf)
    table_z = (t * dirs[:, 2]).reshape(intr.height, intr.width)
    z = np.where(render.silhouette, render.depth, table_z)
    if rng is not None and noise_per_m2 > 0:
        z = z + rng.standard_normal(z.shape) * noise_per_m2 * np.where(np.isfinite(z), z, 0.0) ** 2
    z = np.where(np.isfinite(z) & (z > 0) & (z < MAX_RANGE_M), z, 0.0)
    return np.rint(z * 1000.0).astype(np.uint16)


@dataclass(frozen=True)
class SceneFrame:
    """One live-camera-like frame: colour on the scene, aligned depth, and the truth to score segmentations by."""

    rgb: np.ndarray  # (H, W, 3) uint8, table and backdrop behind the object
    depth_mm: np.ndarray  # (H, W) uint16, aligned to rgb
    silhouette: np.ndarray  # (H, W) bool, the renderer's own object mask
    camera_in_object: np.ndarray  # (4, 4) optical frame -> object frame, metres
    k: np.ndarray  # (3, 3) intrinsics of rgb and depth


def render_scene_frame(obj: SynthObject, intr: CameraIntrinsics, camera_in_world: Pose,
                       object_in_world: Pose | None = None, seed: int | Sequence[int] = 0) -> SceneFrame:
    """Render ``obj`` on its table with sensor noise on colour and depth, seeded."""
    object_in_world = object_in_world or Pose.identity()
    rng = np.random.default_rng(seed)
    res = render_view(obj, intr, camera_in_world, object_in_world, rng=rng)
    depth = scene_depth_mm(res, intr, camera_in_world, rng=rng)
    c2o = (object_in_world.inverse() @ camera_in_world).as_matrix()
    return SceneFrame(res.rgb, depth, res.silhouette.astype(bool), c2o, np.array(intr.k, dtype=np.float64))
