# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Procedural objects: kinds, designs, seeding, SDF primitives and ground truth."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.synth import sdf
from tactile_field_ros.synth.ground_truth import part_tactile_levels, sigma, true_tactile_response
from tactile_field_ros.synth.objects import DESIGNS, make_object, make_objects
from tactile_field_ros.synth.tactile import PRESS_FORCE_N


@pytest.mark.parametrize("kind", ["plant", "light", "heavy"])
def test_each_kind_has_at_least_ten_designs_that_build_and_stand_on_the_table(kind):
    assert len(DESIGNS[kind]) >= 10
    for name in DESIGNS[kind]:
        obj = make_object(kind, 11, name)
        lo, hi = obj.bbox
        assert abs(lo[2]) < 1e-4, f"{obj.name} does not stand on z=0 (min z {lo[2]})"
        assert np.all(hi - lo > 0.01) and np.all(hi - lo < 0.8), f"{obj.name}: implausible size {hi - lo}"


def test_same_seed_same_object_and_other_seed_differs():
    pts = np.random.default_rng(0).uniform(-0.1, 0.2, (500, 3))
    a, b = make_object("plant", 7), make_object("plant", 7)
    assert a.design == b.design
    np.testing.assert_array_equal(a.sdf(pts), b.sdf(pts))
    c = make_object("plant", 8, a.design)
    assert not np.allclose(a.sdf(pts), c.sdf(pts))


def test_plants_have_rigid_pot_and_compliant_foliage_clusters():
    for name in DESIGNS["plant"]:
        obj = make_object("plant", 2, name)
        roles = {p.role for p in obj.parts}
        assert {"pot", "soil", "foliage"} <= roles, f"{name}: roles {roles}"
        pot = max(p.material.stiffness for p in obj.parts if p.role == "pot")
        foliage = max(p.material.stiffness for p in obj.parts if p.role == "foliage")
        assert foliage < pot / 100
        assert obj.mounted


def test_light_objects_slide_before_the_press_force_and_heavy_ones_do_not():
    for name in DESIGNS["light"]:
        assert make_object("light", 4, name).force_cap_n < PRESS_FORCE_N / 2
    for name in DESIGNS["heavy"]:
        assert make_object("heavy", 4, name).force_cap_n > PRESS_FORCE_N


def test_make_objects_cycles_kinds_and_designs():
    objs = make_objects(6, "all", seed=3)
    assert [o.kind for o in objs] == ["plant", "light", "heavy"] * 2
    assert len({o.name for o in objs}) == 6
    assert len({o.design for o in make_objects(10, "light", 0)}) == 10


def test_bad_arguments_are_refused_with_their_name():
    with pytest.raises(ValueError, match="kind"):
        make_object("tree", 0)
    with pytest.raises(ValueError, match="seed"):
        make_object("plant", -1)
    with pytest.raises(ValueError, match="design"):
        make_object("plant", 0, "mug")


def test_primitives_match_their_closed_form_distances():
    rng = np.random.default_rng(1)
    p = rng.uniform(-0.2, 0.2, (2000, 3))
    np.testing.assert_allclose(sdf.Sphere(0.05).sdf(p), np.linalg.norm(p, axis=1) - 0.05)
    # axis-aligned box: outside distance is the distance to the clamped point
    half = np.array([0.03, 0.05, 0.02])
    box = sdf.Box(tuple(half)).sdf(p)
    outside = np.any(np.abs(p) > half, axis=1)
    clamped = np.clip(p, -half, half)
    np.testing.assert_allclose(box[outside], np.linalg.norm(p - clamped, axis=1)[outside], atol=1e-12)
    assert np.all(box[~outside] <= 0)
    # a frustum with equal radii is a cylinder
    np.testing.assert_allclose(sdf.Frustum(0.04, 0.03, 0.03).sdf(p), sdf.Cylinder(0.03, 0.04).sdf(p), atol=1e-12)
    # a torus point on the tube centre circle is inside by the tube radius
    ring = np.array([[0.1, 0.0, 0.0], [0.0, -0.1, 0.0]])
    np.testing.assert_allclose(sdf.Torus(0.1, 0.01).sdf(ring), -0.01)


def test_culled_union_equals_plain_minimum():
    rng = np.random.default_rng(2)
    children = [sdf.Placed(sdf.Sphere(float(r)), c) for r, c in zip(rng.uniform(0.005, 0.02, 20),
                                                                     rng.uniform(-0.1, 0.1, (20, 3)))]
    p = rng.uniform(-0.15, 0.15, (3000, 3))
    plain = np.min([c.sdf(p) for c in children], axis=0)
    np.testing.assert_allclose(sdf.Union(children).sdf(p), plain, atol=1e-12)


def test_sigma_is_positive_exactly_inside_and_bounding_sphere_holds_the_shape():
    obj = make_object("light", 1, "mug")
    lo, hi = obj.bbox
    pts = np.random.default_rng(3).uniform(lo - 0.01, hi + 0.01, (4000, 3))
    d = obj.sdf(pts)
    s = sigma(obj, pts)
    assert np.all((s > 0) == (d < 0))
    assert np.any(s > 0) and np.any(s == 0)
    inside = pts[d < 0]
    assert np.all(inside >= lo - 1e-3) and np.all(inside <= hi + 1e-3)


def test_true_tactile_field_orders_parts_as_the_paper_describes():
    plant = make_object("plant", 5, "rosette")
    levels = dict(zip([p.role for p in plant.parts], part_tactile_levels(plant)))
    by_role = {}
    for part, level in zip(plant.parts, part_tactile_levels(plant)):
        by_role.setdefault(part.role, []).append(level)
    assert max(by_role["foliage"]) < min(by_role["pot"])
    assert levels["rim"] > 0.5
    mug = make_object("light", 5, "mug")
    mug_levels = {p.name: lv for p, lv in zip(mug.parts, part_tactile_levels(mug))}
    assert mug_levels["rim"] > mug_levels["body"] and mug_levels["handle"] > mug_levels["body"]
    outside = np.array([[1.0, 1.0, 1.0]])
    assert true_tactile_response(plant, outside)[0] == 0.0
    pot_wall = np.array([[0.0, 0.0, 0.001]])  # the pot floor
    assert true_tactile_response(plant, pot_wall)[0] == pytest.approx(by_role["pot"][0])


def test_true_field_grid_covers_the_object_with_part_levels():
    from tactile_field_ros.synth.ground_truth import true_field_grid

    obj = make_object("heavy", 2, "toolbox")
    grid = true_field_grid(obj, (12, 10, 14))
    assert grid.shape == (12, 10, 14) and grid.frame_id == "object"
    inside = obj.sdf(grid.centres()) < 0
    values = grid.values.ravel()
    assert np.all(values[~inside] == 0) and np.all(values[inside] > 0)
    levels = part_tactile_levels(obj)
    for v in np.unique(values[inside]):
        assert np.isclose(levels, v, atol=1e-6).any()
