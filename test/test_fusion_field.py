# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Eq. 5: the fast grid path and the per-query path against a brute-force reference."""

from __future__ import annotations

import math

import numpy as np
import pytest

from tactile_field_ros.fusion import field as field_module
from tactile_field_ros.fusion import tactile_field, tactile_field_on_grid, voxel_centres
from tactile_field_ros.types import ValidationError


def brute_force_field(points, pressures, queries, occupied, radius, k, eps):
    """Eq. 5 read literally, one query at a time, exact sums (math.fsum)."""
    out = np.zeros(len(queries), dtype=np.float64)
    for m, (x, occ) in enumerate(zip(queries, occupied)):
        if not occ:
            continue
        d = points - x
        near = (d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) + d[:, 2] * d[:, 2] <= radius * radius
        vals = sorted(pressures[near].tolist(), reverse=True)[:k]
        out[m] = math.fsum(vals) / len(vals) if vals else eps
    return out


def random_case(rng, n, shape, tie_levels=None):
    pts = rng.uniform(-1.2, 1.2, size=(n, 3))
    if tie_levels is None:
        s = rng.random(n).astype(np.float32)
    else:
        s = rng.choice(np.asarray(tie_levels, dtype=np.float32), size=n)
    occ = rng.random(shape) < 0.7
    return pts, s, occ


@pytest.mark.parametrize("seed", range(12))
def test_grid_and_query_paths_match_brute_force(seed):
    rng = np.random.default_rng(seed)
    shape = tuple(int(v) for v in rng.integers(3, 8, size=3))
    ties = [0.0, 0.25, 0.5, 1.0] if seed % 2 else None  # many exactly equal pressures
    pts, s, occ = random_case(rng, int(rng.integers(1, 300)), shape, ties)
    radius, k, eps = float(rng.uniform(0.05, 0.7)), int(rng.integers(1, 7)), 0.01
    centres = voxel_centres(shape)
    expected = brute_force_field(pts, s.astype(np.float64), centres, occ.ravel(), radius, k, eps)
    per_query = tactile_field(pts, s, centres, occ.ravel(), radius, k, eps)
    grid = tactile_field_on_grid(pts, s, occ, radius, k, eps)
    assert per_query.dtype == np.float32 and grid.dtype == np.float32 and grid.shape == shape
    np.testing.assert_allclose(per_query, expected, rtol=1e-6, atol=1e-7)
    assert np.array_equal(grid.ravel(), per_query)  # bit for bit, as documented


def test_cases_of_eq5_by_hand():
    pts = np.array([[0.0, 0.0, 0.0], [0.05, 0.0, 0.0], [0.0, 0.09, 0.0], [0.5, 0.5, 0.5]])
    s = np.array([0.2, 0.8, 0.5, 1.0], dtype=np.float32)
    queries = np.array([[0.0, 0.0, 0.0], [0.0, 0.0, 0.0], [0.9, -0.9, 0.0], [0.9, -0.9, 0.0]])
    occupied = np.array([True, True, True, False])
    # K = 2 of the three samples within 0.1 of the origin: the two largest, 0.8 and 0.5.
    out = tactile_field(pts, s, queries, occupied, radius=0.1, k=2, eps=0.01)
    np.testing.assert_allclose(out, [0.65, 0.65, 0.01, 0.0], rtol=1e-6)
    # K larger than the neighbourhood averages all of it.
    out = tactile_field(pts, s, queries[:1], occupied[:1], radius=0.1, k=10, eps=0.01)
    np.testing.assert_allclose(out, [0.5], rtol=1e-6)
    # The radius is inclusive: a sample at exactly r counts.
    out = tactile_field(pts[:2], s[:2], queries[:1], occupied[:1], radius=0.05, k=1, eps=0.01)
    np.testing.assert_allclose(out, [0.8], rtol=1e-6)


def test_ties_do_not_change_the_value():
    rng = np.random.default_rng(5)
    pts = rng.uniform(-0.1, 0.1, size=(40, 3))
    s = np.full(40, 0.5, dtype=np.float32)
    s[:3] = 0.9
    occ = np.ones((2, 2, 2), dtype=bool)
    a = tactile_field_on_grid(pts, s, occ, radius=3.0, k=5)
    b = tactile_field_on_grid(pts[::-1].copy(), s[::-1].copy(), occ, radius=3.0, k=5)
    assert np.array_equal(a, b)
    np.testing.assert_allclose(a, (3 * 0.9 + 2 * 0.5) / 5, rtol=1e-6)


