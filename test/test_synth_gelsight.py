# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""GelSight Mini simulator and press physics: geometry, calibration ball, contact, caps and rims."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.geometry import Pose
from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.synth.gelsight_sim import (
    FINE_COLS,
    FINE_ROWS,
    TactileImager,
    ball_height_map,
    calibration_press,
    force_at,
    plane_for_force,
    pressure_at,
    skin_pressure,
)
from tactile_field_ros.synth.objects import make_object
from tactile_field_ros.synth.press import PressConfig, plan_press, sample_press_points
from tactile_field_ros.synth.tactile import GEL_STIFFNESS, P_MAX, PRESS_FORCE_N


def test_skin_grid_geometry():
    pts = mini.skin_grid_points()
    assert pts.shape == (24 * 32, 3)
    assert np.all(pts[:, 2] == 0.0)
    # row-major: index r*32+c; x grows along columns, y along rows, cells tile the sensing area
    assert pts[1, 0] > pts[0, 0] and pts[1, 1] == pts[0, 1]
    assert pts[32, 1] > pts[0, 1] and pts[32, 0] == pts[0, 0]
    assert pts[:, 0].min() == pytest.approx(-mini.SENSING_WIDTH_M / 2 + mini.SENSING_WIDTH_M / 64)
    assert pts[:, 1].max() == pytest.approx(mini.SENSING_HEIGHT_M / 2 - mini.SENSING_HEIGHT_M / 48)
    assert mini.cell_area_m2() * 24 * 32 == pytest.approx(mini.SENSING_WIDTH_M * mini.SENSING_HEIGHT_M)


def test_calibration_ball_contact_radius_and_pressure_follow_the_geometry():
    radius, depth = 0.003, 0.0006
    hmap = ball_height_map(radius, depth)
    p = pressure_at(hmap, 0.0)
    grid = mini.skin_grid_points(FINE_ROWS, FINE_COLS)
    r = np.hypot(grid[:, 0], grid[:, 1]).reshape(FINE_ROWS, FINE_COLS)
    contact_r = np.sqrt(2 * radius * depth - depth**2)  # chord of the ball at the gel plane
    assert np.all(p[r < contact_r * 0.95] > 0) and np.all(p[r > contact_r * 1.05] == 0)
    assert p.max() == pytest.approx(GEL_STIFFNESS * depth, rel=0.01)  # rigid ball: the gel takes it all
    s = skin_pressure(p)
    assert s.shape == (24, 32) and s.dtype == np.float32 and 0 < s.max() <= 1


def test_tactile_image_reference_frame_and_contact_shading():
    imager = TactileImager()
    ref = imager.image(None, None)
    assert ref.shape == (240, 320, 3) and ref.dtype == np.uint8
    hmap = ball_height_map(0.003, 0.0006)
    img = imager.image(pressure_at(hmap, 0.0) / GEL_STIFFNESS, None).astype(int)
    diff = np.abs(img - ref.astype(int)).sum(axis=2)
    centre_ring = diff[100:140, 140:180]
    assert centre_ring.max() > 40  # the ball's slopes light up
    assert diff[:40, :40].max() == 0  # far from contact the image is the reference
    # the three lights shade opposite slopes differently: left and right of the dent differ in colour
    left, right = img[120, 140], img[120, 180]
    assert np.abs(left - right).max() > 10
    noisy = TactileImager().image(None, np.random.default_rng(0))
    assert 1.0 < np.abs(noisy.astype(int) - ref).mean() < 6.0


def test_plane_for_force_is_exact():
    hmap = ball_height_map(0.004, 0.0)
    for force in (0.5, 2.0, 7.0):
        plane = plane_for_force(hmap, force, 0.01)
        assert force_at(hmap, plane) == pytest.approx(force, rel=1e-9)
    assert plane_for_force(hmap, 1e6, 0.002) == 0.002


def _presses(kind: str, design: str, n: int = 24, seed: int = 0):
    obj = make_object(kind, seed, design)
    rng = np.random.default_rng(seed)
    pts, normals, parts = sample_press_points(obj, n, rng)
    plans = [plan_press(obj, pts[i], normals[i], int(parts[i]), float(rng.uniform(0, 6.3)), Pose.identity(),
                        PressConfig()) for i in range(n)]
    return obj, [p for p in plans if p is not None]


