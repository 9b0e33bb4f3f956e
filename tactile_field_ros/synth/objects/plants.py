# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Plants: a rigid pot with soil, stems and compliant foliage built from leaf clusters.

Every design draws its dimensions from the generator it is given, so a seed fixes the plant. The
foliage is split into several parts (one per cluster or frond) so that each is a leaf *cluster*
with its own bounding sphere, which keeps ray casting cheap.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from tactile_field_ros.synth.objects.builders import direction, leaf, uniform, unit
from tactile_field_ros.synth.sdf import (
    Box,
    Capsule,
    Cylinder,
    Ellipsoid,
    Frustum,
    Node,
    Placed,
    Torus,
    Union,
    open_shell,
)
from tactile_field_ros.synth.tactile import Material, Part, material

WALL = 0.004


def _leaf_material(rng: np.random.Generator, kind: str = "leaf") -> Material:
    green = (uniform(rng, 0.12, 0.3), uniform(rng, 0.42, 0.65), uniform(rng, 0.1, 0.25))
    return material("leaf" if kind == "leaf" else kind, green, kind, texture="stripes", texture_scale=0.006,
                    texture_amount=0.15)


def pot_parts(rng: np.random.Generator, style: str, radius: float, height: float) -> tuple[list[Part], float, float]:
    """Pot, rim and soil parts; returns (parts, soil top height, soil radius)."""
    colour = [(0.72, 0.36, 0.22), (0.85, 0.84, 0.8), (0.2, 0.25, 0.35), (0.55, 0.5, 0.45)][int(rng.integers(4))]
    ceramic = material("ceramic", colour, "rigid", texture="noise", texture_scale=0.02, texture_amount=0.1)
    soil_mat = material("soil", (0.28, 0.18, 0.1), texture="noise", texture_scale=0.004, texture_amount=0.4)
    soil_z = height * 0.86
    if style == "cylinder":
        body: Node = Placed(Cylinder(radius, height / 2.0), (0.0, 0.0, height / 2.0))
        soil_r = radius - WALL
    elif style == "tapered":
        body = Placed(Frustum(height / 2.0, radius * 0.72, radius), (0.0, 0.0, height / 2.0))
        soil_r = radius * (0.72 + 0.28 * 0.86) - WALL
    elif style == "square":
        body = Placed(Box((radius, radius, height / 2.0), rounding=0.006), (0.0, 0.0, height / 2.0))
        soil_r = radius - WALL
    elif style == "bowl":
        body = Placed(Ellipsoid((radius, radius, height)), (0.0, 0.0, height))
        soil_r = radius * np.sqrt(1.0 - (1.0 - 0.86) ** 2) - WALL
    elif style == "shallow":
        body = Placed(Cylinder(radius, height / 2.0), (0.0, 0.0, height / 2.0))
        soil_r = radius - WALL
    else:
        raise ValueError(f"pot style {style!r} unknown")
    wall = open_shell(body, WALL, height)
    parts = [Part("pot", "pot", wall, ceramic)]
    if style != "square":  # a square pot's own wall edge acts as its rim
        parts.append(Part("rim", "rim", Placed(Torus(radius, 0.004), (0.0, 0.0, height)), ceramic))
    if style == "bowl":
        parts.append(Part("foot", "pot", Placed(Cylinder(radius * 0.4, 0.006), (0.0, 0.0, 0.006)), ceramic))
    soil = Placed(Cylinder(soil_r, 0.006), (0.0, 0.0, soil_z - 0.006))
    parts.append(Part("soil", "soil", soil, soil_mat))
    return parts, soil_z, soil_r


def _stem(a: np.ndarray, b: np.ndarray, radius: float) -> Node:
    return Capsule(tuple(a), tuple(b), radius)


def _stem_material(rng: np.random.Generator) -> Material:
    return material("stem", (uniform(rng, 0.25, 0.4), uniform(rng, 0.35, 0.5), 0.15))


def _cluster(rng: np.random.Generator, centre: np.ndarray, count: int, length: tuple[float, float],
             width_ratio: tuple[float, float], spread_elev: tuple[float, float]) -> Node:
    leaves = []
    for i in range(count):
        az = 2 * np.pi * i / count + uniform(rng, -0.4, 0.4)
        el = uniform(rng, *spread_elev)
        ln = uniform(rng, *length)
        leaves.append(leaf(centre, direction(az, el), ln, ln * uniform(rng, *width_ratio)))
    return Union(leaves)


def _soil_point(rng: np.random.Generator, soil_z: float, soil_r: float, frac: float = 0.6) -> np.ndarray:
    r = soil_r * frac * np.sqrt(rng.uniform())
    a = rng.uniform(0, 2 * np.pi)
    return np.array([r * np.cos(a), r * np.sin(a), soil_z])