def test_no_samples_and_empty_neighbourhoods():
    occ = np.zeros((4, 4, 4), dtype=bool)
    occ[1:3, 1:3, 1:3] = True
    out = tactile_field_on_grid(np.zeros((0, 3)), np.zeros(0, np.float32), occ, eps=0.02)
    assert np.array_equal(out, np.where(occ, np.float32(0.02), np.float32(0)))
    far = np.array([[5.0, 5.0, 5.0]])  # outside the cube and out of reach
    out = tactile_field_on_grid(far, np.array([1.0], np.float32), occ, radius=0.1, eps=0.02)
    assert np.array_equal(out, np.where(occ, np.float32(0.02), np.float32(0)))


def check_grid_against_references(pts, s, occ, radius, k, eps=0.01, workers=(1, 2)):
    """Grid path == per-query cKDTree path bit for bit (any worker count), and == brute force to rounding."""
    centres = voxel_centres(occ.shape)
    per_query = tactile_field(pts, s, centres, occ.ravel(), radius, k, eps)
    for w in workers:
        grid = tactile_field_on_grid(pts, s, occ, radius, k, eps, workers=w)
        assert grid.dtype == np.float32 and grid.shape == occ.shape
        assert np.array_equal(grid.ravel(), per_query), f"workers={w}"
    expected = brute_force_field(pts, s.astype(np.float64), centres, occ.ravel(), radius, k, eps)
    np.testing.assert_allclose(per_query, expected, rtol=1e-6, atol=1e-7)
    return per_query.reshape(occ.shape)


def pressed_band(rng, n, shape, levels=None, zero_fraction=0.4):
    """Samples in a thin band around a sphere (dense, as real presses), many zero pressures."""
    u = rng.normal(size=(n, 3))
    pts = 0.7 * u / np.linalg.norm(u, axis=1, keepdims=True) + rng.normal(scale=0.02, size=(n, 3))
    if levels is None:
        s = rng.random(n).astype(np.float32)
    else:
        s = rng.choice(np.asarray(levels, dtype=np.float32), size=n)
    s[rng.random(n) < zero_fraction] = 0.0
    occ = np.linalg.norm(voxel_centres(shape), axis=1).reshape(shape) < 0.8
    return pts, s, occ


@pytest.mark.parametrize("seed", range(6))
def test_dense_samples_where_pruning_matters(seed):
    """Thousands of samples per voxel neighbourhood: most are pruned by the lower bounds."""
    rng = np.random.default_rng(100 + seed)
    shape = ((9, 8, 7), (12, 12, 12), (5, 11, 8))[seed % 3]
    levels = [0.0, 0.25, 0.5, 0.75, 1.0] if seed % 2 else None  # many exact ties
    pts, s, occ = pressed_band(rng, 8000, shape, levels)
    radius = (0.2, 0.13, 0.31)[seed % 3]
    field = check_grid_against_references(pts, s, occ, radius, k=int(rng.integers(1, 10)))
    assert (field > 0.01).any() and (field == np.float32(0.01)).any()  # both cases of eq. 5 occur


def test_skewed_pressures_mostly_zero_and_all_equal():
    rng = np.random.default_rng(7)
    pts, s, occ = pressed_band(rng, 6000, (10, 10, 10), zero_fraction=0.97)
    check_grid_against_references(pts, s, occ, 0.2, k=8)
    check_grid_against_references(pts, np.zeros_like(s), occ, 0.2, k=8)  # every value ties
    field = check_grid_against_references(pts, np.full_like(s, 0.5), occ, 0.2, k=3)
    assert set(np.unique(field).tolist()) <= {0.0, np.float32(0.01), 0.5}


def test_k_larger_than_every_neighbourhood_and_empty_neighbourhoods():
    rng = np.random.default_rng(3)
    pts = rng.uniform(0.3, 0.9, size=(60, 3))  # one corner only: most voxels see nothing
    s = rng.random(60).astype(np.float32)
    occ = np.ones((8, 8, 8), dtype=bool)
    occ[::2, 1::3] = False  # unoccupied voxels among the touched ones
    field = check_grid_against_references(pts, s, occ, 0.3, k=500)
    assert (field[~occ] == 0).all() and (field[occ] == np.float32(0.01)).sum() > occ.sum() // 2