def test_pressure_only_where_the_gel_touches_the_object():
    obj, plans = _presses("light", "mug", 12)
    skin = mini.skin_grid_points(FINE_ROWS, FINE_COLS)
    for plan in plans:
        for k in range(len(plan.planes)):
            fine = plan.fine_pressure(k).ravel()
            # independent check: where is the undeformed gel plane point inside the object?
            pts = plan.sensor_in_object(k).transform_points(skin)
            d = obj.sdf(pts)
            assert np.all(d[fine > 1.0] < 2e-5)  # pressed cells are inside (or on) the surface
            assert np.all(fine[d > 2e-5] == 0.0)  # cells clear of the object feel nothing
        assert plan.fine_pressure(0).max() == 0.0  # approach frames are no-contact frames


def test_foliage_pressure_below_pot_pressure_at_the_same_indentation():
    plant = make_object("plant", 1, "rosette")
    pot = next(p for p in plant.parts if p.role == "pot")
    leaf = next(p for p in plant.parts if p.role == "foliage")
    depths = np.linspace(1e-4, 3e-3, 10)
    assert np.all(leaf.pressure(depths) < pot.pressure(depths) / 10)
    # and in simulated presses: per gel cell, pressure over indentation on leaves stays far below the pot's,
    # and leaves under the pad never reach the pressure the pot takes
    obj, plans = _presses("plant", "rosette", 40, seed=1)
    roles = np.array([p.role for p in obj.parts])
    ratio: dict[str, list[np.ndarray]] = {"foliage": [], "pot": []}
    level: dict[str, list[np.ndarray]] = {"foliage": [], "pot": []}
    for plan in plans:
        k = int(np.argmax(plan.forces))
        fine = plan.fine_pressure(k)
        depth = plan.planes[k] - plan.hmap.height
        touched = fine > 0
        for role in ratio:
            sel = touched & (plan.hmap.part >= 0) & (roles[np.maximum(plan.hmap.part, 0)] == role)
            ratio[role].append(fine[sel] / depth[sel])
            level[role].append(fine[sel])
    foliage_ratio, pot_ratio = np.concatenate(ratio["foliage"]), np.concatenate(ratio["pot"])
    assert foliage_ratio.size > 100 and pot_ratio.size > 100
    assert foliage_ratio.max() < pot_ratio.min() / 10
    assert np.percentile(np.concatenate(level["foliage"]), 95) < np.median(np.concatenate(level["pot"]))


def test_light_object_force_is_capped_and_it_slides_while_rims_stay_above_the_cap():
    obj, plans = _presses("light", "basket", 40, seed=2)
    cap = obj.force_cap_n
    pad = mini.SENSING_WIDTH_M * mini.SENSING_HEIGHT_M
    cap_pressure = cap / pad / P_MAX  # the normalized mean pressure of the cap force on the full pad
    rim_means = []
    for plan in plans:
        assert plan.forces.max() <= cap * (1 + 1e-6)
        role = obj.parts[plan.part].role
        s = skin_pressure(plan.fine_pressure(int(np.argmax(plan.forces))))
        if role in ("rim", "handle") and np.any(s > 0):
            rim_means.append(float(s[s > 0].mean()))
    assert any(p.slides.max() > 0 for p in plans)  # the basket moved in some presses
    assert rim_means and min(rim_means) > 2 * cap_pressure


def test_heavy_object_takes_the_full_press_force_without_moving():
    obj, plans = _presses("heavy", "toolbox", 10)
    for plan in plans:
        assert plan.forces.max() == pytest.approx(PRESS_FORCE_N, rel=0.05)
        assert plan.slides.max() == 0.0


def test_calibration_press_images_encode_the_ball_geometry():
    shallow = calibration_press(0.003, 0.0003)
    deep = calibration_press(0.003, 0.0009)
    ref = TactileImager().image(None, None).astype(int)
    assert np.abs(deep.image.astype(int) - ref).sum() > np.abs(shallow.image.astype(int) - ref).sum()
    assert deep.gel_compression.max() == pytest.approx(0.0009, rel=0.02)
    assert deep.pressure.max() > shallow.pressure.max()
    with pytest.raises(ValueError, match="depth"):
        calibration_press(0.003, 0.004)
