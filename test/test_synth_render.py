# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Camera renders: pinhole geometry, depth against independent ray casts, REP-103 poses, sweeps."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.geometry import Pose, look_at
from tactile_field_ros.synth.camera_sweep import capture_views, evaluation_views
from tactile_field_ros.synth.objects import make_object
from tactile_field_ros.synth.objects.base import SynthObject
from tactile_field_ros.synth.render import RenderConfig, d435_intrinsics, render_view
from tactile_field_ros.synth.sdf import Placed, Sphere
from tactile_field_ros.synth.tactile import Part, material


def _ball(radius: float = 0.05) -> SynthObject:
    mat = material("ceramic", (0.8, 0.2, 0.2), "rigid")
    return SynthObject("heavy", "ball", 0, [Part("ball", "body", Placed(Sphere(radius), (0.0, 0.0, radius)), mat)],
                       5.0, 0.5, False)


def test_d435_intrinsics_and_training_resolution():
    full = d435_intrinsics()
    assert (full.width, full.height, full.fx, full.fy, full.cx, full.cy) == (640, 480, 615.0, 615.0, 320.0, 240.0)
    small = d435_intrinsics(128, 128)
    assert (small.width, small.height) == (128, 128)
    assert small.fx == pytest.approx(615.0 * 128 / 640) and small.fy == pytest.approx(615.0 * 128 / 480)


def test_sphere_depth_and_silhouette_match_analytic_ray_sphere_intersection():
    radius = 0.05
    obj = _ball(radius)
    intr = d435_intrinsics(80, 60)
    cam = look_at(np.array([0.35, -0.2, 0.25]), np.array([0.0, 0.0, radius]))
    res = render_view(obj, intr, cam, Pose.identity(), RenderConfig(noise_std=0.0))
    # independent: analytic intersection of each pixel ray with the sphere, in the optical frame
    v, u = np.mgrid[0:intr.height, 0:intr.width]
    d = np.stack([(u - intr.cx) / intr.fx, (v - intr.cy) / intr.fy, np.ones_like(u, dtype=float)], -1).reshape(-1, 3)
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    centre_cam = cam.inverse().transform_points(np.array([[0.0, 0.0, radius]]))[0]
    b = d @ centre_cam
    disc = b * b - (centre_cam @ centre_cam - radius**2)
    t = b - np.sqrt(np.maximum(disc, 0.0))
    expected_hit = (disc > 0).reshape(intr.height, intr.width)
    expected_depth = np.where(disc > 0, t * d[:, 2], np.inf).reshape(intr.height, intr.width)
    # pixels whose ray grazes the rim within a hair may differ; everything else must agree
    rim = np.sqrt(np.abs(disc)).reshape(intr.height, intr.width) < 2e-3
    agree = (res.silhouette == expected_hit) | rim
    assert agree.all()
    both = res.silhouette & expected_hit
    assert both.sum() > 200
    # off the rim the hit distance is exact to the hit tolerance; near it a ray meets the surface at a
    # grazing angle, so check the point lies on the sphere instead
    cos_incidence = (np.sqrt(np.maximum(disc, 0.0)) / radius).reshape(intr.height, intr.width)
    head_on = both & (cos_incidence > 0.3)
    np.testing.assert_allclose(res.depth[head_on], expected_depth[head_on], atol=2e-5)
    rows, cols = np.nonzero(both)
    z = res.depth[rows, cols]
    pts = np.stack([(cols - intr.cx) / intr.fx * z, (rows - intr.cy) / intr.fy * z, z], axis=1)
    assert np.abs(np.linalg.norm(pts - centre_cam, axis=1) - radius).max() < 1e-5
    assert np.all(np.isinf(res.depth[~res.silhouette]))


