# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Posed RGB renders of an object from a pinhole camera (D435-like colour intrinsics by default).

Rays leave the camera's optical frame (REP-103: x right, y down, z forward) through pixel centres
at integer pixel coordinates (u, v) -- the OpenCV/ROS convention, so a point at camera coordinates
(x, y, z) lands at u = fx x / z + cx, v = fy y / z + cy. They are sphere-traced against the object's
parts; hits are shaded Lambertian + ambient with the part's textured albedo. Misses see a table
(the plane z = 0 of the world, where the object stands) or a backdrop. Depth (z in the optical
frame, metres, inf off the object) and the silhouette come for free.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.synth.objects.base import SynthObject
from tactile_field_ros.synth.sdf import rows_times, sdf_normals
from tactile_field_ros.synth.tactile import Material
from tactile_field_ros.types import CameraIntrinsics

#: D435 colour stream at 640x480 (typical factory calibration: fx ~ fy ~ 615 px, centred principal point).
D435_COLOR_640x480 = np.array([[615.0, 0.0, 320.0], [0.0, 615.0, 240.0], [0.0, 0.0, 1.0]])


def d435_intrinsics(width: int = 640, height: int = 480, stamp: int = 0,
                    frame_id: str = "camera_color_optical_frame") -> CameraIntrinsics:
    """D435-like colour intrinsics, rescaled to ``width`` x ``height`` (e.g. 128x128 for training).

    A non-4:3 size (128x128) is a crop-free rescale of each axis, as ``CameraIntrinsics.scaled`` does.
    """
    base = CameraIntrinsics(stamp, frame_id, 640, 480, D435_COLOR_640x480.copy())
    return base if (width, height) == (640, 480) else base.scaled(width, height)


@dataclass(frozen=True)
class RenderConfig:
    """Lighting, background and noise of the camera renders."""

    light_dir_world: tuple[float, float, float] = (0.4, -0.3, 0.85)
    ambient: float = 0.35
    diffuse: float = 0.75
    background: str = "table"  # "table" (textured table + backdrop) or "plain"
    noise_std: float = 2.0  # sensor noise, 8-bit units
    max_steps: int = 160


@dataclass(frozen=True)
class RenderResult:
    """An RGB image with its by-products: depth along the optical axis (inf = no object), mask, part ids."""

    rgb: np.ndarray
    depth: np.ndarray
    silhouette: np.ndarray
    part: np.ndarray


def pixel_rays(intr: CameraIntrinsics) -> np.ndarray:
    """Unit ray directions (H*W, 3) in the optical frame through every pixel centre, row-major."""
    v, u = np.meshgrid(np.arange(intr.height, dtype=np.float64), np.arange(intr.width, dtype=np.float64),
                       indexing="ij")
    d = np.stack([(u - intr.cx) / intr.fx, (v - intr.cy) / intr.fy, np.ones_like(u)], axis=-1).reshape(-1, 3)
    return d / np.linalg.norm(d, axis=1, keepdims=True)


def texture_value(mat: Material, points: np.ndarray) -> np.ndarray:
    """Procedural texture in [0, 1] at object-frame points (deterministic, no state)."""
    s = mat.texture_scale
    x, y, z = points[:, 0] / s, points[:, 1] / s, points[:, 2] / s
    if mat.texture == "solid":
        return np.full(points.shape[0], 0.5)
    if mat.texture == "stripes":
        return 0.5 + 0.5 * np.sin(2 * np.pi * z)
    if mat.texture == "checker":
        return ((np.floor(x) + np.floor(y) + np.floor(z)) % 2).astype(np.float64)
    if mat.texture == "grain":
        return 0.5 + 0.5 * np.sin(2 * np.pi * (x + 0.3 * np.sin(y * 0.7) + 0.2 * np.sin(z * 1.3)))
    # "noise": a few incommensurate sine products (a cheap, stateless value noise)
    n = np.sin(1.7 * x + 0.3 * y) * np.sin(1.3 * y - 0.7 * z + 1.1) * np.sin(2.1 * z + 0.5 * x + 2.3)
    n += 0.5 * np.sin(4.3 * x + 3.7 * z) * np.sin(3.9 * y + 0.4)
    return np.clip(0.5 + 0.45 * n, 0.0, 1.0)


