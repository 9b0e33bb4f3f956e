# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Train, validation and held-out test populations of synthetic objects, reproducible and of any size.

A network trained on a handful of objects learns those objects. ``population(split, count, seed)``
yields as many distinct objects as asked for, built one at a time:

* each object is either a composed template (:mod:`~tactile_field_ros.synth.objects.composed`,
  :data:`TEMPLATE_SHARE` of them) or a hand-made design with redrawn materials, mass and friction;
* train and validation use the same designs, templates and parameter ranges, but disjoint object
  seeds (object seed = 3 * (seed * 2**32 + index) + split number), so validation picks recipes on
  objects the network never saw;
* test ("held-out") uses only designs and templates reserved from the other two
  (:data:`HELD_OUT_DESIGNS`, :data:`HELD_OUT_TEMPLATES`) and draws part stiffness inside
  :data:`~tactile_field_ros.synth.objects.variation.RESERVED_STIFFNESS_BAND`, which train and
  validation never touch, so a test score measures generalization to new shapes *and* new stiffness.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from tactile_field_ros.synth.objects import DESIGNS, KINDS, SynthObject, _standing_on_table, make_object
from tactile_field_ros.synth.objects.composed import MAX_PARTS, TEMPLATES, WORKSPACE_MAX, WORKSPACE_MIN, composed_parts
from tactile_field_ros.synth.objects.variation import (
    FRICTION,
    MASS_KG,
    RESERVED_STIFFNESS_BAND,
    STIFFNESS_JITTER,
    StiffnessPolicy,
    jitter_mass_friction,
    jitter_materials,
)

SPLITS = ("train", "validation", "test")
#: Hand-made designs only the held-out split uses.
HELD_OUT_DESIGNS = {"plant": ("cactus", "fern", "tulip"), "light": ("lantern", "tray", "watering_can"),
                    "heavy": ("kettlebell", "statue", "vase")}
#: Composed templates only the held-out split uses (new designs; the part kinds of the light and heavy ones
#: also appear in training templates of other designs, see :mod:`~tactile_field_ros.synth.objects.composed`).
HELD_OUT_TEMPLATES = {"plant": ("trailing_mix", "woody_shrub"), "light": ("bottle_set", "stacked_containers"),
                      "heavy": ("sleeved_cylinders", "table_frame")}
#: Share of objects built from a template (the rest from a hand-made design).
TEMPLATE_SHARE = 0.75
#: Indices per population seed: object seeds of different population seeds never meet.
SEED_STRIDE = 2**32
MAX_COUNT = SEED_STRIDE
MAX_SEED = 2**31


@dataclass
class PopulationObject(SynthObject):
    """A synthetic object of one split; its name says the split, so objects of different splits never share one."""

    split: str = "train"
    #: "template" (composed) or "design" (hand-made, materials redrawn)
    recipe: str = "template"

    @property
    def name(self) -> str:
        """Split, kind, design or template, and object seed."""
        return f"{self.split}-{self.kind}-{self.design}-{self.seed}"

    def metadata(self) -> dict:
        """:meth:`SynthObject.metadata` plus split and recipe."""
        meta = super().metadata()
        meta.update({"split": self.split, "recipe": self.recipe})
        return meta


def split_recipes(split: str, kind: str) -> tuple[list[str], list[str]]:
    """Sorted (designs, templates) a split draws objects of ``kind`` from."""
    _check_split(split)
    if kind not in KINDS:
        raise ValueError(f"kind: expected one of {KINDS}, got {kind!r}")
    held_designs, held_templates = set(HELD_OUT_DESIGNS[kind]), set(HELD_OUT_TEMPLATES[kind])
    if split == "test":
        return sorted(held_designs), sorted(held_templates)
    return sorted(set(DESIGNS[kind]) - held_designs), sorted(set(TEMPLATES[kind]) - held_templates)


def object_seed(split: str, index: int, seed: int = 0) -> int:
    """Seed of object ``index`` of a split: unique over splits, indices and population seeds."""
    return 3 * (int(seed) * SEED_STRIDE + int(index)) + SPLITS.index(split)


def stiffness_policy(split: str) -> StiffnessPolicy:
    """Train and validation never draw in the reserved band; test draws in it where a class reaches it."""
    _check_split(split)
    return StiffnessPolicy(held_out=split == "test")


@dataclass(frozen=True)
class MemberRecipe:
    """What object ``index`` of a split is, known without building it (cheap: no geometry)."""

    split: str
    kind: str
    recipe: str  # "template" or "design"
    design: str  # the template or hand-made design name
    seed: int  # the object seed

    @property
    def name(self) -> str:
        """The name the built object will have."""
        return f"{self.split}-{self.kind}-{self.design}-{self.seed}"


