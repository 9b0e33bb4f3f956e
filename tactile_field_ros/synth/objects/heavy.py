# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Heavy objects: stable and rigid, so a press reaches its full force (high pressure everywhere).

Masses are chosen so that the friction cap (mu * m * g) exceeds the operator's press force.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from tactile_field_ros.synth.objects.builders import uniform
from tactile_field_ros.synth.objects.light import ARCH_XZ, HANDLE_X
from tactile_field_ros.synth.sdf import (
    ArcTorus,
    Box,
    Capsule,
    Cylinder,
    Ellipsoid,
    Frustum,
    HalfSpace,
    Intersect,
    Node,
    Placed,
    Sphere,
    Subtract,
    Torus,
    Union,
    rotation_z,
)
from tactile_field_ros.synth.tactile import Part, material

Design = Callable[[np.random.Generator], tuple[list[Part], str, float, float]]

_Y_TO_Z = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])  # cylinder axis along y


def brick_stack(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Two to four bricks stacked, each turned a little."""
    clay = material("brick", (0.62, 0.25, 0.18), "rigid", texture="noise", texture_scale=0.005, texture_amount=0.3)
    nodes: list[Node] = []
    z = 0.0
    for _ in range(int(rng.integers(2, 5))):
        h = 0.0325
        turn = rotation_z(uniform(rng, -0.3, 0.3))
        nodes.append(Placed(Box((0.1, 0.05, h), rounding=0.002), (0.0, 0.0, z + h), turn))
        z += 2 * h
    return [Part("bricks", "body", Union(nodes), clay)], "stack of bricks", 2.5 * len(nodes), 0.6


def book_stack(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Hardcover books of different sizes stacked up."""
    parts = []
    z = 0.0
    for k in range(int(rng.integers(3, 6))):
        h = uniform(rng, 0.015, 0.03)
        half = (uniform(rng, 0.08, 0.12), uniform(rng, 0.06, 0.08), h / 2)
        mat = material(f"book_{k}", tuple(float(c) for c in rng.uniform(0.1, 0.8, 3)), "wood", texture="stripes",
                       texture_scale=0.004, texture_amount=0.1)
        parts.append(Part(f"book_{k}", "body", Placed(Box(half, rounding=0.002), (0.0, 0.0, z + h / 2),
                                                      rotation_z(uniform(rng, -0.25, 0.25))), mat))
        z += h
    return parts, "stack of hardcover books", uniform(rng, 3.5, 6.0), 0.5


def dumbbell(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Cast-iron dumbbell lying on the table: two discs and a bar."""
    iron = material("iron", (0.2, 0.2, 0.22), "rigid", texture="noise", texture_scale=0.01, texture_amount=0.1)
    r = uniform(rng, 0.05, 0.07)
    half_len = uniform(rng, 0.1, 0.14)
    discs = Union([Placed(Cylinder(r, 0.02), (0.0, s * half_len, r), _Y_TO_Z) for s in (-1, 1)])
    bar = Capsule((0.0, -half_len, r), (0.0, half_len, r), 0.015)
    return [Part("discs", "body", discs, iron), Part("bar", "handle", bar, iron)], "dumbbell", uniform(rng, 5, 10), 0.6


def kettlebell(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Kettlebell: a flattened ball with a handle loop."""
    iron = material("iron", (0.12, 0.12, 0.14), "rigid")
    r = uniform(rng, 0.07, 0.09)
    ball = Intersect(Placed(Sphere(r), (0.0, 0.0, r * 0.9)), HalfSpace((0.0, 0.0, -1.0), 0.0))
    handle = Placed(ArcTorus(r * 0.6, 0.012, 1.4), (0.0, 0.0, r * 1.55), ARCH_XZ)
    parts = [Part("ball", "body", ball, iron), Part("handle", "handle", handle, iron)]
    return parts, "kettlebell", uniform(rng, 8, 16), 0.6


def stone(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Boulder-like stone from a few overlapping ellipsoids, flattened at the bottom."""
    rock = material("stone", (0.5, 0.5, 0.47), "rigid", texture="noise", texture_scale=0.008, texture_amount=0.35)
    lumps: list[Node] = []
    for _ in range(int(rng.integers(2, 4))):
        radii = (uniform(rng, 0.05, 0.09), uniform(rng, 0.04, 0.07), uniform(rng, 0.04, 0.07))
        lumps.append(Placed(Ellipsoid(radii), (uniform(rng, -0.03, 0.03), uniform(rng, -0.03, 0.03), radii[2] * 0.7),
                            rotation_z(uniform(rng, 0, np.pi))))
    body = Intersect(Union(lumps), HalfSpace((0.0, 0.0, -1.0), 0.0))
    return [Part("stone", "body", body, rock)], "stone", uniform(rng, 4, 9), 0.7


def vase(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Heavy ceramic vase filled with sand: bulb, neck and lip."""
    glaze = material("glaze", tuple(float(c) for c in rng.uniform(0.2, 0.9, 3)), "rigid", texture="stripes",
                     texture_scale=0.03, texture_amount=0.2)
    r, h = uniform(rng, 0.07, 0.09), uniform(rng, 0.2, 0.28)
    bulb = Intersect(Placed(Ellipsoid((r, r, h * 0.35)), (0.0, 0.0, h * 0.33)), HalfSpace((0.0, 0.0, -1.0), 0.0))
    neck = Placed(Frustum(h * 0.2, r * 0.45, r * 0.35), (0.0, 0.0, h * 0.75))
    lip = Placed(Torus(r * 0.38, 0.006), (0.0, 0.0, h * 0.95))
    return ([Part("body", "body", Union([bulb, neck]), glaze), Part("lip", "rim", lip, glaze)], "sand-filled vase",
            uniform(rng, 4, 7), 0.5)


def dutch_oven(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Cast-iron pot with lid, knob and side handles."""
    iron = material("enamel", tuple(float(c) for c in rng.uniform(0.3, 0.9, 3)), "rigid")
    r, h = uniform(rng, 0.1, 0.13), uniform(rng, 0.09, 0.12)
    pot = Placed(Cylinder(r, h / 2), (0.0, 0.0, h / 2))
    lid = Intersect(Placed(Ellipsoid((r, r, 0.03)), (0.0, 0.0, h)), HalfSpace((0.0, 0.0, -1.0), -h))
    knob = Placed(Cylinder(0.015, 0.008), (0.0, 0.0, h + 0.036))
    handles = Union([Placed(ArcTorus(0.025, 0.007, 1.5), (s * r, 0.0, h * 0.8), HANDLE_X if s > 0 else
                            rotation_z(np.pi) @ HANDLE_X) for s in (-1, 1)])
    return ([Part("pot", "body", pot, iron), Part("lid", "body", lid, iron), Part("knob", "handle", knob, iron),
             Part("handles", "handle", handles, iron)], "cast-iron dutch oven", uniform(rng, 5, 8), 0.5)


def toolbox(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Steel toolbox full of tools, with a carrying handle."""
    steel = material("steel", (0.75, 0.12, 0.1), "rigid", texture="noise", texture_scale=0.02, texture_amount=0.1)
    w, d, h = uniform(rng, 0.18, 0.24), uniform(rng, 0.09, 0.12), uniform(rng, 0.09, 0.12)
    box = Placed(Box((w / 2, d / 2, h / 2), rounding=0.004), (0.0, 0.0, h / 2))
    handle = Placed(ArcTorus(0.05, 0.008, 1.2), (0.0, 0.0, h), ARCH_XZ)
    parts = [Part("box", "body", box, steel), Part("handle", "handle", handle, steel)]
    return parts, "toolbox", uniform(rng, 5, 9), 0.5


def weight_plates(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Stack of iron weight plates with centre holes."""
    iron = material("iron", (0.15, 0.15, 0.15), "rigid", texture="noise", texture_scale=0.01, texture_amount=0.1)
    nodes: list[Node] = []
    z = 0.0
    for _ in range(int(rng.integers(2, 5))):
        r = uniform(rng, 0.08, 0.12)
        plate = Subtract(Placed(Cylinder(r, 0.012), (0.0, 0.0, z + 0.012)),
                         Placed(Cylinder(0.015, 0.02), (0.0, 0.0, z + 0.012)))
        nodes.append(plate)
        z += 0.024
    return [Part("plates", "body", Union(nodes), iron)], "weight plates", 5.0 * len(nodes), 0.5


def planter(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Empty concrete planter: thick tapered walls."""
    concrete = material("concrete", (0.6, 0.6, 0.58), "rigid", texture="noise", texture_scale=0.004,
                        texture_amount=0.25)
    r, h = uniform(rng, 0.09, 0.12), uniform(rng, 0.12, 0.16)
    solid = Placed(Frustum(h / 2, r * 0.8, r), (0.0, 0.0, h / 2))
    cavity = Placed(Frustum(h / 2, r * 0.65, r - 0.015), (0.0, 0.0, h / 2 + 0.02))
    return [Part("planter", "body", Subtract(solid, cavity), concrete)], "concrete planter", uniform(rng, 8, 14), 0.6


def statue(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Bronze figurine on a plinth: stacked primitives."""
    bronze = material("bronze", (0.55, 0.4, 0.2), "rigid", texture="noise", texture_scale=0.01, texture_amount=0.2)
    stone_m = material("marble", (0.85, 0.85, 0.82), "rigid", texture="noise", texture_scale=0.02,
                       texture_amount=0.1)
    b = uniform(rng, 0.05, 0.07)
    plinth = Placed(Box((b, b, 0.02), rounding=0.003), (0.0, 0.0, 0.02))
    torso = Placed(Ellipsoid((0.03, 0.022, 0.05)), (0.0, 0.0, 0.09))
    head = Placed(Sphere(0.02), (0.0, 0.0, 0.16))
    arms = Union([Capsule((s * 0.025, 0.0, 0.11), (s * 0.05, 0.01, 0.07), 0.008) for s in (-1, 1)])
    return ([Part("plinth", "body", plinth, stone_m), Part("figure", "body", Union([torso, head]), bronze),
             Part("arms", "handle", arms, bronze)], "bronze figurine on a plinth", uniform(rng, 3.5, 6), 0.5)


DESIGNS: dict[str, Design] = {
    "bricks": brick_stack,
    "books": book_stack,
    "dumbbell": dumbbell,
    "kettlebell": kettlebell,
    "stone": stone,
    "vase": vase,
    "dutch_oven": dutch_oven,
    "toolbox": toolbox,
    "weight_plates": weight_plates,
    "planter": planter,
    "statue": statue,
}
