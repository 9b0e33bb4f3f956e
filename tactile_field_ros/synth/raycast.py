# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Vectorized sphere tracing of rays against the parts of an object.

Each part is traced on its own, and only along the stretch of each ray inside the part's bounding
sphere; the nearest hit over parts wins. That is exact for a union of parts and is what makes
640x480 renders of plants with dozens of leaves affordable in numpy: a leaf cluster costs only the
rays that pass near it.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from tactile_field_ros.synth.sdf import Node

#: Distance at which a ray counts as having reached the surface, metres.
HIT_EPS = 5e-6
#: Steps shorter than this are rounded up so grazing rays still make progress (metres).
MIN_STEP = 5e-6
#: A ray still marching after the last step, this close to a surface, counts as a (grazing) hit.
GRAZE_EPS = 5e-5


@dataclass(frozen=True)
class RayHits:
    """Result of a ray cast: distance along each ray (inf = miss) and index of the part hit (-1 = none)."""

    t: np.ndarray
    part: np.ndarray

    @property
    def hit(self) -> np.ndarray:
        """Mask of rays that hit something."""
        return self.part >= 0


def sphere_interval(origins: np.ndarray, dirs: np.ndarray, centre: np.ndarray, radius: float
                    ) -> tuple[np.ndarray, np.ndarray]:
    """Entry and exit distances of unit rays through a sphere (entry clipped at 0; exit < entry = miss)."""
    oc = origins - centre
    b = np.einsum("ij,ij->i", oc, dirs)
    c = np.einsum("ij,ij->i", oc, oc) - radius * radius
    disc = b * b - c
    root = np.sqrt(np.maximum(disc, 0.0))
    t0 = np.maximum(-b - root, 0.0)
    t1 = np.where(disc >= 0.0, -b + root, -1.0)
    return t0, t1


def trace_node(node: Node, origins: np.ndarray, dirs: np.ndarray, t0: np.ndarray, t1: np.ndarray,
               max_steps: int = 160, relax: float = 0.9) -> np.ndarray:
    """Sphere-trace unit rays from ``t0`` to ``t1`` against one SDF; returns hit distances (inf = miss).

    ``relax`` < 1 shortens steps a little because a few primitives (ellipsoids) return a close
    approximation of the distance rather than a strict bound.
    """
    n = origins.shape[0]
    t_hit = np.full(n, np.inf)
    active = np.flatnonzero(t1 >= t0)
    t = t0[active].copy()
    o, d, tmax = origins[active], dirs[active], t1[active]
    for _ in range(max_steps):
        if active.size == 0:
            break
        dist = node.sdf(o + t[:, None] * d)
        done = dist < HIT_EPS
        if np.any(done):
            t_hit[active[done]] = t[done]
        t = t + np.maximum(dist * relax, MIN_STEP)
        keep = ~done & (t <= tmax)
        active, t, o, d, tmax = active[keep], t[keep], o[keep], d[keep], tmax[keep]
    if active.size:  # rays skimming a surface (e.g. along a cut plane) that ran out of steps
        graze = node.sdf(o + t[:, None] * d) < GRAZE_EPS
        t_hit[active[graze]] = t[graze]
    return t_hit


def raycast_parts(nodes: Sequence[Node], origins: np.ndarray, dirs: np.ndarray, t_max: float = np.inf,
                  max_steps: int = 160) -> RayHits:
    """Nearest hit of unit rays (object frame) against a list of part SDFs, up to ``t_max``.

    ``origins`` is (N, 3), or (3,) for rays that share one origin (a camera), which makes the
    bounding-sphere culling a single matrix-vector product per part.
    """
    dirs = np.asarray(dirs, dtype=np.float64).reshape(-1, 3)
    origins = np.asarray(origins, dtype=np.float64)
    shared = origins.shape == (3,)
    n = dirs.shape[0]
    best_t = np.full(n, np.inf)
    best_part = np.full(n, -1, dtype=np.int64)
    for index, node in enumerate(nodes):
        centre, radius = node.bound()
        radius = radius * 1.001 + 1e-6
        if shared:
            oc = origins - centre
            b = dirs @ oc
            disc = b * b - (oc @ oc - radius * radius)
            sel = np.flatnonzero(disc >= 0.0)
            root = np.sqrt(disc[sel])
            t0 = np.maximum(-b[sel] - root, 0.0)
            t1 = -b[sel] + root
            org = np.broadcast_to(origins, (sel.size, 3))
        else:
            t0, t1 = sphere_interval(origins, dirs, centre, radius)
            sel = np.flatnonzero(t1 >= t0)
            t0, t1, org = t0[sel], t1[sel], origins[sel]
        t1 = np.minimum(t1, np.minimum(best_t[sel], t_max))  # a hit behind a nearer one cannot win
        keep = t1 >= t0
        sel, t0, t1, org = sel[keep], t0[keep], t1[keep], org[keep]
        if sel.size == 0:
            continue
        t = trace_node(node, org, dirs[sel], t0, t1, max_steps=max_steps)
        better = t < best_t[sel]
        best_t[sel[better]] = t[better]
        best_part[sel[better]] = index
    return RayHits(best_t, best_part)
