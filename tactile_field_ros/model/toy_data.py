# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A tiny analytic scene for tests and smoke runs of the network code (not the synthetic world of synth/).

Each object is a coloured ball (radius and colour per object) with a pressed cap: S = eps inside the ball,
a higher pressure in the cap on one side. Views are exact ray-ball renderings (Lambert shading on white)
from cameras on a sphere looking at the origin. Everything is closed-form, so tests can check geometry and
conventions against it.
"""

from __future__ import annotations

import numpy as np

from tactile_field_ros.model.dataset import ObjectSample
from tactile_field_ros.model.voxel_sampling import grid_points

# The smallest network of tiny's layer types (16x16 input, 4^2 tokens, 8^2 planes): what tests and smoke runs
# on this toy scene build, fast enough to train a few steps in a unit test.
MICRO_MODEL = {"preset": "tiny", "image_size": 16, "encoder_dim": 32, "encoder_layers": 1, "encoder_heads": 2,
               "camera_dim": 32, "transformer_dim": 32, "transformer_layers": 1, "transformer_heads": 2,
               "triplane_low_res": 4, "triplane_dim": 8, "decoder_hidden": 16, "samples_per_ray": 8}


def look_at_c2w(eye: np.ndarray, target: np.ndarray | None = None, up: np.ndarray | None = None) -> np.ndarray:
    """OpenCV camera-to-world pose (x right, y down, z forward) at ``eye`` looking at ``target`` (origin), z up."""
    target = np.zeros(3) if target is None else target
    up = np.array([0.0, 0.0, 1.0]) if up is None else up
    z = np.asarray(target, float) - np.asarray(eye, float)
    z /= np.linalg.norm(z)
    x = np.cross(z, up)
    if np.linalg.norm(x) < 1e-8:
        x = np.cross(z, np.array([0.0, 1.0, 0.0]))
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    c2w = np.eye(4)
    c2w[:3, 0], c2w[:3, 1], c2w[:3, 2], c2w[:3, 3] = x, y, z, eye
    return c2w


def render_ball(c2w: np.ndarray, k: np.ndarray, size: int, radius: float, color: np.ndarray) -> np.ndarray:
    """(3, size, size) uint8 image of a Lambert-shaded ball at the origin on white."""
    v, u = np.meshgrid(np.arange(size) + 0.5, np.arange(size) + 0.5, indexing="ij")
    d_cam = np.stack([(u - k[0, 2]) / k[0, 0], (v - k[1, 2]) / k[1, 1], np.ones_like(u)], -1)
    d = d_cam @ c2w[:3, :3].T
    d /= np.linalg.norm(d, axis=-1, keepdims=True)
    o = c2w[:3, 3]
    b = d @ o
    disc = b ** 2 - (o @ o - radius ** 2)
    hit = disc > 0
    t = -b - np.sqrt(np.where(hit, disc, 0.0))
    p = o + d * t[..., None]
    n = p / radius
    light = np.array([0.3, -0.5, 0.8]) / np.linalg.norm([0.3, -0.5, 0.8])
    shade = 0.35 + 0.65 * np.clip(n @ light, 0, 1)
    img = np.where(hit[..., None], shade[..., None] * color, 1.0)
    return (np.clip(img, 0, 1) * 255 + 0.5).astype(np.uint8).transpose(2, 0, 1)


def ball_field(shape: tuple[int, int, int], radius: float, cap_dir: np.ndarray, eps: float = 0.01,
               pressure: float = 0.6) -> np.ndarray:
    """S on the grid: eps inside the ball, ``pressure`` in the cap within 0.45 radius of the cap point."""
    pts = grid_points(shape)
    inside = np.linalg.norm(pts, axis=-1) <= radius
    cap = np.linalg.norm(pts - radius * 0.8 * cap_dir, axis=-1) <= 0.45 * radius
    field = np.where(inside, np.where(cap, pressure, eps), 0.0)
    return field.reshape(shape).astype(np.float32)


def toy_object_samples(n_objects: int, views: int = 6, image_size: int = 32, grid: tuple[int, int, int] = (16, 16, 16),
                       seed: int = 0, test_fraction: float = 0.25) -> list[ObjectSample]:
    """``n_objects`` balls with random radius/colour/cap, ``views`` random views each; the last ones are 'test'."""
    rng = np.random.default_rng(seed)
    f = 0.9 * image_size
    k = np.array([[f, 0, image_size / 2], [0, f, image_size / 2], [0, 0, 1]])
    n_test = int(round(n_objects * test_fraction))
    out = []
    for i in range(n_objects):
        radius = float(rng.uniform(0.45, 0.85))
        color = rng.uniform(0.2, 0.9, 3)
        cap = rng.normal(size=3)
        cap /= np.linalg.norm(cap)
        c2ws, imgs = [], []
        for _ in range(views):
            az, el = rng.uniform(0, 2 * np.pi), rng.uniform(-0.4, 0.9)
            eye = 2.2 * np.array([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), np.sin(el)])
            c2w = look_at_c2w(eye)
            c2ws.append(c2w)
            imgs.append(render_ball(c2w, k, image_size, radius, color))
        out.append(ObjectSample(object_id=f"ball_{i:03d}", kind="heavy", split="test" if i >= n_objects - n_test
                                else "train", images=np.stack(imgs), c2w=np.stack(c2ws),
                                intrinsics=np.repeat(k[None], views, 0), field=ball_field(grid, radius, cap),
                                metadata={"radius": radius}))
    return out
