# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Unit-cube normalization, density grids and the voxelized ground-truth field."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.fusion import (
    DensityGrid,
    build_ground_truth_field,
    load_density_grid,
    normalize_to_unit_cube,
    save_density_grid,
    tactile_field,
    voxel_centres,
)
from tactile_field_ros.types import TactileCloud, ValidationError, VoxelGrid


def test_voxel_centres_follow_the_grid_convention():
    c = voxel_centres((2, 4, 5)).reshape(2, 4, 5, 3)
    np.testing.assert_allclose(c[1, 2, 3], [-1 + 1.5 * 1.0, -1 + 2.5 * 0.5, -1 + 3.5 * 0.4])
    np.testing.assert_allclose(c.reshape(-1, 3), VoxelGrid.unit_cube(np.zeros((2, 4, 5))).centres())


def test_normalization_is_uniform_about_the_box_centre():
    pts = np.array([[0.0, 0.0, 0.0], [0.4, 0.1, 0.2], [0.2, 0.05, 0.1]])
    out, tf = normalize_to_unit_cube(pts, pts.min(axis=0), pts.max(axis=0))
    np.testing.assert_allclose(out, [[-1, -0.25, -0.5], [1, 0.25, 0.5], [0, 0, 0]])
    np.testing.assert_allclose(tf.to_metric(out), pts)
    lo, hi = tf.metric_bounds
    np.testing.assert_allclose(lo, [0.0, -0.15, -0.1])
    np.testing.assert_allclose(hi, [0.4, 0.25, 0.3])
    with pytest.raises(ValidationError, match="single point"):
        normalize_to_unit_cube(pts, np.zeros(3), np.zeros(3))


def sphere_density(radius_m=0.1, centre=(0.5, 0.0, 0.2), n=32):
    lo = np.asarray(centre) - 0.15
    hi = np.asarray(centre) + 0.15
    axes = [lo[a] + (np.arange(n) + 0.5) * (hi[a] - lo[a]) / n for a in range(3)]
    c = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1)
    dens = np.where(np.linalg.norm(c - centre, axis=-1) <= radius_m, 50.0, 0.0)
    return DensityGrid(dens, lo, hi)


def test_density_grid_file_round_trip_and_sampling(tmp_path):
    grid = sphere_density()
    path = save_density_grid(tmp_path / "sigma.npz", grid)
    back = load_density_grid(path)
    np.testing.assert_array_equal(back.density, grid.density)
    vals = back(np.array([[0.5, 0.0, 0.2], [0.5, 0.0, 0.45], [2.0, 2.0, 2.0]]))
    assert vals[0] == pytest.approx(50.0) and vals[1] == 0.0 and vals[2] == 0.0
    np.savez(tmp_path / "bad.npz", density=np.ones((2, 2, 2)))
    with pytest.raises(ValidationError, match="bounds_min"):
        load_density_grid(tmp_path / "bad.npz")
    with pytest.raises(ValidationError, match=">= 0"):
        DensityGrid(-np.ones((2, 2, 2)), np.zeros(3), np.ones(3))


def test_ground_truth_field_from_cloud_and_density():
    sigma = sphere_density()
    rng = np.random.default_rng(0)
    u = rng.normal(size=(3000, 3))
    u /= np.linalg.norm(u, axis=1, keepdims=True)
    pts = np.array([0.5, 0.0, 0.2]) + 0.1 * u
    s = np.where(u[:, 2] > 0.5, 0.8, 0.0).astype(np.float32)  # only the top was pressed
    cloud = TactileCloud(7, "object", pts, s)
    gt = build_ground_truth_field(cloud, sigma, shape=(24, 24, 24), radius=0.15, k=4, eps=0.01)
    assert gt.grid.shape == (24, 24, 24) and gt.grid.stamp == 7
    np.testing.assert_array_equal(gt.grid.bounds_min, -np.ones(3))
    # Same values as eq. 5 evaluated directly at the metric voxel centres mapped into the cube.
    centres = voxel_centres((24, 24, 24))
    occ = sigma(gt.transform.to_metric(centres)) > 0
    direct = tactile_field(gt.transform.to_unit(cloud.points), cloud.pressures, centres, occ, 0.15, 4, 0.01)
    np.testing.assert_array_equal(gt.grid.values.ravel(), direct)
    v = gt.grid.values
    assert v.max() == pytest.approx(0.8) and (v == 0.01).any() and (v == 0).any()
    top = v[:, :, 18:].max()
    assert top == pytest.approx(0.8) and v[:, :, :8].max() <= 0.01  # pressed top, untouched bottom
    metric = gt.metric_grid()
    assert metric.frame_id == "object"
    np.testing.assert_allclose((metric.bounds_max - metric.bounds_min), 0.2 * np.ones(3), rtol=0.1)


def test_callable_sigma_needs_a_bbox():
    cloud = TactileCloud(0, "object", np.zeros((1, 3)), np.ones(1))
    with pytest.raises(ValidationError, match="bbox"):
        build_ground_truth_field(cloud, lambda x: np.ones(len(x)))
    gt = build_ground_truth_field(cloud, lambda x: np.ones(len(x)), bbox=(-np.ones(3), np.ones(3)), shape=(4, 4, 4))
    assert gt.grid.values.shape == (4, 4, 4)
