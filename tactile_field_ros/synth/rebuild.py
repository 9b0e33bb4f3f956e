# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The synthetic object a recording's (or a dataset sample's) metadata names, built again.

Fusion needs the object's geometry for sigma and the dataset builder renders its views, long after
the capture was planned and in another process; the metadata (:meth:`SynthObject.metadata`) is all
that travels. Hand-made designs are rebuilt by ``make_object``; objects of a population (their
metadata has ``split`` and ``recipe``) by the population's own recipe, materials included.
"""

from __future__ import annotations

from typing import Any

from tactile_field_ros.synth.objects import SynthObject, make_object
from tactile_field_ros.validation import ValidationError


def object_from_metadata(meta: dict[str, Any]) -> SynthObject:
    """The object of ``meta`` (keys kind, seed, design; split and recipe for population objects)."""
    for key in ("kind", "seed"):
        if key not in meta:
            raise ValidationError(f"metadata: missing {key!r}; not a recording of the synthetic world")
    seed = meta["seed"]
    if isinstance(seed, bool) or not isinstance(seed, int) or seed < 0:
        raise ValidationError(f"metadata: seed must be an integer >= 0, got {seed!r}")
    if "recipe" in meta or "split" in meta:
        from tactile_field_ros.synth.population import MemberRecipe, build_from_recipe

        try:
            recipe = MemberRecipe(str(meta["split"]), str(meta["kind"]), str(meta["recipe"]), str(meta["design"]),
                                  int(seed))
        except KeyError as exc:
            raise ValidationError(f"metadata: a population object needs {exc.args[0]!r}") from exc
        return build_from_recipe(recipe)
    try:
        return make_object(str(meta["kind"]), int(seed), meta.get("design"))
    except ValueError as exc:
        raise ValidationError(f"metadata: {exc}") from exc


__all__ = ["object_from_metadata"]
