# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Object populations: determinism, disjoint splits, the reserved band, validity, variety, laziness, errors."""

from __future__ import annotations

import inspect

import numpy as np
import pytest

from tactile_field_ros.synth.capture import CaptureConfig, plan_capture
from tactile_field_ros.synth.ground_truth import part_tactile_levels
from tactile_field_ros.synth.objects import DESIGNS, KINDS, make_object
from tactile_field_ros.synth.objects.composed import (
    MAX_PARTS,
    TEMPLATES,
    WORKSPACE_MAX,
    WORKSPACE_MIN,
    composed_parts,
    make_composed,
)
from tactile_field_ros.synth.objects.variation import (
    FRICTION,
    MASS_KG,
    RESERVED_STIFFNESS_BAND,
    STIFFNESS_JITTER,
    StiffnessPolicy,
    in_reserved_band,
)
from tactile_field_ros.synth.population import (
    HELD_OUT_DESIGNS,
    HELD_OUT_TEMPLATES,
    MAX_COUNT,
    MAX_SEED,
    SPLITS,
    build_member,
    describe_population,
    member_recipe,
    population,
    split_recipes,
    stiffness_policy,
)
from tactile_field_ros.synth.tactile import PRESS_FORCE_N, STIFFNESS

PROBE = np.abs(np.random.default_rng(7).uniform(-0.15, 0.3, (50, 3))) * np.array([1.0, -1.0, 1.0])


@pytest.fixture(scope="module")
def members():
    """The first six objects of every split (two of each kind), built once."""
    return {split: list(population(split, 6)) for split in SPLITS}


def _parts_fingerprint(parts):
    """Names, roles, materials and every part's distances at fixed points (nodes compare by identity)."""
    return [(p.name, p.role, p.material, p.node.sdf(PROBE).tolist()) for p in parts]


def _fingerprint(obj):
    return _parts_fingerprint(obj.parts), obj.mass_kg, obj.friction, obj.description


def test_hand_made_designs_still_build_the_objects_they_built_before():
    pts = np.random.default_rng(123).uniform(-0.15, 0.3, (50, 3))
    pts[:, 2] = np.abs(pts[:, 2])
    # recorded from make_object before the population modules existed
    expected = [("plant", 3, None, "succulent", ["pot", "soil", "rosette_0", "rosette_1"], 1.5, 5.68207289),
                ("light", 5, None, "tray", ["base", "border"], 0.166042303, 7.165752827),
                ("heavy", 7, None, "bricks", ["bricks"], 7.5, 5.238045424),
                ("light", 2, "mug", "mug", ["body", "rim", "handle"], 0.385862432, 8.004164434),
                ("heavy", 0, "dutch_oven", "dutch_oven", ["pot", "lid", "knob", "handles"], 6.280309362, 3.846838021),
                ("plant", 1, "fern", "fern", ["pot", "rim", "soil"] + [f"frond_{i}" for i in range(6)], 1.5,
                 4.77529064)]
    for kind, seed, design, name, parts, mass, sdf_sum in expected:
        obj = make_object(kind, seed, design)
        assert (obj.design, [p.name for p in obj.parts]) == (name, parts)
        assert obj.mass_kg == pytest.approx(mass, abs=1e-9)
        assert float(obj.sdf(pts).sum()) == pytest.approx(sdf_sum, abs=1e-7)


def test_same_arguments_build_identical_objects_and_other_seeds_differ(members):
    for split in SPLITS:
        again = build_member(split, 1)
        first = members[split][1]
        assert again.name == first.name
        assert _fingerprint(again) == _fingerprint(first)
    other = build_member("train", 1, seed=1)
    assert other.seed != members["train"][1].seed
    a, b = composed_parts("light", "caddy", 5), composed_parts("light", "caddy", 5)
    assert _parts_fingerprint(a[0]) == _parts_fingerprint(b[0]) and a[1:] == b[1:]
    assert _parts_fingerprint(a[0]) != _parts_fingerprint(composed_parts("light", "caddy", 6)[0])


