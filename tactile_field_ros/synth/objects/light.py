# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Light household objects that slide under a press (their press force is capped by friction).

Thin rigid features (mug rims and handles, basket rims and arches, organizer walls) are separate
parts, because they are where a light object still shows high pressure: the cap limits the force,
but a thin edge carries it on a small area.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

from tactile_field_ros.synth.objects.builders import uniform
from tactile_field_ros.synth.sdf import (
    ArcTorus,
    Box,
    Capsule,
    Cylinder,
    Ellipsoid,
    Frustum,
    Node,
    Placed,
    Shell,
    Sphere,
    Subtract,
    Torus,
    Union,
    open_shell,
)
from tactile_field_ros.synth.tactile import Part, material

#: rotation turning an ArcTorus (arc in the xy-plane about +y) into a vertical arch in the xz-plane
ARCH_XZ = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, -1.0], [0.0, 1.0, 0.0]])
#: vertical handle loop on the +x side (arc in the xz-plane bulging along +x)
HANDLE_X = np.array([[0.0, 1.0, 0.0], [0.0, 0.0, 1.0], [1.0, 0.0, 0.0]])

Design = Callable[[np.random.Generator], tuple[list[Part], str, float, float]]


def _colour(rng: np.random.Generator) -> tuple[float, float, float]:
    return tuple(float(c) for c in rng.uniform(0.2, 0.95, 3))  # type: ignore[return-value]


