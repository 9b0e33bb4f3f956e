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


@pytest.mark.parametrize("seed", range(4))
def test_bounded_path_with_many_samples_and_ties(monkeypatch, seed):
    """The subsample lower-bound path (normally for >= 200k samples) on a small case, ties included."""
    monkeypatch.setattr(field_module, "_DIRECT_BELOW", 200)
    monkeypatch.setattr(field_module, "_CHUNK", 700)
    rng = np.random.default_rng(100 + seed)
    shape = (9, 8, 7)
    n = 5000
    u = rng.normal(size=(n, 3))
    pts = 0.7 * u / np.linalg.norm(u, axis=1, keepdims=True) + rng.normal(scale=0.02, size=(n, 3))
    s = np.round(rng.random(n) * 4).astype(np.float32) / 4 if seed % 2 else rng.random(n).astype(np.float32)
    s[rng.random(n) < 0.4] = 0.0
    occ = np.linalg.norm(voxel_centres(shape), axis=1).reshape(shape) < 0.8
    radius, k = 0.2, 6
    grid = tactile_field_on_grid(pts, s, occ, radius, k, 0.01, workers=2)
    per_query = tactile_field(pts, s, voxel_centres(shape), occ.ravel(), radius, k, 0.01)
    assert np.array_equal(grid.ravel(), per_query)
    expected = brute_force_field(pts, s.astype(np.float64), voxel_centres(shape), occ.ravel(), radius, k, 0.01)
    np.testing.assert_allclose(per_query, expected, rtol=1e-6, atol=1e-7)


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