def test_splits_never_share_a_seed_or_a_name_and_test_recipes_are_reserved():
    seen = {}
    for split in SPLITS:
        recipes = [member_recipe(split, i, seed) for seed in (0, 3) for i in range(1500)]
        seen[split] = recipes
        assert len({r.name for r in recipes}) == len(recipes)
        assert all(r.name.startswith(f"{split}-") for r in recipes)
    for a in SPLITS:
        for b in SPLITS:
            if a < b:
                assert not {r.seed for r in seen[a]} & {r.seed for r in seen[b]}
                assert not {r.name for r in seen[a]} & {r.name for r in seen[b]}
                assert not {(r.design, r.seed) for r in seen[a]} & {(r.design, r.seed) for r in seen[b]}
    held = {(k, d) for k in KINDS for d in HELD_OUT_DESIGNS[k] + HELD_OUT_TEMPLATES[k]}
    assert all((r.kind, r.design) in held for r in seen["test"])
    for split in ("train", "validation"):
        assert not {(r.kind, r.design) for r in seen[split]} & held
    # train and validation draw from the same recipes, and every recipe of a split turns up
    for kind in KINDS:
        used = {split: {r.design for r in seen[split] if r.kind == kind} for split in SPLITS}
        assert used["train"] == used["validation"] == set(sum(split_recipes("train", kind), []))
        assert used["test"] == set(HELD_OUT_DESIGNS[kind] + HELD_OUT_TEMPLATES[kind])


def test_reserved_stiffness_band_is_never_drawn_for_training_and_is_drawn_for_the_test():
    assert not any(in_reserved_band(v) for v in STIFFNESS.values())
    rng = np.random.default_rng(0)
    train, held = StiffnessPolicy(), StiffnessPolicy(held_out=True)
    for cls, nominal in STIFFNESS.items():
        draws = np.array([train.draw(rng, nominal) for _ in range(3000)])
        assert not any(in_reserved_band(v) for v in draws), cls
        assert draws.min() >= nominal / STIFFNESS_JITTER * (1 - 1e-12)
        assert draws.max() <= nominal * STIFFNESS_JITTER * (1 + 1e-12)
        assert draws.max() / draws.min() > 2.5  # the x2 jitter spans 4x; the band takes at most 1.5x of it
        test_draws = np.array([held.draw(rng, nominal) for _ in range(600)])
        reachable = nominal / STIFFNESS_JITTER < RESERVED_STIFFNESS_BAND[1] and \
            nominal * STIFFNESS_JITTER > RESERVED_STIFFNESS_BAND[0]
        share = np.mean([in_reserved_band(v) for v in test_draws])
        assert (share > 0.4) if reachable else (share == 0.0), (cls, share)
    # and on whole objects: training parts avoid the band, held-out parts land in it
    for split in SPLITS:
        templates = split_recipes(split, "plant")[1]
        k = [p.material.stiffness for t in templates for seed in range(8)
             for p in composed_parts("plant", t, seed, stiffness_policy(split))[0]]
        share = np.mean([in_reserved_band(v) for v in k])
        assert (share > 0.1) if split == "test" else (share == 0.0), (split, share)


def _check_valid(obj):
    lo, hi = obj.bbox
    assert 1 <= len(obj.parts), obj.name
    assert abs(lo[2]) < 1e-4, f"{obj.name} does not stand on z=0 (min z {lo[2]})"
    assert np.all(lo >= np.array(WORKSPACE_MIN) - 1e-4) and np.all(hi <= np.array(WORKSPACE_MAX) + 1e-4), \
        f"{obj.name}: bbox {lo}..{hi} leaves the workspace"
    assert np.all(hi - lo > 0.01)
    stiff = np.array([p.material.stiffness for p in obj.parts])
    assert np.all(np.isfinite(stiff)) and np.all(stiff > 0)
    if obj.mounted:
        assert obj.kind == "plant"
    else:
        m_lo, m_hi = MASS_KG[obj.kind]
        f_lo, f_hi = FRICTION[obj.kind]
        assert m_lo <= obj.mass_kg <= m_hi and f_lo <= obj.friction <= f_hi
        assert (obj.force_cap_n < PRESS_FORCE_N / 2) if obj.kind == "light" else (obj.force_cap_n > PRESS_FORCE_N)