def mug(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Ceramic mug: open body, rolled rim and a loop handle."""
    r, h = uniform(rng, 0.035, 0.045), uniform(rng, 0.08, 0.105)
    mat = material("ceramic", _colour(rng), "rigid", texture="stripes", texture_scale=0.02, texture_amount=0.15)
    body = open_shell(Placed(Cylinder(r, h / 2), (0.0, 0.0, h / 2)), 0.004, h)
    handle = Placed(ArcTorus(h * 0.28, 0.005, 1.6), (r, 0.0, h * 0.55), HANDLE_X)
    parts = [Part("body", "body", body, mat), Part("rim", "rim", Placed(Torus(r, 0.0025), (0.0, 0.0, h)), mat),
             Part("handle", "handle", handle, mat)]
    return parts, "ceramic mug with handle", uniform(rng, 0.25, 0.4), 0.45


def basket(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Woven basket: tapered wall, rim and a carrying arch."""
    r, h = uniform(rng, 0.09, 0.13), uniform(rng, 0.08, 0.12)
    wicker = material("wicker", (0.7, 0.55, 0.32), "wood", texture="checker", texture_scale=0.008,
                      texture_amount=0.35)
    wall = open_shell(Placed(Frustum(h / 2, r * 0.8, r), (0.0, 0.0, h / 2)), 0.005, h)
    parts = [Part("wall", "body", wall, wicker), Part("rim", "rim", Placed(Torus(r, 0.005), (0.0, 0.0, h)), wicker)]
    if rng.uniform() < 0.8:
        parts.append(Part("arch", "handle", Placed(ArcTorus(r, 0.005, np.pi / 2), (0.0, 0.0, h), ARCH_XZ), wicker))
    return parts, "wicker basket with rim and arch", uniform(rng, 0.15, 0.35), 0.4


def organizer(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Wooden desk organizer: a base plate with thin walls forming compartments."""
    w, d, h = uniform(rng, 0.15, 0.22), uniform(rng, 0.1, 0.14), uniform(rng, 0.06, 0.1)
    wood = material("wood", (0.75, 0.6, 0.4), texture="grain", texture_scale=0.003)
    t = 0.004
    base = Placed(Box((w / 2, d / 2, t)), (0.0, 0.0, t))
    walls: list[Node] = [Placed(Box((w / 2, t / 2, h / 2)), (0.0, s * d / 2, h / 2)) for s in (-1, 1)]
    walls += [Placed(Box((t / 2, d / 2, h / 2)), (s * w / 2, 0.0, h / 2)) for s in (-1, 1)]
    for k in range(int(rng.integers(1, 4))):
        x = uniform(rng, -w / 2 + 0.03, w / 2 - 0.03)
        walls.append(Placed(Box((t / 2, d / 2, h * uniform(rng, 0.4, 0.5))), (x, 0.0, h / 2)))
        del k
    return ([Part("base", "body", base, wood), Part("walls", "rim", Union(walls), wood)],
            "wooden organizer with thin compartment walls", uniform(rng, 0.3, 0.5), 0.35)


def cardboard_box(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Closed cardboard box (slightly compliant faces)."""
    half = (uniform(rng, 0.05, 0.12), uniform(rng, 0.04, 0.1), uniform(rng, 0.03, 0.08))
    card = material("cardboard", (0.7, 0.55, 0.38), texture="noise", texture_scale=0.01, texture_amount=0.15)
    return ([Part("box", "body", Placed(Box(half, rounding=0.002), (0.0, 0.0, half[2])), card)],
            "closed cardboard box", uniform(rng, 0.1, 0.3), 0.4)


def bowl(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Plastic bowl: half-ellipsoid shell on a foot ring, with a rolled rim."""
    r, h = uniform(rng, 0.06, 0.09), uniform(rng, 0.045, 0.065)
    plastic = material("hard_plastic", _colour(rng), texture="solid")
    body = open_shell(Placed(Ellipsoid((r, r, h)), (0.0, 0.0, h)), 0.003, h)
    parts = [Part("bowl", "body", body, plastic), Part("rim", "rim", Placed(Torus(r, 0.0025), (0.0, 0.0, h)), plastic),
             Part("foot", "body", Placed(Torus(r * 0.35, 0.003), (0.0, 0.0, 0.003)), plastic)]
    return parts, "plastic bowl with rim", uniform(rng, 0.08, 0.2), 0.4


def bottle(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Empty thin-walled plastic bottle with a hard cap."""
    r, h = uniform(rng, 0.03, 0.04), uniform(rng, 0.15, 0.22)
    thin = material("thin_plastic", (0.6, 0.8, 0.9), texture="stripes", texture_scale=0.03, texture_amount=0.1)
    cap = material("hard_plastic", _colour(rng))
    body = Union([Placed(Cylinder(r, h * 0.35), (0.0, 0.0, h * 0.35)),
                  Placed(Frustum(h * 0.1, r, 0.013), (0.0, 0.0, h * 0.8))])
    return ([Part("body", "body", body, thin),
             Part("cap", "rim", Placed(Cylinder(0.014, 0.01), (0.0, 0.0, h * 0.9 + 0.01)), cap)],
            "empty plastic bottle", uniform(rng, 0.03, 0.06), 0.35)


def tray(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Serving tray: thin base with a raised border."""
    w, d = uniform(rng, 0.18, 0.26), uniform(rng, 0.12, 0.18)
    mat = material("tray", _colour(rng), "hard_plastic", texture="noise", texture_scale=0.02, texture_amount=0.1)
    base = Placed(Box((w / 2, d / 2, 0.003)), (0.0, 0.0, 0.003))
    border = Subtract(Placed(Box((w / 2, d / 2, 0.012), rounding=0.003), (0.0, 0.0, 0.012)),
                      Placed(Box((w / 2 - 0.005, d / 2 - 0.005, 0.02)), (0.0, 0.0, 0.026)))
    return ([Part("base", "body", base, mat), Part("border", "rim", border, mat)], "tray with raised border",
            uniform(rng, 0.15, 0.3), 0.35)


def pen_holder(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Open metal-mesh tube for pens."""
    r, h = uniform(rng, 0.035, 0.045), uniform(rng, 0.09, 0.11)
    mesh = material("mesh", (0.15, 0.15, 0.17), "rigid", texture="checker", texture_scale=0.004, texture_amount=0.4)
    return ([Part("tube", "body", open_shell(Placed(Cylinder(r, h / 2), (0.0, 0.0, h / 2)), 0.002, h), mesh),
             Part("rim", "rim", Placed(Torus(r, 0.0015), (0.0, 0.0, h)), mesh)],
            "mesh pen holder", uniform(rng, 0.08, 0.15), 0.4)


def tissue_box(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Cardboard tissue box with a soft tissue puff on top."""
    half = (uniform(rng, 0.1, 0.12), uniform(rng, 0.05, 0.06), uniform(rng, 0.04, 0.05))
    card = material("cardboard", _colour(rng), texture="stripes", texture_scale=0.015, texture_amount=0.2)
    tissue = material("tissue", (0.96, 0.96, 0.97))
    return ([Part("box", "body", Placed(Box(half, rounding=0.003), (0.0, 0.0, half[2])), card),
             Part("tissue", "foliage", Placed(Ellipsoid((0.03, 0.02, 0.025)), (0.0, 0.0, 2 * half[2])), tissue)],
            "tissue box with a soft tissue", uniform(rng, 0.12, 0.2), 0.4)


def lantern(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Paper lantern on a wire ring foot: a soft, very light sphere shell."""
    r = uniform(rng, 0.07, 0.1)
    paper = material("paper", (0.95, 0.9, 0.75), texture="stripes", texture_scale=0.012, texture_amount=0.2)
    wire = material("wire", (0.1, 0.1, 0.1), "rigid")
    return ([Part("shade", "body", Placed(Shell(Sphere(r), 0.001), (0.0, 0.0, r + 0.006)), paper),
             Part("foot", "rim", Placed(Torus(r * 0.35, 0.002), (0.0, 0.0, 0.002)), wire)],
            "paper lantern", uniform(rng, 0.03, 0.06), 0.4)


def watering_can(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Empty plastic watering can: body, spout and top handle."""
    r, h = uniform(rng, 0.06, 0.08), uniform(rng, 0.12, 0.16)
    plastic = material("thin_plastic", _colour(rng))
    body = Placed(Frustum(h / 2, r, r * 0.8), (0.0, 0.0, h / 2))
    spout = Capsule((r * 0.8, 0.0, h * 0.3), (r + 0.09, 0.0, h * 0.9), 0.008)
    handle = Placed(ArcTorus(r * 0.6, 0.007, 1.3), (0.0, 0.0, h), ARCH_XZ)
    hard = material("hard_plastic", plastic.albedo)
    return ([Part("body", "body", body, plastic), Part("spout", "handle", spout, hard),
             Part("handle", "handle", handle, hard)], "plastic watering can", uniform(rng, 0.2, 0.35), 0.4)


def toy_ball(rng: np.random.Generator) -> tuple[list[Part], str, float, float]:
    """Hollow rubber ball resting on a small ring (so it does not roll away)."""
    r = uniform(rng, 0.05, 0.08)
    rubber = material("rubber", _colour(rng), "thin_plastic", texture="stripes", texture_scale=0.03)
    stand = material("stand", (0.3, 0.3, 0.3), "hard_plastic")
    return ([Part("ball", "body", Placed(Sphere(r), (0.0, 0.0, r + 0.004)), rubber),
             Part("ring", "rim", Placed(Torus(r * 0.4, 0.004), (0.0, 0.0, 0.004)), stand)],
            "rubber ball on a ring", uniform(rng, 0.05, 0.12), 0.5)


DESIGNS: dict[str, Design] = {
    "mug": mug,
    "basket": basket,
    "organizer": organizer,
    "box": cardboard_box,
    "bowl": bowl,
    "bottle": bottle,
    "tray": tray,
    "pen_holder": pen_holder,
    "tissue_box": tissue_box,
    "lantern": lantern,
    "watering_can": watering_can,
    "toy_ball": toy_ball,
}