def test_samples_outside_the_grid_reach_in_only_within_r():
    rng = np.random.default_rng(11)
    pts = rng.uniform(-1.6, 1.6, size=(3000, 3))  # many outside [-1, 1]^3, some within reach of it
    s = rng.random(3000).astype(np.float32)
    occ = rng.random((6, 7, 5)) < 0.8
    field = check_grid_against_references(pts, s, occ, 0.35, k=4)
    outside = np.any(np.abs(pts) > 1.0, axis=1)
    only_out = check_grid_against_references(pts[outside], s[outside], occ, 0.35, k=4)
    assert (only_out > 0.01).any() and not np.array_equal(field, only_out)


def test_samples_on_cell_boundaries_and_exactly_at_r():
    """Centres at odd multiples of 0.25, samples on cell faces at exactly r = 0.25 from centres."""
    shape = (4, 4, 4)  # h = 0.5, centres -0.75, -0.25, 0.25, 0.75: all exact in binary
    grid_1d = np.array([-1.0, -0.5, 0.0, 0.5, 1.0, -0.75, 0.25])
    pts = np.stack(np.meshgrid(grid_1d, grid_1d, grid_1d, indexing="ij"), axis=-1).reshape(-1, 3)
    rng = np.random.default_rng(2)
    s = rng.choice(np.array([0.0, 0.3, 0.3, 0.9], dtype=np.float32), size=len(pts))
    occ = np.ones(shape, dtype=bool)
    for radius in (0.25, 0.5, np.sqrt(3) * 0.25, 0.75):
        for k in (1, 2, 5):
            check_grid_against_references(pts, s, occ, radius, k)


def test_inclusion_uses_the_reference_summation_order():
    """Samples within an ulp of the sphere |p - x| = r, chosen where (a + b) + c and a + (b + c) disagree."""
    rng = np.random.default_rng(9)
    shape, radius = (6, 6, 6), 0.3
    centres = voxel_centres(shape)
    c = centres[rng.integers(len(centres), size=200_000)]
    u = rng.normal(size=c.shape)
    p = c + radius * u / np.linalg.norm(u, axis=1, keepdims=True)
    d = p - c
    left = (d[:, 0] * d[:, 0] + d[:, 1] * d[:, 1]) + d[:, 2] * d[:, 2] <= radius * radius
    right = d[:, 0] * d[:, 0] + (d[:, 1] * d[:, 1] + d[:, 2] * d[:, 2]) <= radius * radius
    pts = p[left != right][:300]
    assert len(pts) >= 50
    s = rng.random(len(pts)).astype(np.float32)
    check_grid_against_references(pts, s, np.ones(shape, dtype=bool), radius, k=1)


def test_radius_much_larger_and_smaller_than_a_voxel():
    rng = np.random.default_rng(4)
    pts, s, occ = pressed_band(rng, 2000, (16, 16, 16))
    check_grid_against_references(pts, s, occ, 0.04, k=3)  # below a voxel's half-diagonal (0.108)
    pts, s, occ = pressed_band(rng, 400, (12, 6, 9))
    check_grid_against_references(pts, s, occ, 0.9, k=6)  # the stencil spans several voxels per axis


def test_oversized_grid_is_refused(monkeypatch):
    monkeypatch.setattr(field_module, "_INDEX_LIMIT", 1000)
    with pytest.raises(ValidationError, match="int32"):
        tactile_field_on_grid(np.zeros((1, 3)), np.ones(1, np.float32), np.ones((8, 8, 8), bool))


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [({"radius": 0.0}, "radius"), ({"k": 0}, "k"), ({"eps": -1.0}, "eps"), ({"k": 2.5}, "k")],
)
def test_bad_parameters_are_refused(kwargs, message):
    with pytest.raises(ValidationError, match=message):
        tactile_field_on_grid(np.zeros((1, 3)), np.ones(1, np.float32), np.ones((2, 2, 2), bool), **kwargs)


def test_bad_inputs_are_refused():
    with pytest.raises(ValidationError, match="pressures"):
        tactile_field(np.zeros((2, 3)), np.ones(3), np.zeros((1, 3)), np.ones(1, bool))
    with pytest.raises(ValidationError, match="occupied"):
        tactile_field(np.zeros((2, 3)), np.ones(2), np.zeros((1, 3)), np.ones(1))
    with pytest.raises(ValidationError, match="points"):
        tactile_field_on_grid(np.array([[np.nan, 0, 0]]), np.ones(1), np.ones((2, 2, 2), bool))