def test_every_template_and_population_member_is_a_valid_object(members):
    for kind in KINDS:
        for template in TEMPLATES[kind]:
            split = "test" if template in HELD_OUT_TEMPLATES[kind] else "train"
            obj = make_composed(kind, template, 17, stiffness_policy(split))
            _check_valid(obj)
            assert len(obj.parts) <= MAX_PARTS
    for split, objs in members.items():
        assert [o.kind for o in objs] == list(KINDS) * 2
        for obj in objs:
            _check_valid(obj)
            assert obj.name.startswith(f"{split}-") and obj.metadata()["split"] == split
            assert obj.name == member_recipe(split, objs.index(obj)).name
            if split != "test":
                assert not any(in_reserved_band(p.material.stiffness) for p in obj.parts), obj.name


def test_train_population_is_varied():
    recipes = [member_recipe("train", i) for i in range(60)]
    assert len({r.design for r in recipes}) >= 15
    assert {r.recipe for r in recipes} == {"template", "design"}
    counts, stiffness, masses = set(), [], []
    for r in recipes:
        if r.recipe != "template":
            continue
        parts, _, mass, _ = composed_parts(r.kind, r.design, r.seed, stiffness_policy("train"))
        counts.add(len(parts))
        stiffness += [p.material.stiffness for p in parts]
        masses.append(mass)
        assert len({p.name for p in parts}) == len(parts)
    assert len(counts) >= 6
    assert len(set(stiffness)) > 0.5 * len(stiffness)  # jittered: hardly two parts share a value
    assert max(stiffness) / min(stiffness) > 1e4
    assert len(set(masses)) > 10


def test_population_is_a_lazy_generator_and_follows_its_index():
    gen = population("validation", 10**9)
    assert inspect.isgenerator(gen)
    first = next(gen)
    assert first.name == member_recipe("validation", 0).name
    assert list(population("train", 0)) == []


@pytest.mark.parametrize(("args", "word"), [
    (("training", 3), "split"), ((None, 3), "split"),
    (("train", -1), "count"), (("train", 1.5), "count"), (("train", True), "count"),
    (("train", MAX_COUNT + 1), "count"),
    (("train", 3, -1), "seed"), (("train", 3, MAX_SEED), "seed"), (("train", 3, "0"), "seed"),
])
def test_bad_arguments_are_refused_at_the_call_with_their_name(args, word):
    with pytest.raises(ValueError, match=word):
        population(*args)


def test_composed_arguments_are_checked():
    with pytest.raises(ValueError, match="kind"):
        composed_parts("tree", "caddy", 0)
    with pytest.raises(ValueError, match="template"):
        composed_parts("light", "foliage_mix", 0)
    with pytest.raises(ValueError, match="seed"):
        composed_parts("light", "caddy", -3)


def test_description_names_every_split_recipe_and_templates_never_shadow_designs():
    info = describe_population()
    assert set(info["splits"]) == set(SPLITS)
    for kind in KINDS:
        assert not set(TEMPLATES[kind]) & set(DESIGNS[kind])
        train = info["splits"]["train"]["kinds"][kind]
        test = info["splits"]["test"]["kinds"][kind]
        assert set(train["designs"]) | set(test["designs"]) == set(DESIGNS[kind])
        assert set(train["templates"]) | set(test["templates"]) == set(TEMPLATES[kind])
        assert info["splits"]["validation"]["kinds"][kind] == train


def test_composed_objects_go_through_the_capture_simulator_and_are_touched(members):
    cfg = CaptureConfig(views=2, gelsight_frames=100, image_width=64, image_height=48)
    for obj in members["test"][:3]:  # one of each kind, held-out recipes
        plan = plan_capture(obj, cfg)
        assert len(plan.presses) == round(100 / cfg.press.frames_per_press)
        peaks = np.array([p.forces.max() for p in plan.presses])
        assert np.all(peaks > 0), f"{obj.name}: presses without contact {peaks}"
        assert peaks.max() <= min(cfg.press.press_force_n, obj.force_cap_n) + 1e-6
        levels = part_tactile_levels(obj, presses_per_part=2)
        assert levels.shape == (len(obj.parts),) and np.all((levels >= 0) & (levels <= 1))