def rosette(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Broad leaves radiating from the soil centre, in three clusters."""
    parts, z, sr = pot_parts(rng, "cylinder", uniform(rng, 0.05, 0.075), uniform(rng, 0.08, 0.12))
    mat = _leaf_material(rng)
    centre = np.array([0.0, 0.0, z + 0.004])
    n = int(rng.integers(9, 15))
    for k in range(3):
        leaves = []
        for i in range(k, n, 3):
            az = 2 * np.pi * i / n + uniform(rng, -0.2, 0.2)
            ln = uniform(rng, 0.07, 0.12)
            leaves.append(leaf(centre, direction(az, uniform(rng, 0.35, 0.8)), ln, ln * uniform(rng, 0.35, 0.5)))
        parts.append(Part(f"foliage_{k}", "foliage", Union(leaves), mat))
    return parts, "leaf rosette in a cylindrical pot"


def tall_stems(rng: np.random.Generator) -> tuple[list[Part], str]:
    """A few tall stems, each topped by a leaf cluster, in a tapered pot."""
    parts, z, sr = pot_parts(rng, "tapered", uniform(rng, 0.055, 0.075), uniform(rng, 0.1, 0.14))
    mat, smat = _leaf_material(rng), _stem_material(rng)
    for k in range(int(rng.integers(3, 6))):
        base = _soil_point(rng, z, sr)
        tip = base + np.array([uniform(rng, -0.06, 0.06), uniform(rng, -0.06, 0.06), uniform(rng, 0.12, 0.22)])
        parts.append(Part(f"stem_{k}", "stem", _stem(base, tip, uniform(rng, 0.002, 0.0035)), smat))
        parts.append(Part(f"foliage_{k}", "foliage",
                          _cluster(rng, tip, int(rng.integers(5, 9)), (0.04, 0.07), (0.3, 0.45), (-0.3, 0.9)), mat))
    return parts, "tall stems with leaf clusters in a tapered pot"


def bush(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Many short stems with dense clusters, in a bowl pot."""
    parts, z, sr = pot_parts(rng, "bowl", uniform(rng, 0.07, 0.09), uniform(rng, 0.07, 0.09))
    mat, smat = _leaf_material(rng), _stem_material(rng)
    for k in range(int(rng.integers(5, 8))):
        base = _soil_point(rng, z, sr)
        d = unit(np.array([uniform(rng, -0.6, 0.6), uniform(rng, -0.6, 0.6), 1.0]))
        tip = base + d * uniform(rng, 0.06, 0.11)
        parts.append(Part(f"stem_{k}", "stem", _stem(base, tip, 0.0022), smat))
        parts.append(Part(f"foliage_{k}", "foliage",
                          _cluster(rng, tip, int(rng.integers(6, 10)), (0.03, 0.05), (0.4, 0.6), (-0.5, 1.2)), mat))
    return parts, "bush of short leafy stems in a bowl"


def fern(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Arching fronds: a rachis with paired leaflets along it."""
    parts, z, sr = pot_parts(rng, "cylinder", uniform(rng, 0.055, 0.07), uniform(rng, 0.09, 0.12))
    mat = _leaf_material(rng)
    n = int(rng.integers(5, 8))
    for k in range(n):
        az = 2 * np.pi * k / n + uniform(rng, -0.3, 0.3)
        pts = [np.array([0.0, 0.0, z])]
        for seg in range(3):
            el = 1.1 - 0.5 * seg + uniform(rng, -0.1, 0.1)
            pts.append(pts[-1] + direction(az, el) * uniform(rng, 0.05, 0.07))
        nodes: list[Node] = [Capsule(tuple(a), tuple(b), 0.0015) for a, b in zip(pts[:-1], pts[1:])]
        side = unit(np.cross(direction(az, 0.0), [0.0, 0.0, 1.0]))
        for a, b in zip(pts[1:-1], pts[2:]):
            for f in (0.25, 0.75):
                base = a + (b - a) * f
                for s in (-1.0, 1.0):
                    nodes.append(leaf(base, s * side + 0.3 * unit(b - a), uniform(rng, 0.025, 0.04), 0.009))
        parts.append(Part(f"frond_{k}", "foliage", Union(nodes), mat))
    return parts, "fern with arching fronds"


def grass(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Tufts of long narrow blades in a square pot."""
    parts, z, sr = pot_parts(rng, "square", uniform(rng, 0.045, 0.06), uniform(rng, 0.08, 0.1))
    mat = _leaf_material(rng)
    for k in range(4):
        blades = []
        base = _soil_point(rng, z + 0.002, sr, 0.5)
        for _ in range(int(rng.integers(6, 10))):
            d = unit(np.array([uniform(rng, -0.35, 0.35), uniform(rng, -0.35, 0.35), 1.0]))
            ln = uniform(rng, 0.1, 0.2)
            blades.append(leaf(base, d, ln, uniform(rng, 0.006, 0.01), up=np.array([d[1], -d[0], 0.3])))
        parts.append(Part(f"tuft_{k}", "foliage", Union(blades), mat))
    return parts, "grass tufts in a square pot"


def monstera(rng: np.random.Generator) -> tuple[list[Part], str]:
    """A few big broad leaves on long petioles."""
    parts, z, sr = pot_parts(rng, "tapered", uniform(rng, 0.07, 0.09), uniform(rng, 0.12, 0.15))
    mat, smat = _leaf_material(rng), _stem_material(rng)
    for k in range(int(rng.integers(3, 5))):
        base = _soil_point(rng, z, sr, 0.3)
        az = uniform(rng, 0, 2 * np.pi)
        tip = base + direction(az, uniform(rng, 0.9, 1.2)) * uniform(rng, 0.15, 0.25)
        parts.append(Part(f"petiole_{k}", "stem", Capsule(tuple(base), tuple(tip), 0.003), smat))
        ln = uniform(rng, 0.13, 0.19)
        parts.append(Part(f"foliage_{k}", "foliage",
                          leaf(tip, direction(az, uniform(rng, -0.4, 0.1)), ln, ln * 0.7, 0.0015), mat))
    return parts, "broad leaves on long petioles"


def palm(rng: np.random.Generator) -> tuple[list[Part], str]:
    """A trunk with a fan of long leaves at the top."""
    parts, z, sr = pot_parts(rng, "cylinder", uniform(rng, 0.06, 0.08), uniform(rng, 0.1, 0.13))
    mat = _leaf_material(rng)
    trunk_mat = material("trunk", (0.45, 0.33, 0.2), "wood", texture="stripes", texture_scale=0.008)
    top = np.array([0.0, 0.0, z + uniform(rng, 0.15, 0.25)])
    parts.append(Part("trunk", "stem", Capsule((0.0, 0.0, z), tuple(top), uniform(rng, 0.008, 0.012)), trunk_mat))
    n = int(rng.integers(7, 11))
    for k in range(2):
        leaves = [leaf(top, direction(2 * np.pi * i / n + uniform(rng, -0.2, 0.2), uniform(rng, -0.3, 0.5)),
                       uniform(rng, 0.1, 0.16), uniform(rng, 0.015, 0.025)) for i in range(k, n, 2)]
        parts.append(Part(f"fan_{k}", "foliage", Union(leaves), mat))
    return parts, "palm with a woody trunk and a leaf fan"


def succulent(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Thick fleshy leaves (stiffer than thin foliage) in a square pot."""
    parts, z, sr = pot_parts(rng, "square", uniform(rng, 0.05, 0.065), uniform(rng, 0.06, 0.08))
    mat = _leaf_material(rng, "succulent")
    for ring in range(2):
        nodes = []
        n = 7 + 2 * ring
        for i in range(n):
            az = 2 * np.pi * (i + 0.5 * ring) / n
            el = 0.9 - 0.5 * ring
            ln = uniform(rng, 0.035, 0.05) * (1.0 + 0.3 * ring)
            d = direction(az, el)
            centre = np.array([0.0, 0.0, z + 0.01]) + d * ln * 0.5
            rot = np.stack([d, unit(np.cross([0.0, 0.0, 1.0], d)), unit(np.cross(d, unit(np.cross([0, 0, 1.0], d))))],
                           axis=1)
            nodes.append(Placed(Ellipsoid((ln / 2, ln * 0.22, ln * 0.12)), centre, rot))
        parts.append(Part(f"rosette_{ring}", "foliage", Union(nodes), mat))
    return parts, "succulent rosette of fleshy leaves"


def tulip(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Flower stems with closed blossoms and long blade leaves from the base."""
    parts, z, sr = pot_parts(rng, "tapered", uniform(rng, 0.05, 0.065), uniform(rng, 0.09, 0.12))
    mat, smat = _leaf_material(rng), _stem_material(rng)
    petal = material("petal", (uniform(rng, 0.7, 0.95), uniform(rng, 0.1, 0.4), uniform(rng, 0.2, 0.5)), "leaf")
    for k in range(int(rng.integers(3, 5))):
        base = _soil_point(rng, z, sr, 0.5)
        tip = base + np.array([uniform(rng, -0.03, 0.03), uniform(rng, -0.03, 0.03), uniform(rng, 0.15, 0.22)])
        parts.append(Part(f"stem_{k}", "stem", Capsule(tuple(base), tuple(tip), 0.0025), smat))
        parts.append(Part(f"blossom_{k}", "foliage", Placed(Ellipsoid((0.018, 0.018, 0.028)), tip + [0, 0, 0.02]),
                          petal))
    blades = [leaf(_soil_point(rng, z, sr, 0.5), direction(uniform(rng, 0, 2 * np.pi), uniform(rng, 1.0, 1.3)),
                   uniform(rng, 0.1, 0.15), 0.025) for _ in range(5)]
    parts.append(Part("blades", "foliage", Union(blades), mat))
    return parts, "tulips with blossoms and blade leaves"


def vine(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Trailing stems that arch over the rim and hang down with leaves along them."""
    radius, height = uniform(rng, 0.055, 0.07), uniform(rng, 0.12, 0.15)
    parts, z, sr = pot_parts(rng, "cylinder", radius, height)
    mat, smat = _leaf_material(rng), _stem_material(rng)
    for k in range(int(rng.integers(3, 5))):
        az = uniform(rng, 0, 2 * np.pi)
        out = direction(az, 0.0)
        pts = [np.array([0.0, 0.0, z]), out * radius * 0.7 + [0, 0, z + 0.03], out * (radius + 0.025) + [0, 0, z],
               out * (radius + 0.035) + [0, 0, z - uniform(rng, 0.04, 0.08)]]
        parts.append(Part(f"stem_{k}", "stem", Union([Capsule(tuple(a), tuple(b), 0.0018)
                                                       for a, b in zip(pts[:-1], pts[1:])]), smat))
        leaves = []
        for a, b in zip(pts[1:-1], pts[2:]):
            for f in (0.3, 0.8):
                base = a + (b - a) * f
                leaves.append(leaf(base, unit(out + direction(az + uniform(rng, -1.5, 1.5), 0.2)),
                                   uniform(rng, 0.03, 0.045), 0.025, up=out + [0, 0, 0.5]))
        parts.append(Part(f"foliage_{k}", "foliage", Union(leaves), mat))
    return parts, "trailing vine over the pot rim"


def bonsai(rng: np.random.Generator) -> tuple[list[Part], str]:
    """A woody trunk and branches (rigid) with canopy clusters in a shallow pot."""
    parts, z, sr = pot_parts(rng, "shallow", uniform(rng, 0.08, 0.1), uniform(rng, 0.035, 0.05))
    mat = _leaf_material(rng)
    wood = material("wood", (0.38, 0.27, 0.18), texture="grain", texture_scale=0.004)
    trunk_top = np.array([uniform(rng, -0.02, 0.02), uniform(rng, -0.02, 0.02), z + uniform(rng, 0.08, 0.12)])
    branches: list[Node] = [Capsule((0.0, 0.0, z), tuple(trunk_top), 0.009)]
    for k in range(3):
        tip = trunk_top + direction(2 * np.pi * k / 3 + uniform(rng, -0.4, 0.4), uniform(rng, 0.0, 0.5)) * 0.07
        branches.append(Capsule(tuple(trunk_top), tuple(tip), 0.005))
        parts.append(Part(f"canopy_{k}", "foliage",
                          _cluster(rng, tip, 8, (0.025, 0.04), (0.4, 0.6), (-0.4, 1.0)), mat))
    parts.append(Part("trunk", "stem", Union(branches), wood))
    return parts, "bonsai: woody trunk and canopy in a shallow pot"


def cactus(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Columnar cactus with arms (firm, ribbed) in a tapered pot."""
    parts, z, sr = pot_parts(rng, "tapered", uniform(rng, 0.05, 0.065), uniform(rng, 0.08, 0.1))
    flesh = material("cactus", (0.2, 0.45, 0.25), "succulent", texture="stripes", texture_scale=0.005,
                     texture_amount=0.3)
    top = z + uniform(rng, 0.12, 0.2)
    nodes: list[Node] = [Capsule((0.0, 0.0, z), (0.0, 0.0, top), uniform(rng, 0.02, 0.028))]
    for _ in range(int(rng.integers(1, 3))):
        az = uniform(rng, 0, 2 * np.pi)
        h = uniform(rng, z + 0.05, top - 0.03)
        elbow = np.array([0.0, 0.0, h]) + direction(az, 0.0) * 0.045
        nodes.append(Capsule((0.0, 0.0, h), tuple(elbow), 0.011))
        nodes.append(Capsule(tuple(elbow), tuple(elbow + [0, 0, uniform(rng, 0.03, 0.06)]), 0.011))
    parts.append(Part("body", "foliage", Union(nodes), flesh))
    return parts, "columnar cactus with arms"


DESIGNS: dict[str, Callable[[np.random.Generator], tuple[list[Part], str]]] = {
    "rosette": rosette,
    "tall_stems": tall_stems,
    "bush": bush,
    "fern": fern,
    "grass": grass,
    "monstera": monstera,
    "palm": palm,
    "succulent": succulent,
    "tulip": tulip,
    "vine": vine,
    "bonsai": bonsai,
    "cactus": cactus,
}