def member_recipe(split: str, index: int, seed: int = 0) -> MemberRecipe:
    """Kind, recipe and object seed of object ``index`` of the split's population for ``seed``."""
    kind = KINDS[index % len(KINDS)]
    s = object_seed(split, index, seed)
    rng = np.random.default_rng(np.random.SeedSequence([s, KINDS.index(kind), 0x909]))
    designs, templates = split_recipes(split, kind)
    if rng.uniform() < TEMPLATE_SHARE:
        return MemberRecipe(split, kind, "template", templates[int(rng.integers(len(templates)))], s)
    return MemberRecipe(split, kind, "design", designs[int(rng.integers(len(designs)))], s)


def build_member(split: str, index: int, seed: int = 0) -> PopulationObject:
    """Object ``index`` of the split's population for ``seed`` (what :func:`population` yields)."""
    return build_from_recipe(member_recipe(split, index, seed))


def build_from_recipe(r: MemberRecipe) -> PopulationObject:
    """The object a recipe describes; what a recording's metadata (split, kind, recipe, design, seed) rebuilds."""
    _check_split(r.split)
    if r.kind not in KINDS or r.recipe not in ("template", "design"):
        raise ValueError(f"recipe: unknown kind {r.kind!r} or recipe {r.recipe!r}")
    designs, templates = split_recipes(r.split, r.kind)
    if r.design not in (templates if r.recipe == "template" else designs):
        raise ValueError(f"recipe: {r.recipe} {r.design!r} is not one the {r.split} split draws {r.kind} objects from")
    split = r.split
    policy = stiffness_policy(split)
    if r.recipe == "template":
        parts, description, mass, friction = composed_parts(r.kind, r.design, r.seed, policy)
        obj = PopulationObject(r.kind, r.design, r.seed, parts, mass, friction, mounted=r.kind == "plant",
                               description=description, split=split, recipe=r.recipe)
        return _standing_on_table(obj)
    base = make_object(r.kind, r.seed, r.design)
    rng = np.random.default_rng(np.random.SeedSequence([r.seed, KINDS.index(r.kind), 0x3A7]))
    parts = jitter_materials(base.parts, rng, policy)
    mass, friction = jitter_mass_friction(r.kind, base.mass_kg, rng)
    obj = PopulationObject(r.kind, r.design, r.seed, parts, mass, friction, base.mounted, base.description,
                           split=split, recipe=r.recipe)
    if "bbox" in base.__dict__:  # same geometry: keep the bounds already ray-cast (a cached_property)
        obj.__dict__["bbox"] = base.__dict__["bbox"]
    return obj


def population(split: str, count: int, seed: int = 0) -> Iterator[PopulationObject]:
    """``count`` objects of ``split`` ("train", "validation", "test"), kinds in turn, built one at a time.

    Arguments are checked here, before the first object is built; the objects come from a generator,
    so ``count=10**9`` costs one object at a time.
    """
    _check_split(split)
    if isinstance(count, bool) or not isinstance(count, int | np.integer) or not 0 <= count <= MAX_COUNT:
        raise ValueError(f"count: expected an integer in [0, {MAX_COUNT}], got {count!r}")
    if isinstance(seed, bool) or not isinstance(seed, int | np.integer) or not 0 <= seed < MAX_SEED:
        raise ValueError(f"seed: expected an integer in [0, {MAX_SEED}), got {seed!r}")
    return (build_member(split, i, int(seed)) for i in range(int(count)))


def describe_population() -> dict:
    """Which designs, templates and parameter ranges each split uses (JSON-ready, for reports)."""
    splits = {}
    for split in SPLITS:
        kinds = {}
        for kind in KINDS:
            designs, templates = split_recipes(split, kind)
            kinds[kind] = {"designs": designs, "templates": templates}
        policy = stiffness_policy(split)
        band = [float(b) for b in policy.band]
        splits[split] = {
            "kinds": kinds,
            "seed_residue_mod_3": SPLITS.index(split),
            "stiffness": (f"log-uniform in [class / {policy.factor:g}, class * {policy.factor:g}], "
                          + (f"{policy.band_share:.0%} of band-reachable materials inside {band}" if policy.held_out
                             else f"never inside {band}")),
        }
    return {
        "splits": splits,
        "object_seed": f"3 * (seed * {SEED_STRIDE} + index) + split number ({', '.join(SPLITS)} = 0, 1, 2)",
        "kind_of_index": f"KINDS[index % {len(KINDS)}] = {list(KINDS)}",
        "template_share": TEMPLATE_SHARE,
        "reserved_stiffness_band_pa_per_m": [float(b) for b in RESERVED_STIFFNESS_BAND],
        "stiffness_jitter": STIFFNESS_JITTER,
        "mass_kg": {k: list(v) for k, v in MASS_KG.items()},
        "friction": {k: list(v) for k, v in FRICTION.items()},
        "max_parts": MAX_PARTS,
        "workspace_m": {"min": list(WORKSPACE_MIN), "max": list(WORKSPACE_MAX)},
    }


def _check_split(split: str) -> None:
    if split not in SPLITS:
        raise ValueError(f"split: expected one of {SPLITS}, got {split!r}")
