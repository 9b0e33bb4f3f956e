# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Random materials, masses and frictions within each kind's plausible range, with a reserved stiffness band.

A network that reads per-part stiffness from images must see stiffness vary *within* a material
class, not only the eleven class values of :data:`~tactile_field_ros.synth.tactile.STIFFNESS`. Every
material is therefore redrawn log-uniformly within :data:`STIFFNESS_JITTER` of its class (with a
jittered colour and texture scale). One stiffness band, :data:`RESERVED_STIFFNESS_BAND`, is kept out
of every training draw so that held-out objects can test stiffness values never trained on; it sits
where the depth-limited level still changes with stiffness (foliage, stems, paper, thin plastic).
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from tactile_field_ros.synth.tactile import STIFFNESS, Material, Part

#: A material's stiffness is drawn log-uniformly in [class / J, class * J].
STIFFNESS_JITTER = 2.0
#: Open band of stiffness (Pa/m) that train and validation objects never have (no class value lies in it).
RESERVED_STIFFNESS_BAND = (5.2e6, 7.8e6)
#: Share of band-reachable materials a held-out object draws inside the reserved band.
BAND_SHARE = 0.5
#: Plausible masses (kg) and friction coefficients of free-standing objects: a light object's friction cap
#: (mu m g <= 5.8 N) stays under half the press force, a heavy one's (>= 13 N) above it. The cap decides a
#: light object's levels (thin rims under a high cap reach high pressure), so its range is kept wide.
MASS_KG = {"light": (0.03, 0.9), "heavy": (3.0, 16.0)}
FRICTION = {"light": (0.3, 0.65), "heavy": (0.45, 0.75)}
#: Mass of a hand-made design is scaled by a log-uniform factor in [1 / M, M] (then kept in range).
MASS_JITTER = 1.4
#: Plants are clamped to the table; their mass and friction are only recorded.
PLANT_MASS_KG, PLANT_FRICTION = 1.5, 0.6

_CLASS_BY_STIFFNESS = {value: name for name, value in STIFFNESS.items()}


def in_reserved_band(stiffness: float) -> bool:
    """Whether ``stiffness`` lies inside the (open) reserved band."""
    return bool(RESERVED_STIFFNESS_BAND[0] < stiffness < RESERVED_STIFFNESS_BAND[1])


def stiffness_class(mat: Material) -> str:
    """The :data:`STIFFNESS` class a nominal (not yet jittered) material belongs to."""
    try:
        return _CLASS_BY_STIFFNESS[mat.stiffness]
    except KeyError:
        raise ValueError(f"material {mat.name!r}: stiffness {mat.stiffness} is not a STIFFNESS class value") from None


@dataclass(frozen=True)
class StiffnessPolicy:
    """How a material's stiffness is drawn around its class value.

    ``held_out=False`` (train, validation): never inside the reserved band. ``held_out=True`` (test):
    where a class's range reaches the band, a share ``band_share`` of draws lands inside it.
    """

    held_out: bool = False
    factor: float = STIFFNESS_JITTER
    band: tuple[float, float] = RESERVED_STIFFNESS_BAND
    band_share: float = BAND_SHARE

    def draw(self, rng: np.random.Generator, nominal: float) -> float:
        """One stiffness (Pa/m) for a material of class value ``nominal``."""
        lo, hi = np.log(nominal / self.factor), np.log(nominal * self.factor)
        b0, b1 = np.log(self.band[0]), np.log(self.band[1])
        overlap = (max(lo, b0), min(hi, b1))
        if self.held_out:
            if overlap[1] > overlap[0] and rng.uniform() < self.band_share:
                value = float(np.exp(rng.uniform(*overlap)))
                return float(np.clip(value, np.nextafter(self.band[0], np.inf), np.nextafter(self.band[1], 0.0)))
            return float(np.exp(rng.uniform(lo, hi)))
        pieces = [(lo, min(hi, b0)), (max(lo, b1), hi)]
        lengths = np.array([max(b - a, 0.0) for a, b in pieces])
        u = rng.uniform(0.0, lengths.sum())
        if u < lengths[0]:
            return float(min(np.exp(pieces[0][0] + u), self.band[0]))  # clamp: exp(log(x)) may overshoot by an ulp
        return float(max(np.exp(pieces[1][0] + u - lengths[0]), self.band[1]))


def jittered_material(mat: Material, rng: np.random.Generator, policy: StiffnessPolicy) -> Material:
    """``mat`` with its stiffness redrawn around its class, its colour and texture scale jittered."""
    nominal = STIFFNESS[stiffness_class(mat)]
    albedo = np.clip(np.asarray(mat.albedo) + rng.uniform(-0.06, 0.06, 3), 0.02, 0.98)
    return replace(mat, stiffness=policy.draw(rng, nominal), albedo=tuple(float(c) for c in albedo),
                   texture_scale=float(mat.texture_scale * rng.uniform(0.7, 1.4)))


def jitter_materials(parts: list[Part], rng: np.random.Generator, policy: StiffnessPolicy) -> list[Part]:
    """Parts with every distinct material (by identity: parts sharing one keep sharing it) redrawn."""
    redrawn: dict[int, Material] = {}
    out = []
    for part in parts:
        key = id(part.material)
        if key not in redrawn:
            redrawn[key] = jittered_material(part.material, rng, policy)
        out.append(replace(part, material=redrawn[key]))
    return out


def draw_mass_friction(kind: str, rng: np.random.Generator) -> tuple[float, float]:
    """Mass and friction (both uniform) anywhere in the kind's plausible range.

    Uniform, not log-uniform, in mass: a log-uniform light mass would put most friction caps under
    1 N, where every part of a light object reads below ~0.3, and leave the upper levels untrained.
    """
    if kind == "plant":
        return PLANT_MASS_KG, PLANT_FRICTION
    return float(rng.uniform(*MASS_KG[kind])), float(rng.uniform(*FRICTION[kind]))


def jitter_mass_friction(kind: str, mass: float, rng: np.random.Generator) -> tuple[float, float]:
    """A hand-made design's mass scaled a little (kept in range) and a fresh friction from the kind's range."""
    if kind == "plant":
        return PLANT_MASS_KG, PLANT_FRICTION
    scaled = mass * float(np.exp(rng.uniform(-np.log(MASS_JITTER), np.log(MASS_JITTER))))
    return float(np.clip(scaled, *MASS_KG[kind])), float(rng.uniform(*FRICTION[kind]))
