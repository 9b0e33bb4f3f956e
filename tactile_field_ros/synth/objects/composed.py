# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Composed objects: templates that assemble a random number of parts from primitives and shared builders.

The hand-made designs (:mod:`~tactile_field_ros.synth.objects.plants`, ``light``, ``heavy``) are one
shape each with jittered sizes; a template here draws *which* elements an object has, how many, how
big and of which material, so a few templates give thousands of distinct part layouts:

* plants: a random pot (any of :func:`~tactile_field_ros.synth.objects.plants.pot_parts`' styles) and a
  random mix of foliage elements (stem clusters, grass tufts, broad leaves, succulent lobes, ...);
* light: containers, boxes and shells with optional rims, lids, handles, inserts, caps and soft contents;
* heavy: stacks and assemblies of rigid blocks, discs, plates, posts and legs with optional softer pads,
  wraps or covers.

The held-out templates (:data:`~tactile_field_ros.synth.population.HELD_OUT_TEMPLATES`) are designs no
training template builds. The part kinds of three of them also appear in training templates of other
designs: the table frame's legs under a top (:func:`stool`), the sleeved cylinders' soft band on a stiff
core (:func:`wrapped_posts`) and the bottle set's small hard caps (:func:`capped_jars`). A network cannot
read the level of a kind of part it has never felt, so for these the test measures new designs, not
never-seen part kinds.

Every object keeps at most :data:`MAX_PARTS` parts (ray casting cost grows with the part count) and is
sized to stay inside :data:`WORKSPACE_MIN` .. :data:`WORKSPACE_MAX`, the range the hand-made designs span.
Materials are built at their class stiffness and then redrawn by
:func:`~tactile_field_ros.synth.objects.variation.jitter_materials`.
"""

from __future__ import annotations

import zlib
from collections.abc import Callable

import numpy as np

from tactile_field_ros.synth.objects import KINDS, SynthObject, _standing_on_table
from tactile_field_ros.synth.objects.builders import direction, leaf, uniform, unit
from tactile_field_ros.synth.objects.light import ARCH_XZ, HANDLE_X, _colour
from tactile_field_ros.synth.objects.plants import _cluster, _soil_point, pot_parts
from tactile_field_ros.synth.objects.variation import StiffnessPolicy, draw_mass_friction, jitter_materials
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
    open_shell,
    rotation_align,
    rotation_z,
)
from tactile_field_ros.synth.tactile import Material, Part, material

#: Most parts a composed object has.
MAX_PARTS = 12
#: Box (object frame, metres) every composed object fits in: the span of the hand-made designs.
WORKSPACE_MIN = (-0.3, -0.3, 0.0)
WORKSPACE_MAX = (0.3, 0.3, 0.45)

Template = Callable[[np.random.Generator], tuple[list[Part], str]]

_TEXTURES = ("solid", "noise", "stripes", "checker", "grain")
_POT_STYLES = ("cylinder", "tapered", "square", "bowl", "shallow")
#: turns an ellipsoid's long x axis onto z, so rotation_align(d) @ _X_TO_Z points it along d
_X_TO_Z = np.array([[0.0, 0.0, 1.0], [0.0, 1.0, 0.0], [-1.0, 0.0, 0.0]])


def _textured(rng: np.random.Generator, name: str, cls: str, albedo: tuple[float, float, float] | None = None,
              textures: tuple[str, ...] = _TEXTURES) -> Material:
    """A material of stiffness class ``cls`` with a random (or given) colour and a random texture."""
    return material(name, albedo or _colour(rng), cls, texture=textures[int(rng.integers(len(textures)))],
                    texture_scale=uniform(rng, 0.003, 0.03), texture_amount=uniform(rng, 0.05, 0.35))


def _cylinder_band(r: float, thickness: float, half_height: float, centre: tuple[float, float, float],
                   core_half_height: float) -> Node:
    """A ring ``thickness`` thick around an upright cylinder of radius ``r``: a sleeve, a label.

    Its hole is cut by a cylinder of half height ``core_half_height`` > ``half_height``, so it has no floor.
    """
    return Subtract(Placed(Cylinder(r + thickness, half_height), centre), Placed(Cylinder(r, core_half_height), centre))


def _green(rng: np.random.Generator) -> tuple[float, float, float]:
    return (uniform(rng, 0.1, 0.35), uniform(rng, 0.35, 0.7), uniform(rng, 0.08, 0.3))


def _foliage(rng: np.random.Generator, cls: str = "leaf") -> Material:
    return material(cls, _green(rng), cls, texture="stripes", texture_scale=uniform(rng, 0.004, 0.01),
                    texture_amount=uniform(rng, 0.08, 0.25))


# ---------------------------------------------------------------------------------------------- plants
# A foliage element adds 1 or 2 parts rooted in the soil disc (soil_z, soil_r); index k names them.

def _stem_cluster(rng: np.random.Generator, k: int, z: float, sr: float) -> list[Part]:
    base = _soil_point(rng, z, sr)
    tip = base + np.array([uniform(rng, -0.05, 0.05), uniform(rng, -0.05, 0.05), uniform(rng, 0.06, 0.18)])
    stem = Part(f"stem_{k}", "stem", Capsule(tuple(base), tuple(tip), uniform(rng, 0.0018, 0.0035)),
                material("stem", (uniform(rng, 0.25, 0.45), uniform(rng, 0.35, 0.55), 0.15)))
    cluster = _cluster(rng, tip, int(rng.integers(4, 10)), (0.025, 0.06), (0.3, 0.6), (-0.4, 1.0))
    return [stem, Part(f"foliage_{k}", "foliage", cluster, _foliage(rng))]


def _grass_tuft(rng: np.random.Generator, k: int, z: float, sr: float) -> list[Part]:
    base = _soil_point(rng, z + 0.002, sr, 0.5)
    blades = []
    for _ in range(int(rng.integers(4, 10))):
        d = unit(np.array([uniform(rng, -0.4, 0.4), uniform(rng, -0.4, 0.4), 1.0]))
        blades.append(leaf(base, d, uniform(rng, 0.06, 0.18), uniform(rng, 0.005, 0.012),
                           up=np.array([d[1], -d[0], 0.3])))
    return [Part(f"tuft_{k}", "foliage", Union(blades), _foliage(rng))]


def _broad_leaf(rng: np.random.Generator, k: int, z: float, sr: float) -> list[Part]:
    base = _soil_point(rng, z, sr, 0.3)
    az = uniform(rng, 0, 2 * np.pi)
    tip = base + direction(az, uniform(rng, 0.9, 1.25)) * uniform(rng, 0.08, 0.17)
    ln = uniform(rng, 0.07, 0.13)
    blade = leaf(tip, direction(az, uniform(rng, -0.4, 0.2)), ln, ln * uniform(rng, 0.45, 0.75), 0.0015)
    return [Part(f"petiole_{k}", "stem", Capsule(tuple(base), tuple(tip), uniform(rng, 0.002, 0.0035)),
                 material("stem", (0.3, 0.45, 0.16))), Part(f"leaf_{k}", "foliage", blade, _foliage(rng))]


def _rosette(rng: np.random.Generator, k: int, z: float, sr: float) -> list[Part]:
    centre = _soil_point(rng, z + 0.003, sr, 0.4)
    n = int(rng.integers(4, 9))
    leaves = []
    for i in range(n):
        ln = uniform(rng, 0.04, 0.1)
        d = direction(2 * np.pi * i / n + uniform(rng, -0.3, 0.3), uniform(rng, 0.25, 0.8))
        leaves.append(leaf(centre, d, ln, ln * uniform(rng, 0.3, 0.55)))
    return [Part(f"rosette_{k}", "foliage", Union(leaves), _foliage(rng))]


def _lobes(rng: np.random.Generator, k: int, z: float, sr: float) -> list[Part]:
    centre = _soil_point(rng, z + 0.008, sr, 0.4)
    n = int(rng.integers(5, 10))
    lift = uniform(rng, 0.4, 1.1)
    nodes: list[Node] = []
    for i in range(n):
        d = direction(2 * np.pi * i / n + uniform(rng, -0.2, 0.2), lift + uniform(rng, -0.15, 0.15))
        ln = uniform(rng, 0.025, 0.05)
        lobe = Ellipsoid((ln / 2, ln * uniform(rng, 0.18, 0.3), ln * uniform(rng, 0.1, 0.16)))
        nodes.append(Placed(lobe, centre + d * ln * 0.5, rotation_align(d) @ _X_TO_Z))
    return [Part(f"lobes_{k}", "foliage", Union(nodes), _foliage(rng, "succulent"))]


def _blossom(rng: np.random.Generator, k: int, z: float, sr: float) -> list[Part]:
    base = _soil_point(rng, z, sr, 0.5)
    tip = base + np.array([uniform(rng, -0.03, 0.03), uniform(rng, -0.03, 0.03), uniform(rng, 0.1, 0.2)])
    r = uniform(rng, 0.012, 0.022)
    petal = material("petal", (uniform(rng, 0.6, 0.95), uniform(rng, 0.1, 0.6), uniform(rng, 0.2, 0.7)), "leaf")
    return [Part(f"stalk_{k}", "stem", Capsule(tuple(base), tuple(tip), 0.0022), material("stem", (0.3, 0.5, 0.15))),
            Part(f"blossom_{k}", "foliage", Placed(Ellipsoid((r, r, r * uniform(rng, 1.0, 1.6))), tip + [0, 0, r]),
                 petal)]


def _woody_branch(rng: np.random.Generator, k: int, z: float, sr: float) -> list[Part]:
    base = _soil_point(rng, z, sr, 0.3)
    tip = base + direction(uniform(rng, 0, 2 * np.pi), uniform(rng, 0.9, 1.4)) * uniform(rng, 0.08, 0.16)
    wood = material("wood", (uniform(rng, 0.3, 0.5), uniform(rng, 0.2, 0.33), 0.15), texture="grain",
                    texture_scale=0.004)
    canopy = _cluster(rng, tip, int(rng.integers(6, 10)), (0.025, 0.045), (0.4, 0.6), (-0.4, 1.0))
    return [Part(f"branch_{k}", "stem", Capsule(tuple(base), tuple(tip), uniform(rng, 0.004, 0.008)), wood),
            Part(f"canopy_{k}", "foliage", canopy, _foliage(rng))]


def _trailing(rng: np.random.Generator, k: int, z: float, sr: float) -> list[Part]:
    out = direction(uniform(rng, 0, 2 * np.pi), 0.0)
    drop = uniform(rng, 0.03, 0.07)
    pts = [np.array([0.0, 0.0, z]), out * sr * 0.7 + [0, 0, z + 0.025], out * (sr + 0.03) + [0, 0, z],
           out * (sr + 0.04) + [0, 0, z - drop]]
    stem = Union([Capsule(tuple(a), tuple(b), 0.0018) for a, b in zip(pts[:-1], pts[1:])])
    leaves = [leaf(a + (b - a) * f, unit(out + direction(uniform(rng, 0, 2 * np.pi), 0.2)), uniform(rng, 0.025, 0.04),
                   0.02, up=out + [0, 0, 0.5]) for a, b in zip(pts[1:-1], pts[2:]) for f in (0.3, 0.8)]
    return [Part(f"runner_{k}", "stem", stem, material("stem", (0.32, 0.45, 0.15))),
            Part(f"trail_leaves_{k}", "foliage", Union(leaves), _foliage(rng))]


Element = Callable[[np.random.Generator, int, float, float], list[Part]]


def _planted(rng: np.random.Generator, elements: tuple[Element, ...], styles: tuple[str, ...],
             radius: tuple[float, float] = (0.045, 0.085)) -> list[Part]:
    """A random pot with 2 to 5 foliage elements drawn from ``elements``, within :data:`MAX_PARTS`."""
    style = styles[int(rng.integers(len(styles)))]
    height = uniform(rng, 0.035, 0.05) if style == "shallow" else uniform(rng, 0.06, 0.13)
    parts, z, sr = pot_parts(rng, style, uniform(rng, *radius), height)
    for k in range(int(rng.integers(2, 6))):
        element = elements[int(rng.integers(len(elements)))]
        new = element(rng, k, z, sr)
        if len(parts) + len(new) > MAX_PARTS:
            break
        parts += new
    return parts


def foliage_mix(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Any pot with a mix of stem clusters, grass tufts, broad leaves, rosettes and blossoms."""
    return (_planted(rng, (_stem_cluster, _grass_tuft, _broad_leaf, _rosette, _blossom), _POT_STYLES),
            "mixed foliage in a random pot")


def leafy_stems(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Stems topped by leaf clusters and broad leaves on petioles."""
    return _planted(rng, (_stem_cluster, _broad_leaf), ("cylinder", "tapered", "bowl")), "leafy stems"


def meadow(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Grass tufts, low rosettes and flower stalks in a wide pot."""
    return _planted(rng, (_grass_tuft, _rosette, _blossom), ("square", "shallow", "cylinder"), (0.06, 0.09)), "meadow"


def succulent_bed(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Fleshy lobe rosettes with the odd flower stalk."""
    return _planted(rng, (_lobes, _lobes, _blossom), ("square", "shallow", "bowl")), "succulent bed"


def woody_shrub(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Woody branches with canopies (a stiff stem class) and a few leafy stems."""
    return _planted(rng, (_woody_branch, _woody_branch, _stem_cluster), _POT_STYLES), "woody shrub"


def trailing_mix(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Runners hanging over the rim with rosettes and lobes in the middle."""
    return _planted(rng, (_trailing, _rosette, _lobes), ("cylinder", "tapered", "bowl")), "trailing mix"


# ----------------------------------------------------------------------------------------------- light
_LIGHT_SHELLS = ("hard_plastic", "thin_plastic", "cardboard", "wood", "rigid", "paper")
_SOFT = ("tissue", "paper", "leaf")  # soft contents; "leaf" stands for a felt or foam-like class


def _light_material(rng: np.random.Generator, name: str, classes: tuple[str, ...] = _LIGHT_SHELLS) -> Material:
    return _textured(rng, name, classes[int(rng.integers(len(classes)))])


def _round_body(rng: np.random.Generator, r: float, h: float) -> tuple[Node, str]:
    """An open round body of radius ``r`` at the top and height ``h``: cup, tapered or bowl."""
    shape = ("cup", "tapered", "bowl")[int(rng.integers(3))]
    if shape == "cup":
        solid: Node = Placed(Cylinder(r, h / 2), (0.0, 0.0, h / 2))
    elif shape == "tapered":
        solid = Placed(Frustum(h / 2, r * uniform(rng, 0.65, 0.9), r), (0.0, 0.0, h / 2))
    else:
        solid = Placed(Ellipsoid((r, r, h)), (0.0, 0.0, h))
    return open_shell(solid, uniform(rng, 0.002, 0.004), h), shape


def _side_handles(rng: np.random.Generator, r: float, h: float, count: int, mat: Material) -> list[Part]:
    parts = []
    for i in range(count):
        turn = rotation_z(np.pi * i) @ HANDLE_X
        loop = ArcTorus(h * uniform(rng, 0.2, 0.3), uniform(rng, 0.002, 0.006), uniform(rng, 1.3, 1.6))
        parts.append(Part(f"handle_{i}", "handle", Placed(loop, rotation_z(np.pi * i) @ [r, 0.0, h * 0.55], turn), mat))
    return parts


def open_container(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Cup, tapered tub or bowl, with an optional rim, side handles, an inner cup and soft contents."""
    r, h = uniform(rng, 0.035, 0.1), uniform(rng, 0.04, 0.14)
    body_mat = _light_material(rng, "shell")
    body, shape = _round_body(rng, r, h)
    parts = [Part("body", "body", body, body_mat)]
    if rng.uniform() < 0.8:
        parts.append(Part("rim", "rim", Placed(Torus(r, uniform(rng, 0.0015, 0.005)), (0.0, 0.0, h)),
                          body_mat if rng.uniform() < 0.5 else _light_material(rng, "rim")))
    parts += _side_handles(rng, r, h, int(rng.integers(0, 3)), _light_material(rng, "handle", ("hard_plastic", "rigid",
                                                                                                "wood")))
    if shape == "cup" and rng.uniform() < 0.4:
        ri = r * uniform(rng, 0.5, 0.75)
        inner = open_shell(Placed(Cylinder(ri, h * 0.4), (0.0, 0.0, h * 0.4)), 0.002, h * 0.8)
        parts.append(Part("insert", "body", inner, _light_material(rng, "insert")))
    if rng.uniform() < 0.35:
        puff = Placed(Ellipsoid((r * 0.6, r * 0.6, uniform(rng, 0.015, 0.03))), (0.0, 0.0, h))
        parts.append(Part("contents", "foliage", puff, _textured(rng, "contents", _SOFT[int(rng.integers(3))])))
    return parts, f"open {shape} container"


def closed_box(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Closed box or can with a lid plate, an optional knob and an optional band around it."""
    half = (uniform(rng, 0.03, 0.11), uniform(rng, 0.03, 0.09), uniform(rng, 0.02, 0.07))
    mat = _light_material(rng, "box", ("cardboard", "thin_plastic", "hard_plastic", "paper", "wood"))
    round_body = rng.uniform() < 0.4
    if round_body:
        r = min(half[0], half[1])
        body: Node = Placed(Cylinder(r, half[2]), (0.0, 0.0, half[2]))
        lid: Node = Placed(Cylinder(r + 0.003, 0.004), (0.0, 0.0, 2 * half[2] + 0.003))
    else:
        body = Placed(Box(half, rounding=uniform(rng, 0.001, 0.006)), (0.0, 0.0, half[2]))
        lid = Placed(Box((half[0] + 0.003, half[1] + 0.003, 0.004), rounding=0.002), (0.0, 0.0, 2 * half[2] + 0.003))
    parts = [Part("body", "body", body, mat), Part("lid", "rim", lid, _light_material(rng, "lid"))]
    top = 2 * half[2] + 0.007
    if rng.uniform() < 0.5:
        knob = Placed(Sphere(uniform(rng, 0.006, 0.012)), (0.0, 0.0, top + 0.004))
        parts.append(Part("knob", "handle", knob, _light_material(rng, "knob", ("hard_plastic", "wood", "rigid"))))
    if rng.uniform() < 0.4:
        band = Placed(Box((half[0] + 0.001, 0.006, half[2] + 0.001)), (0.0, 0.0, half[2]))
        parts.append(Part("band", "body", band, _light_material(rng, "band", ("paper", "thin_plastic", "cardboard"))))
    return parts, ("round" if round_body else "square") + " closed box with lid"


def caddy(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Low open box with 1 to 3 dividers and an optional carrying arch."""
    w, d, h = uniform(rng, 0.1, 0.24), uniform(rng, 0.07, 0.16), uniform(rng, 0.03, 0.09)
    t = uniform(rng, 0.003, 0.005)
    mat = _light_material(rng, "caddy", ("wood", "hard_plastic", "cardboard", "rigid"))
    tray = Subtract(Placed(Box((w / 2, d / 2, h / 2), rounding=0.002), (0.0, 0.0, h / 2)),
                    Placed(Box((w / 2 - t, d / 2 - t, h / 2)), (0.0, 0.0, h / 2 + t)))
    parts = [Part("tray", "body", tray, mat)]
    for k in range(int(rng.integers(1, 4))):
        x = uniform(rng, -w / 2 + 0.02, w / 2 - 0.02)
        wall = Placed(Box((t / 2, d / 2 - t, h * uniform(rng, 0.3, 0.48))), (x, 0.0, h / 2))
        wall_mat = mat if rng.uniform() < 0.6 else _light_material(rng, f"div_{k}")
        parts.append(Part(f"divider_{k}", "rim", wall, wall_mat))
    if rng.uniform() < 0.6:
        arch = Placed(ArcTorus(min(w / 2, 0.09), uniform(rng, 0.004, 0.007), np.pi / 2), (0.0, 0.0, h), ARCH_XZ)
        parts.append(Part("arch", "handle", arch, _light_material(rng, "arch", ("wood", "rigid", "hard_plastic"))))
    return parts, "caddy with dividers"


def soft_topped(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Box or basket holding 1 to 4 soft puffs (tissue, paper) above its rim."""
    w, d, h = uniform(rng, 0.06, 0.12), uniform(rng, 0.05, 0.1), uniform(rng, 0.04, 0.1)
    mat = _light_material(rng, "holder", ("cardboard", "wood", "thin_plastic", "hard_plastic"))
    holder = open_shell(Placed(Box((w, d, h / 2), rounding=0.004), (0.0, 0.0, h / 2)), 0.004, h)
    parts = [Part("holder", "body", holder, mat)]
    for k in range(int(rng.integers(1, 5))):
        c = (uniform(rng, -w * 0.5, w * 0.5), uniform(rng, -d * 0.5, d * 0.5), h + uniform(rng, -0.005, 0.01))
        puff = Placed(Ellipsoid((uniform(rng, 0.015, 0.035), uniform(rng, 0.015, 0.03), uniform(rng, 0.012, 0.03))), c)
        parts.append(Part(f"puff_{k}", "foliage", puff, _textured(rng, f"puff_{k}", _SOFT[int(rng.integers(2))])))
    return parts, "holder with soft puffs"


def stacked_containers(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Two or three open containers stacked on saucer plates, each with a rim."""
    parts: list[Part] = []
    z = 0.0
    r = uniform(rng, 0.06, 0.09)
    for k in range(int(rng.integers(2, 4))):
        plate_mat = _light_material(rng, f"saucer_{k}")
        parts.append(Part(f"saucer_{k}", "body", Placed(Cylinder(r * 1.15, 0.003), (0.0, 0.0, z + 0.003)), plate_mat))
        h = uniform(rng, 0.03, 0.06)
        cup = open_shell(Placed(Cylinder(r * 0.8, h / 2), (0.0, 0.0, z + 0.006 + h / 2)), 0.003, z + 0.006 + h)
        parts.append(Part(f"cup_{k}", "body", cup, _light_material(rng, f"cup_{k}")))
        parts.append(Part(f"rim_{k}", "rim", Placed(Torus(r * 0.8, 0.0025), (0.0, 0.0, z + 0.006 + h)), plate_mat))
        z += 0.006 + h
        r *= uniform(rng, 0.7, 0.85)
    return parts, "stacked cups on saucers"


def bottle_set(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Two to four thin bottles with hard caps standing on a light tray."""
    w = uniform(rng, 0.09, 0.14)
    tray_mat = _light_material(rng, "tray", ("cardboard", "wood", "hard_plastic"))
    parts = [Part("tray", "body", Placed(Box((w, w * 0.6, 0.004)), (0.0, 0.0, 0.004)), tray_mat)]
    n = int(rng.integers(2, 5))
    for k in range(n):
        x, y = -w * 0.6 + 1.2 * w * (k + 0.5) / n, uniform(rng, -0.02, 0.02)
        r, h = uniform(rng, 0.014, 0.022), uniform(rng, 0.08, 0.18)
        body = Union([Placed(Cylinder(r, h * 0.35), (x, y, 0.008 + h * 0.35)),
                      Placed(Frustum(h * 0.1, r, r * 0.45), (x, y, 0.008 + h * 0.8))])
        parts.append(Part(f"bottle_{k}", "body", body, _light_material(rng, f"bottle_{k}", ("thin_plastic", "paper"))))
        cap = Placed(Cylinder(r * 0.5, 0.006), (x, y, 0.008 + h * 0.9 + 0.006))
        parts.append(Part(f"cap_{k}", "rim", cap, _light_material(rng, f"cap_{k}", ("hard_plastic", "rigid"))))
    return parts, "bottles on a tray"


def capped_jars(rng: np.random.Generator) -> tuple[list[Part], str]:
    """One to three closed jars or tins with small hard caps and optional paper labels.

    Teaches what a small stiff cap on a soft body feels like, on a design other than the held-out bottle set.
    """
    parts: list[Part] = []
    n = int(rng.integers(1, 4))
    for k in range(n):
        r, h = uniform(rng, 0.02, 0.045), uniform(rng, 0.05, 0.14)
        x = (k - (n - 1) / 2) * 0.1
        tapered = rng.uniform() < 0.5
        body: Node = Placed(Frustum(h / 2, r, r * uniform(rng, 0.7, 0.95)) if tapered else Cylinder(r, h / 2),
                            (x, 0.0, h / 2))
        parts.append(Part(f"jar_{k}", "body", body,
                          _light_material(rng, f"jar_{k}", ("thin_plastic", "paper", "cardboard"))))
        cap_r, cap_h = r * uniform(rng, 0.35, 0.8), uniform(rng, 0.004, 0.01)
        cap = Placed(Cylinder(cap_r, cap_h), (x, 0.0, h + cap_h))
        parts.append(Part(f"cap_{k}", "rim", cap, _light_material(rng, f"cap_{k}", ("hard_plastic", "rigid", "wood"))))
        if not tapered and rng.uniform() < 0.5:
            label = _cylinder_band(r, 0.0015, h * uniform(rng, 0.15, 0.3), (x, 0.0, h * 0.45), h * 0.4)
            parts.append(Part(f"label_{k}", "body", label, _light_material(rng, f"label_{k}", ("paper", "tissue"))))
    return parts, "capped jars"


# ----------------------------------------------------------------------------------------------- heavy
_RIGID = ("rigid", "rigid", "wood", "hard_plastic")
_PADS = ("cardboard", "thin_plastic", "paper", "tissue", "succulent")  # "succulent": a rubber-like pad class


def _rigid(rng: np.random.Generator, name: str) -> Material:
    return _textured(rng, name, _RIGID[int(rng.integers(len(_RIGID)))])


def _pad(rng: np.random.Generator, name: str) -> Material:
    return _textured(rng, name, _PADS[int(rng.integers(len(_PADS)))])


def _top_pad(rng: np.random.Generator, half_x: float, half_y: float, z: float, turn: np.ndarray) -> Part:
    t = uniform(rng, 0.004, 0.012)
    pad = Placed(Box((half_x * uniform(rng, 0.6, 0.95), half_y * uniform(rng, 0.6, 0.95), t), rounding=0.003),
                 (0.0, 0.0, z + t), turn)
    return Part("top_pad", "foliage", pad, _pad(rng, "top_pad"))


def block_stack(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Two to five rigid blocks of random sizes and materials, each turned a little, with an optional top pad."""
    parts: list[Part] = []
    z = 0.0
    half = (0.0, 0.0)
    turn = np.eye(3)
    for k in range(int(rng.integers(2, 6))):
        hx, hy, hz = uniform(rng, 0.04, 0.12), uniform(rng, 0.03, 0.09), uniform(rng, 0.012, 0.04)
        turn = rotation_z(uniform(rng, -0.4, 0.4))
        parts.append(Part(f"block_{k}", "body", Placed(Box((hx, hy, hz), rounding=uniform(rng, 0.001, 0.006)),
                                                       (0.0, 0.0, z + hz), turn), _rigid(rng, f"block_{k}")))
        z += 2 * hz
        half = (hx, hy)
    if rng.uniform() < 0.5:
        parts.append(_top_pad(rng, *half, z, turn))
    return parts, "stack of blocks"


def disc_stack(rng: np.random.Generator) -> tuple[list[Part], str]:
    """Discs and drums of random radius stacked up, with optional soft pads between them."""
    parts: list[Part] = []
    z = 0.0
    for k in range(int(rng.integers(2, 6))):
        r, hh = uniform(rng, 0.04, 0.12), uniform(rng, 0.008, 0.035)
        disc: Node = Placed(Cylinder(r, hh), (0.0, 0.0, z + hh))
        if rng.uniform() < 0.3:  # a centre hole like a weight plate
            disc = Subtract(disc, Placed(Cylinder(r * 0.2, hh * 2), (0.0, 0.0, z + hh)))
        parts.append(Part(f"disc_{k}", "body", disc, _rigid(rng, f"disc_{k}")))
        z += 2 * hh
        if len(parts) < MAX_PARTS - 1 and rng.uniform() < 0.3:
            t = uniform(rng, 0.002, 0.006)
            pad = Placed(Cylinder(r * 0.8, t), (0.0, 0.0, z + t))
            parts.append(Part(f"pad_{k}", "foliage", pad, _pad(rng, f"pad_{k}")))
            z += 2 * t
    return parts, "stack of discs"


def plinth_column(rng: np.random.Generator) -> tuple[list[Part], str]:
    """A base plate, a column (box, cylinder or frustum) and a top piece (ball, cap or plate)."""
    b = uniform(rng, 0.05, 0.1)
    bh = uniform(rng, 0.01, 0.03)
    parts = [Part("base", "body", Placed(Box((b, b * uniform(rng, 0.7, 1.0), bh), rounding=0.003), (0.0, 0.0, bh)),
                  _rigid(rng, "base"))]
    ch, cr = uniform(rng, 0.04, 0.12), uniform(rng, 0.015, b * 0.7)
    shape = int(rng.integers(3))
    column = (Cylinder(cr, ch), Box((cr, cr, ch), rounding=0.003), Frustum(ch, cr, cr * uniform(rng, 0.5, 0.9)))[shape]
    parts.append(Part("column", "body", Placed(column, (0.0, 0.0, 2 * bh + ch)), _rigid(rng, "column")))
    top = 2 * bh + 2 * ch
    choice = int(rng.integers(3))
    if choice == 0:
        tr = uniform(rng, 0.02, 0.05)
        piece: Node = Intersect(Placed(Sphere(tr), (0.0, 0.0, top + tr * 0.8)), HalfSpace((0.0, 0.0, -1.0), -top))
    elif choice == 1:
        piece = Placed(Cylinder(cr * uniform(rng, 1.1, 1.6), uniform(rng, 0.005, 0.015)), (0.0, 0.0, top + 0.01))
    else:
        piece = Placed(Box((b * 0.8, b * 0.6, 0.008), rounding=0.002), (0.0, 0.0, top + 0.008))
    parts.append(Part("top", "rim", piece, _rigid(rng, "top")))
    if rng.uniform() < 0.5:
        foot = Placed(Box((b * 0.9, b * 0.6, 0.003)), (0.0, 0.0, 2 * bh + 0.003))
        parts.append(Part("mat", "foliage", foot, _pad(rng, "mat")))
    return parts, "column on a plinth"


def padded_slab(rng: np.random.Generator) -> tuple[list[Part], str]:
    """A rigid slab with 1 to 4 soft cushions on top and optional bumpers on its sides."""
    hx, hy, hz = uniform(rng, 0.07, 0.14), uniform(rng, 0.05, 0.1), uniform(rng, 0.015, 0.05)
    parts = [Part("slab", "body", Placed(Box((hx, hy, hz), rounding=0.004), (0.0, 0.0, hz)), _rigid(rng, "slab"))]
    n = int(rng.integers(1, 5))
    for k in range(n):
        x = -hx + 2 * hx * (k + 0.5) / n
        ch = uniform(rng, 0.006, 0.02)
        cushion = Placed(Ellipsoid((hx / n * uniform(rng, 0.6, 0.95), hy * uniform(rng, 0.5, 0.9), ch)),
                         (x, 0.0, 2 * hz + ch * 0.8))
        parts.append(Part(f"cushion_{k}", "foliage", cushion, _pad(rng, f"cushion_{k}")))
    if rng.uniform() < 0.5:
        for s in (-1, 1):
            bumper = Placed(Capsule((-hx * 0.8, 0.0, 0.0), (hx * 0.8, 0.0, 0.0), min(hz * 0.6, 0.012)),
                            (0.0, s * hy, hz))
            parts.append(Part(f"bumper_{'ab'[s > 0]}", "rim", bumper, _pad(rng, f"bumper_{s}")))
    return parts, "padded slab"


def table_frame(rng: np.random.Generator) -> tuple[list[Part], str]:
    """A small rigid table: four legs, a top plate and an optional soft mat on it."""
    hx, hy, leg_h = uniform(rng, 0.06, 0.13), uniform(rng, 0.05, 0.1), uniform(rng, 0.04, 0.12)
    leg_r = uniform(rng, 0.006, 0.015)
    mat = _rigid(rng, "frame")
    corners = ((-1, -1), (-1, 1), (1, -1), (1, 1))
    parts = [Part(f"leg_{i}", "body", Placed(Cylinder(leg_r, leg_h / 2), (sx * (hx - leg_r), sy * (hy - leg_r),
                                                                          leg_h / 2)), mat)
             for i, (sx, sy) in enumerate(corners)]
    t = uniform(rng, 0.006, 0.02)
    top = Placed(Box((hx, hy, t), rounding=0.002), (0.0, 0.0, leg_h + t))
    parts.append(Part("top", "body", top, _rigid(rng, "top")))
    if rng.uniform() < 0.7:
        parts.append(_top_pad(rng, hx, hy, leg_h + 2 * t, np.eye(3)))
    return parts, "rigid table frame"


def sleeved_cylinders(rng: np.random.Generator) -> tuple[list[Part], str]:
    """One to three upright rigid cylinders, each with a soft sleeve around its middle and an optional cap."""
    parts: list[Part] = []
    n = int(rng.integers(1, 4))
    for k in range(n):
        r, h = uniform(rng, 0.025, 0.05), uniform(rng, 0.08, 0.2)
        x = (k - (n - 1) / 2) * 0.11
        parts.append(Part(f"core_{k}", "body", Placed(Cylinder(r, h / 2), (x, 0.0, h / 2)), _rigid(rng, f"core_{k}")))
        sleeve = _cylinder_band(r, uniform(rng, 0.003, 0.008), h * uniform(rng, 0.15, 0.3), (x, 0.0, h / 2), h * 0.4)
        parts.append(Part(f"sleeve_{k}", "foliage", sleeve, _pad(rng, f"sleeve_{k}")))
        if rng.uniform() < 0.5:
            parts.append(Part(f"cap_{k}", "rim", Placed(Cylinder(r * 0.9, 0.004), (x, 0.0, h + 0.004)),
                              _pad(rng, f"cap_{k}")))
    return parts, "sleeved cylinders"


def stool(rng: np.random.Generator) -> tuple[list[Part], str]:
    """A rigid stool: three or four splayed legs, a round or square seat, an optional ring rail and cushion.

    Thin stiff legs under a stiff top, on a design other than the held-out table frame.
    """
    n_legs = int(rng.integers(3, 5))
    leg_h, leg_r = uniform(rng, 0.05, 0.14), uniform(rng, 0.005, 0.013)
    seat_r = uniform(rng, 0.05, 0.12)
    foot_r, top_r = seat_r * uniform(rng, 0.9, 1.15), seat_r * uniform(rng, 0.55, 0.8)
    mat = _rigid(rng, "legs")
    turn = uniform(rng, 0, 2 * np.pi)
    parts = []
    for i in range(n_legs):
        a = turn + 2 * np.pi * i / n_legs
        c, s = np.cos(a), np.sin(a)
        leg = Capsule((foot_r * c, foot_r * s, leg_r), (top_r * c, top_r * s, leg_h), leg_r)
        parts.append(Part(f"leg_{i}", "body", leg, mat))
    t = uniform(rng, 0.006, 0.018)
    seat: Node = (Cylinder(seat_r, t) if rng.uniform() < 0.5
                  else Box((seat_r, seat_r * uniform(rng, 0.75, 1.0), t), rounding=0.003))
    parts.append(Part("seat", "body", Placed(seat, (0.0, 0.0, leg_h + t)), _rigid(rng, "seat")))
    if rng.uniform() < 0.5:
        f = uniform(rng, 0.35, 0.6)
        ring = Torus((foot_r + (top_r - foot_r) * f), leg_r * 0.8)
        parts.append(Part("rail", "rim", Placed(ring, (0.0, 0.0, leg_h * f)), mat))
    if rng.uniform() < 0.6:
        ch = uniform(rng, 0.008, 0.025)
        cushion = Placed(Ellipsoid((seat_r * 0.85, seat_r * 0.75, ch)), (0.0, 0.0, leg_h + 2 * t + ch * 0.7))
        parts.append(Part("cushion", "foliage", cushion, _pad(rng, "cushion")))
    return parts, "stool"


def wrapped_posts(rng: np.random.Generator) -> tuple[list[Part], str]:
    """One to three rigid square posts, each with a soft wrap around part of its height and an optional soft cap.

    A soft band on a stiff core, on a design other than the held-out sleeved cylinders.
    """
    parts: list[Part] = []
    n = int(rng.integers(1, 4))
    for k in range(n):
        a, h = uniform(rng, 0.02, 0.045), uniform(rng, 0.07, 0.2)
        x = (k - (n - 1) / 2) * 0.11
        turn = rotation_z(uniform(rng, -0.5, 0.5))
        parts.append(Part(f"post_{k}", "body", Placed(Box((a, a, h / 2), rounding=0.002), (x, 0.0, h / 2), turn),
                          _rigid(rng, f"post_{k}")))
        band_h, band_z = h * uniform(rng, 0.1, 0.3), h * uniform(rng, 0.3, 0.7)
        wrap = Subtract(Placed(Box((a + uniform(rng, 0.003, 0.01),) * 2 + (band_h,), rounding=0.002), (x, 0.0, band_z),
                               turn),
                        Placed(Box((a, a, band_h * 2)), (x, 0.0, band_z), turn))
        parts.append(Part(f"wrap_{k}", "foliage", wrap, _pad(rng, f"wrap_{k}")))
        if rng.uniform() < 0.5:
            ct = uniform(rng, 0.004, 0.01)
            parts.append(Part(f"top_{k}", "rim", Placed(Box((a * 0.9, a * 0.9, ct), rounding=0.002),
                                                        (x, 0.0, h + ct), turn), _pad(rng, f"top_{k}")))
    return parts, "wrapped posts"


TEMPLATES: dict[str, dict[str, Template]] = {
    "plant": {"foliage_mix": foliage_mix, "leafy_stems": leafy_stems, "meadow": meadow,
              "succulent_bed": succulent_bed, "woody_shrub": woody_shrub, "trailing_mix": trailing_mix},
    "light": {"open_container": open_container, "closed_box": closed_box, "caddy": caddy, "soft_topped": soft_topped,
              "stacked_containers": stacked_containers, "bottle_set": bottle_set, "capped_jars": capped_jars},
    "heavy": {"block_stack": block_stack, "disc_stack": disc_stack, "plinth_column": plinth_column,
              "padded_slab": padded_slab, "table_frame": table_frame, "sleeved_cylinders": sleeved_cylinders,
              "stool": stool, "wrapped_posts": wrapped_posts},
}


def composed_parts(kind: str, template: str, seed: int, policy: StiffnessPolicy | None = None
                   ) -> tuple[list[Part], str, float, float]:
    """Parts (materials already jittered), description, mass and friction of one composed object."""
    if kind not in TEMPLATES:
        raise ValueError(f"kind: expected one of {sorted(TEMPLATES)}, got {kind!r}")
    if template not in TEMPLATES[kind]:
        raise ValueError(f"template: {template!r} is not a {kind} template; choose from {sorted(TEMPLATES[kind])}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed: expected a non-negative integer, got {seed!r}")
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), KINDS.index(kind), zlib.crc32(template.encode())]))
    parts, description = TEMPLATES[kind][template](rng)
    if len(parts) > MAX_PARTS:
        raise AssertionError(f"{kind} template {template} built {len(parts)} parts (> {MAX_PARTS})")
    parts = jitter_materials(parts, rng, policy or StiffnessPolicy())
    mass, friction = draw_mass_friction(kind, rng)
    return parts, description, mass, friction


def make_composed(kind: str, template: str, seed: int, policy: StiffnessPolicy | None = None) -> SynthObject:
    """The composed object of ``kind`` built by ``template`` for ``seed``, standing on the table."""
    parts, description, mass, friction = composed_parts(kind, template, seed, policy)
    obj = SynthObject(kind, template, int(seed), parts, mass_kg=mass, friction=friction, mounted=kind == "plant",
                      description=description)
    return _standing_on_table(obj)