def shade_parts(obj: SynthObject, points: np.ndarray, part: np.ndarray, light_obj: np.ndarray,
                ambient: float, diffuse: float) -> np.ndarray:
    """Lambertian + ambient colour (N, 3) in [0, 1] of surface points of the given parts (object frame)."""
    rgb = np.zeros((points.shape[0], 3))
    for index in np.unique(part):
        sel = np.flatnonzero(part == index)
        p = obj.parts[int(index)]
        normals = sdf_normals(p.node, points[sel])
        lam = np.abs(normals @ light_obj)  # thin leaves are lit from either side
        tex = texture_value(p.material, points[sel])
        albedo = np.asarray(p.material.albedo) * (1.0 - p.material.texture_amount + p.material.texture_amount * tex)[
            :, None]
        rgb[sel] = albedo * (ambient + diffuse * lam)[:, None]
    return rgb


def _background(eye_w: np.ndarray, dirs_w: np.ndarray, light_w: np.ndarray, cfg: RenderConfig) -> np.ndarray:
    """Colour of rays that miss the object: the table plane z = 0 below the horizon, a backdrop above."""
    sky = 0.78 + 0.12 * np.clip(dirs_w[:, 2], -1.0, 1.0)
    rgb = np.stack([sky * 0.93, sky * 0.95, sky], axis=1)
    if cfg.background == "plain" or dirs_w.shape[0] == 0 or eye_w[2] <= 0.0:
        return rgb
    on_table = np.flatnonzero(dirs_w[:, 2] < -1e-3)
    d = dirs_w[on_table]
    t = -eye_w[2] / d[:, 2]
    near = t < 20.0
    on_table, d, t = on_table[near], d[near], t[near]
    x = eye_w[0] + t * d[:, 0]
    y = eye_w[1] + t * d[:, 1]
    checker = (np.floor(x / 0.05) + np.floor(y / 0.05)) % 2
    shade = cfg.ambient + cfg.diffuse * max(light_w[2], 0.0)
    rgb[on_table] = np.array([0.62, 0.5, 0.38]) * ((0.85 + 0.15 * checker) * shade)[:, None]
    return rgb


def render_view(obj: SynthObject, intr: CameraIntrinsics, camera_in_world: Pose, object_in_world: Pose,
                cfg: RenderConfig | None = None, rng: np.random.Generator | None = None) -> RenderResult:
    """Render ``obj`` placed at ``object_in_world`` from a camera whose optical frame is ``camera_in_world``.

    ``rng`` adds sensor noise (``cfg.noise_std``); without it the image is noise-free.
    """
    cfg = cfg or RenderConfig()
    dirs_cam = pixel_rays(intr)
    cam_in_obj = object_in_world.inverse() @ camera_in_world
    r_co = cam_in_obj.rotation.as_matrix()
    dirs_obj = rows_times(dirs_cam, r_co.T)
    hits = obj.raycast(cam_in_obj.position, dirs_obj, max_steps=cfg.max_steps)
    hit = hits.hit
    light_w = np.asarray(cfg.light_dir_world, dtype=np.float64)
    light_w = light_w / np.linalg.norm(light_w)
    light_obj = object_in_world.rotation.inv().apply(light_w)
    rgb = np.empty((dirs_cam.shape[0], 3))
    if np.any(hit):
        pts = cam_in_obj.position + hits.t[hit, None] * dirs_obj[hit]
        rgb[hit] = shade_parts(obj, pts, hits.part[hit], light_obj, cfg.ambient, cfg.diffuse)
    miss = ~hit
    r_cw = camera_in_world.rotation.as_matrix()
    dirs_w = rows_times(dirs_cam[miss], r_cw.T)
    rgb[miss] = _background(camera_in_world.position, dirs_w, light_w, cfg)
    img = rgb.reshape(intr.height, intr.width, 3) * 255.0
    if rng is not None and cfg.noise_std > 0:
        img = img + rng.standard_normal(img.shape, dtype=np.float32) * np.float32(cfg.noise_std)
    image = np.clip(np.rint(img), 0, 255).astype(np.uint8)
    depth = np.where(hit, hits.t * dirs_cam[:, 2], np.inf).reshape(intr.height, intr.width)
    return RenderResult(image, depth, hit.reshape(intr.height, intr.width),
                        hits.part.reshape(intr.height, intr.width))
