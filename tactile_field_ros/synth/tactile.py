# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Materials, parts and the tactile response: how hard a skin point is pushed at a given indentation.

The contact model is a pair of Winkler foundations in series: the gel and the touched part each act
as a bed of independent springs (pressure = modulus x local compression), so at a skin point with
total indentation ``delta`` the pressure is ``delta / (1/k_gel + 1/k_part)``. Compliant foliage
therefore gives low pressure at any depth, rigid parts give the gel's own stiffness. Forces come in
through the press (see :mod:`tactile_field_ros.synth.press`): the operator presses up to a target
force or a depth limit, and a free-standing light object slides once the press force exceeds its
friction cap, so its mean pressure is capped at ``cap / contact area``; thin rims and handles touch
only a small area, so the same force gives them a high pressure (pressure = force / area).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactile_field_ros.synth.sdf import Node

#: Winkler modulus of the gel pad, Pa per metre of compression (1 mm of gel compression ~ 80 kPa).
GEL_STIFFNESS = 8.0e7
#: Pressure at which the simulated sensor saturates; normalization s = min(P / P_MAX, 1) (paper eq. 3).
P_MAX = 80_000.0
#: Force the operator aims for in a press, newtons.
PRESS_FORCE_N = 12.0
#: Deepest the operator pushes past first contact, metres.
MAX_PRESS_DEPTH_M = 0.003
#: Gravity, m/s^2.
GRAVITY = 9.81

#: Surface moduli (Pa/m) of the materials the procedural objects are made of.
STIFFNESS = {
    "rigid": 1.0e11,  # ceramic, metal, stone
    "wood": 5.0e9,
    "hard_plastic": 1.0e9,
    "cardboard": 3.0e7,
    "thin_plastic": 1.5e7,
    "soil": 1.5e7,
    "stem": 1.2e7,
    "succulent": 8.0e6,
    "paper": 5.0e6,
    "leaf": 3.5e6,
    "tissue": 1.5e6,
}


@dataclass(frozen=True)
class Material:
    """Look and feel of a part: surface modulus, base colour and a procedural texture."""

    name: str
    stiffness: float
    albedo: tuple[float, float, float]
    texture: str = "solid"  # solid | noise | stripes | checker | grain
    texture_scale: float = 0.01
    texture_amount: float = 0.25

    def __post_init__(self) -> None:
        if not self.stiffness > 0:
            raise ValueError(f"Material {self.name}: stiffness must be positive, got {self.stiffness}")
        if self.texture not in {"solid", "noise", "stripes", "checker", "grain"}:
            raise ValueError(f"Material {self.name}: unknown texture {self.texture!r}")


def material(name: str, albedo: tuple[float, float, float], kind: str | None = None, **texture: object) -> Material:
    """A material whose stiffness comes from :data:`STIFFNESS` (``kind`` defaults to ``name``)."""
    return Material(name, STIFFNESS[kind or name], albedo, **texture)  # type: ignore[arg-type]


@dataclass(frozen=True)
class Part:
    """A named piece of an object with its geometry (object frame) and material.

    ``role`` says what it is in the scene (pot, soil, stem, foliage, body, rim, handle, ...), which
    the tests and the contact sheet use; the physics only looks at the material.
    """

    name: str
    role: str
    node: Node
    material: Material

    def pressure(self, depth: np.ndarray | float) -> np.ndarray:
        """Pressure (Pa) at a skin point indented by ``depth`` metres into this part (0 where depth <= 0)."""
        return local_pressure(depth, self.material.stiffness)

    def normalized_pressure(self, depth: np.ndarray | float, p_max: float = P_MAX) -> np.ndarray:
        """``min(P / P_max, 1)`` at indentation ``depth``."""
        return np.minimum(self.pressure(depth) / p_max, 1.0)


def effective_stiffness(part_stiffness: np.ndarray | float, gel_stiffness: float = GEL_STIFFNESS) -> np.ndarray:
    """Gel and part springs in series: ``1 / (1/k_gel + 1/k_part)``."""
    k = np.asarray(part_stiffness, dtype=np.float64)
    return 1.0 / (1.0 / gel_stiffness + 1.0 / k)


def local_pressure(depth: np.ndarray | float, part_stiffness: np.ndarray | float,
                   gel_stiffness: float = GEL_STIFFNESS) -> np.ndarray:
    """Pressure in Pa for a total indentation ``depth`` (gel + part compression) at a skin point."""
    return effective_stiffness(part_stiffness, gel_stiffness) * np.maximum(np.asarray(depth, dtype=np.float64), 0.0)


def gel_compression(pressure: np.ndarray, gel_stiffness: float = GEL_STIFFNESS) -> np.ndarray:
    """How far the gel itself is pushed in (m) under a pressure: what the tactile camera sees."""
    return np.asarray(pressure) / gel_stiffness


def friction_cap_force(mass_kg: float, friction: float) -> float:
    """Force (N) at which a free-standing object starts to slide: mu * m * g."""
    return friction * mass_kg * GRAVITY
