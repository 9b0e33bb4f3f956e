# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Small geometric helpers shared by the object designs (leaves, frames, jittered parameters)."""

from __future__ import annotations

import numpy as np

from tactile_field_ros.synth.sdf import Leaf, Node, Placed


def unit(v: np.ndarray) -> np.ndarray:
    """``v`` scaled to unit length."""
    v = np.asarray(v, dtype=np.float64)
    return v / np.linalg.norm(v)


def frame_from_axes(x_axis: np.ndarray, z_hint: np.ndarray) -> np.ndarray:
    """Rotation with first column ``x_axis`` and third column as close to ``z_hint`` as orthogonality allows."""
    x = unit(x_axis)
    z = np.asarray(z_hint, dtype=np.float64) - np.dot(z_hint, x) * x
    if np.linalg.norm(z) < 1e-9:
        z = np.cross(x, [1.0, 0.0, 0.0]) if abs(x[0]) < 0.9 else np.cross(x, [0.0, 1.0, 0.0])
    z = unit(z)
    return np.stack([x, np.cross(z, x), z], axis=1)


def direction(azimuth: float, elevation: float) -> np.ndarray:
    """Unit vector at ``azimuth`` about z and ``elevation`` above the xy-plane (radians)."""
    return np.array([np.cos(elevation) * np.cos(azimuth), np.cos(elevation) * np.sin(azimuth), np.sin(elevation)])


def leaf(base: np.ndarray, axis: np.ndarray, length: float, width: float, thickness: float = 0.0012,
         up: np.ndarray | None = None) -> Node:
    """A leaf blade whose stalk end is at ``base`` and which extends ``length`` along ``axis``.

    The blade's face turns towards ``up`` (default world z), as leaves turn to the light.
    """
    axis = unit(axis)
    rot = frame_from_axes(axis, np.array([0.0, 0.0, 1.0]) if up is None else up)
    return Placed(Leaf(length, width, thickness), np.asarray(base) + axis * length / 2.0, rot)


def uniform(rng: np.random.Generator, low: float, high: float) -> float:
    """One float from U(low, high) (keeps call sites short)."""
    return float(rng.uniform(low, high))
