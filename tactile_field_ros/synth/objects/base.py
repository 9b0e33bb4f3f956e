# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The procedural object: parts in the object frame plus the mass and friction that decide how it moves.

The object frame has its origin at the centre of the object's footprint on the table, z up, so an
object stands on the plane z = 0 of whatever it is placed on.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property

import numpy as np

from tactile_field_ros.kinds import KINDS
from tactile_field_ros.synth.raycast import RayHits, raycast_parts
from tactile_field_ros.synth.sdf import sdf_normals
from tactile_field_ros.synth.tactile import Part, friction_cap_force


@dataclass
class SynthObject:
    """A seeded procedural object of one of the paper's kinds (plant, light, heavy)."""

    kind: str
    design: str
    seed: int
    parts: list[Part]
    mass_kg: float
    friction: float
    #: Plants are clamped to the table (the paper fixed their pots rigidly); other objects are free.
    mounted: bool
    description: str = ""
    extra: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.kind not in KINDS:
            raise ValueError(f"SynthObject.kind: expected one of {KINDS}, got {self.kind!r}")
        if not self.parts:
            raise ValueError("SynthObject.parts: an object needs at least one part")
        names = [p.name for p in self.parts]
        if len(set(names)) != len(names):
            raise ValueError(f"SynthObject.parts: part names must be unique, got {names}")

    @property
    def name(self) -> str:
        """A readable unique name: kind, design and seed."""
        return f"{self.kind}-{self.design}-{self.seed}"

    @property
    def nodes(self) -> list:
        """The parts' SDF nodes, in part order."""
        return [p.node for p in self.parts]

    @property
    def force_cap_n(self) -> float:
        """Press force at which the object slides (inf for a mounted object)."""
        return np.inf if self.mounted else friction_cap_force(self.mass_kg, self.friction)

    def part_distances(self, points: np.ndarray) -> np.ndarray:
        """Signed distance of (N, 3) object-frame points to every part, (N, n_parts)."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        return np.stack([p.node.sdf(pts) for p in self.parts], axis=1)

    def sdf(self, points: np.ndarray) -> np.ndarray:
        """Signed distance (m) to the object's surface at (N, 3) object-frame points; negative inside."""
        return self.part_distances(points).min(axis=1)

    def part_index(self, points: np.ndarray) -> np.ndarray:
        """Index of the part nearest to (or containing) each point."""
        return self.part_distances(points).argmin(axis=1)

    def raycast(self, origins: np.ndarray, dirs: np.ndarray, t_max: float = np.inf, max_steps: int = 160) -> RayHits:
        """Nearest hits of unit rays given in the object frame."""
        return raycast_parts(self.nodes, origins, dirs, t_max=t_max, max_steps=max_steps)

    def normals(self, points: np.ndarray, part: np.ndarray) -> np.ndarray:
        """Outward unit normals at surface points of the given parts."""
        pts = np.asarray(points, dtype=np.float64).reshape(-1, 3)
        out = np.zeros_like(pts)
        for index in np.unique(part):
            sel = part == index
            out[sel] = sdf_normals(self.parts[int(index)].node, pts[sel])
        return out

    @cached_property
    def bbox(self) -> tuple[np.ndarray, np.ndarray]:
        """Axis-aligned bounds (min, max) of the surface in the object frame, from orthographic ray casts."""
        centres = np.stack([p.node.bound()[0] for p in self.parts])
        radii = np.array([p.node.bound()[1] for p in self.parts])
        lo = (centres - radii[:, None]).min(axis=0)
        hi = (centres + radii[:, None]).max(axis=0)
        found_lo, found_hi = hi.copy(), lo.copy()
        n = 80
        for axis in range(3):
            a1, a2 = [a for a in range(3) if a != axis]
            u = np.linspace(lo[a1], hi[a1], n)
            v = np.linspace(lo[a2], hi[a2], n)
            uu, vv = np.meshgrid(u, v, indexing="ij")
            for sign in (1.0, -1.0):
                origins = np.zeros((n * n, 3))
                origins[:, a1], origins[:, a2] = uu.ravel(), vv.ravel()
                origins[:, axis] = hi[axis] + 0.01 if sign > 0 else lo[axis] - 0.01
                dirs = np.zeros((n * n, 3))
                dirs[:, axis] = -sign
                hits = self.raycast(origins, dirs)
                if not np.any(hits.hit):
                    continue
                pts = origins[hits.hit] + hits.t[hits.hit, None] * dirs[hits.hit]
                found_lo = np.minimum(found_lo, pts.min(axis=0))
                found_hi = np.maximum(found_hi, pts.max(axis=0))
        return found_lo, found_hi

    @property
    def bounding_radius(self) -> float:
        """Radius of a sphere about the bbox centre that holds the object."""
        lo, hi = self.bbox
        return float(np.linalg.norm(hi - lo) / 2.0)

    def metadata(self) -> dict:
        """JSON-ready description: kind, design, seed, parts with their materials, mass, bbox."""
        lo, hi = self.bbox
        return {
            "name": self.name,
            "kind": self.kind,
            "design": self.design,
            "seed": int(self.seed),
            "description": self.description,
            "mass_kg": float(self.mass_kg),
            "friction": float(self.friction),
            "mounted": bool(self.mounted),
            "force_cap_n": None if self.mounted else float(self.force_cap_n),
            "bbox_min_m": [float(x) for x in lo],
            "bbox_max_m": [float(x) for x in hi],
            "parts": [
                {
                    "name": p.name,
                    "role": p.role,
                    "material": p.material.name,
                    "stiffness_pa_per_m": float(p.material.stiffness),
                    "albedo": [float(c) for c in p.material.albedo],
                    "texture": p.material.texture,
                }
                for p in self.parts
            ],
        }