def test_known_surface_points_project_where_the_renderer_draws_them():
    obj = make_object("light", 3, "mug")
    home = Pose(np.array([0.4, 0.1, 0.0]), np.array([0.0, 0.0, np.sin(0.3), np.cos(0.3)]))
    intr = d435_intrinsics(96, 72)
    cam = capture_views(obj, home, intr, 70)[10]
    res = render_view(obj, intr, cam, home)
    # back-project drawn pixels to 3D, check they lie on the object's surface and re-project to themselves
    rows, cols = np.nonzero(res.silhouette)
    z = res.depth[rows, cols]
    pts_cam = np.stack([(cols - intr.cx) / intr.fx * z, (rows - intr.cy) / intr.fy * z, z], axis=1)
    pts_obj = home.inverse().transform_points(cam.transform_points(pts_cam))
    assert np.abs(obj.sdf(pts_obj)).max() < 1e-4
    assert np.median(np.abs(obj.sdf(pts_obj))) < 1e-5
    # forward: surface points seen from the camera project to their pixel with the pinhole formula
    back = cam.inverse().transform_points(home.transform_points(pts_obj))
    u = intr.fx * back[:, 0] / back[:, 2] + intr.cx
    v = intr.fy * back[:, 1] / back[:, 2] + intr.cy
    np.testing.assert_allclose(u, cols, atol=1e-6)
    np.testing.assert_allclose(v, rows, atol=1e-6)


def test_optical_frame_follows_rep103_world_up_is_image_up():
    obj = _ball(0.03)
    intr = d435_intrinsics(64, 48)
    cam = look_at(np.array([0.5, 0.0, 0.03]), np.array([0.0, 0.0, 0.03]))  # level, looking along -x
    assert np.allclose(cam.rotation.as_matrix()[:, 2], [-1.0, 0.0, 0.0])  # z forward
    assert np.allclose(cam.rotation.as_matrix()[:, 1], [0.0, 0.0, -1.0])  # y down
    assert np.allclose(cam.rotation.as_matrix()[:, 0], [0.0, 1.0, 0.0])  # x right: facing -x, +y is on the right
    up = Pose(np.array([0.0, 0.0, 0.05]), np.array([0.0, 0.0, 0.0, 1.0]))  # the ball raised by 5 cm
    rows0 = np.nonzero(render_view(obj, intr, cam, Pose.identity()).silhouette)[0].mean()
    rows1 = np.nonzero(render_view(obj, intr, cam, up).silhouette)[0].mean()
    assert rows1 < rows0 - 2  # higher in the world = smaller row index
    left = Pose(np.array([0.0, -0.05, 0.0]), np.array([0.0, 0.0, 0.0, 1.0]))  # world -y is camera left here
    cols0 = np.nonzero(render_view(obj, intr, cam, Pose.identity()).silhouette)[1].mean()
    cols1 = np.nonzero(render_view(obj, intr, cam, left).silhouette)[1].mean()
    assert cols1 < cols0 - 2


def test_capture_and_evaluation_sweeps_look_at_the_object():
    obj = make_object("plant", 1, "cactus")
    intr = d435_intrinsics()
    home = Pose.identity()
    lo, hi = obj.bbox
    centre = (lo + hi) / 2
    for views, count in ((capture_views(obj, home, intr), 70), (evaluation_views(obj, home, intr), 120)):
        assert len(views) == count
        for pose in views:
            to_centre = centre - pose.position
            z_axis = pose.rotation.as_matrix()[:, 2]
            assert np.dot(z_axis, to_centre / np.linalg.norm(to_centre)) > 0.9999
            assert pose.position[2] > 0  # above the table
    # the whole object fits in a capture view
    res = render_view(obj, d435_intrinsics(64, 48), capture_views(obj, home, d435_intrinsics(64, 48))[0], home)
    assert res.silhouette.any()
    assert not (res.silhouette[0].any() or res.silhouette[-1].any() or res.silhouette[:, 0].any()
                or res.silhouette[:, -1].any())


def test_noise_is_seeded_and_optional():
    obj = _ball()
    intr = d435_intrinsics(32, 24)
    cam = look_at(np.array([0.3, 0.0, 0.2]), np.array([0.0, 0.0, 0.05]))
    a = render_view(obj, intr, cam, Pose.identity(), rng=np.random.default_rng(4)).rgb
    b = render_view(obj, intr, cam, Pose.identity(), rng=np.random.default_rng(4)).rgb
    clean = render_view(obj, intr, cam, Pose.identity()).rgb
    np.testing.assert_array_equal(a, b)
    assert a.dtype == np.uint8 and a.shape == (24, 32, 3)
    assert np.abs(a.astype(int) - clean).mean() > 0.5
