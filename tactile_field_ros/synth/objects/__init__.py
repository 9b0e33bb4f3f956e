# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Procedural objects of the paper's three kinds, reproducible from a seed.

``make_object(kind, seed)`` always builds the same object for the same arguments; ``iter_objects``
(and ``make_objects``, its list) walks through the designs of a kind so a small set is already varied.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import replace

import numpy as np

from tactile_field_ros.synth.objects import heavy, light, plants
from tactile_field_ros.synth.objects.base import KINDS, SynthObject
from tactile_field_ros.synth.sdf import Placed

__all__ = ["DESIGNS", "KINDS", "SynthObject", "iter_objects", "make_object", "make_objects"]

DESIGNS = {"plant": plants.DESIGNS, "light": light.DESIGNS, "heavy": heavy.DESIGNS}


def make_object(kind: str, seed: int, design: str | None = None) -> SynthObject:
    """Build the object of ``kind`` for ``seed`` (design drawn from the seed unless given)."""
    if kind not in DESIGNS:
        raise ValueError(f"kind: expected one of {sorted(DESIGNS)}, got {kind!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or seed < 0:
        raise ValueError(f"seed: expected a non-negative integer, got {seed!r}")
    designs = DESIGNS[kind]
    rng = np.random.default_rng(np.random.SeedSequence([int(seed), KINDS.index(kind), 0x0B1EC7]))
    name = design if design is not None else sorted(designs)[int(rng.integers(len(designs)))]
    if name not in designs:
        raise ValueError(f"design: {name!r} is not a {kind} design; choose from {sorted(designs)}")
    if kind == "plant":
        parts, description = designs[name](rng)
        # plants are clamped; their mass only matters for the record
        obj = SynthObject(kind, name, int(seed), parts, mass_kg=1.5, friction=0.6, mounted=True,
                          description=description)
    else:
        parts, description, mass, friction = designs[name](rng)
        obj = SynthObject(kind, name, int(seed), parts, mass_kg=float(mass), friction=float(friction), mounted=False,
                          description=description)
    return _standing_on_table(obj)


def _standing_on_table(obj: SynthObject) -> SynthObject:
    """Shift the object so its lowest point is at z = 0 (shell walls are centred on their surface)."""
    z_min = float(obj.bbox[0][2])
    if abs(z_min) < 1e-5:
        return obj
    parts = [replace(p, node=Placed(p.node, (0.0, 0.0, -z_min))) for p in obj.parts]
    return replace(obj, parts=parts, extra={})


def iter_objects(count: int, kind: str = "all", seed: int = 0) -> Iterator[SynthObject]:
    """``count`` objects of ``kind`` (or of all kinds in turn), cycling through the designs, built one at a time.

    Object ``i`` gets seed ``seed + i`` and design number ``(seed + i) mod n_designs`` of its kind. A
    generator, so a caller asking for a billion objects holds one at a time and gets the first at once.
    """
    if isinstance(count, bool) or not isinstance(count, int | np.integer) or count < 0:
        raise ValueError(f"count: must be an integer >= 0, got {count!r}")
    if kind != "all" and kind not in DESIGNS:
        raise ValueError(f"kind: expected 'all' or one of {sorted(DESIGNS)}, got {kind!r}")
    kinds = list(KINDS) if kind == "all" else [kind]
    for i in range(count):
        k = kinds[i % len(kinds)]
        names = sorted(DESIGNS[k])
        s = seed + i
        yield make_object(k, s, names[(s // len(kinds) if kind == "all" else s) % len(names)])


def make_objects(count: int, kind: str = "all", seed: int = 0) -> list[SynthObject]:
    """The objects of :func:`iter_objects` as a list (for small counts)."""
    return list(iter_objects(count, kind, seed))
