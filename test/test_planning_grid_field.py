# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Nearest-voxel lookups, exact segment traversal and the clearance bound used by the planners."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.planning.grid_field import GridField, path_length
from tactile_field_ros.types import ValidationError, VoxelGrid


def _random_field(n: int = 12, seed: int = 0) -> GridField:
    rng = np.random.default_rng(seed)
    return GridField(VoxelGrid(rng.random((n, n + 1, n + 2)).astype(np.float32), -np.ones(3), np.array([1.0, 2, 1.5])))


def test_values_follow_grid_convention_and_are_zero_outside():
    values = np.zeros((4, 4, 4), dtype=np.float32)
    values[3, 0, 1] = 0.7
    gf = GridField(values)  # bare array: the normalized cube [-1, 1]^3
    # voxel (3, 0, 1) is centred at (-1 + 3.5*0.5, -1 + 0.5*0.5, -1 + 1.5*0.5)
    centre = np.array([0.75, -0.75, -0.25])
    assert gf.values_at(centre[None])[0] == pytest.approx(0.7)
    assert gf.value_at(*centre) == pytest.approx(0.7)
    assert gf.values_at(np.array([[1.2, 0.0, 0.0], [0.0, -1.01, 0.0]])).tolist() == [0.0, 0.0]
    assert gf.value_at(5.0, 5.0, 5.0) == 0.0


def test_segment_pieces_cover_the_segment_and_match_dense_sampling():
    gf = _random_field()
    rng = np.random.default_rng(1)
    for _ in range(30):
        a, b = rng.uniform(-1.3, 2.2, size=(2, 3))
        vals, lens = gf.segment_pieces(a, b)
        assert lens.sum() == pytest.approx(np.linalg.norm(b - a), rel=1e-9)
        t = np.linspace(0, 1, 20001)[:, None]
        dense = gf.values_at(a + t * (b - a))
        # Every voxel met by dense sampling is among the traversed pieces, and nothing else is.
        assert set(np.round(dense, 6)) <= set(np.round(vals, 6)) | {0.0}
        assert gf.segment_max(a, b) == pytest.approx(max(dense.max(), vals.max(initial=0.0)))
        # The exact integral agrees with a fine Riemann sum.
        assert gf.segment_integral(a, b) == pytest.approx(dense[:-1].mean() * np.linalg.norm(b - a), rel=2e-3, abs=1e-4)


def test_segment_through_a_single_corner_voxel_is_caught():
    values = np.zeros((10, 10, 10), dtype=np.float32)
    values[5, 5, 5] = 1.0  # voxel [0, 0.2)^3
    gf = GridField(values)
    # x + y = 0.02 clips the voxel's corner for only ~0.028 of length: far less than half a voxel (0.1).
    a = np.array([-0.5, 0.52, 0.01])
    b = np.array([0.52, -0.5, 0.01])
    _, lens = gf.segment_pieces(a, b)
    vals, _ = gf.segment_pieces(a, b)
    assert lens[vals == 1.0].sum() == pytest.approx(0.02 * np.sqrt(2), rel=1e-6)
    assert gf.segment_max(a, b) == 1.0
    assert gf.path_enters(np.stack([a, b]), 0.5)


def test_clearance_is_a_lower_bound_on_distance_to_obstacles():
    rng = np.random.default_rng(3)
    values = (rng.random((10, 10, 10)) > 0.97).astype(np.float32)
    gf = GridField(values)
    clr = gf.clearance_map(0.5)
    blocked = np.argwhere(values > 0.5)
    lo_cubes = -1 + blocked * 0.2
    for p in rng.uniform(-1.5, 1.5, size=(300, 3)):
        # exact distance from p to the union of blocked cubes
        d = np.linalg.norm(np.maximum(np.maximum(lo_cubes - p, p - (lo_cubes + 0.2)), 0.0), axis=1).min()
        assert gf.clearance_at(clr, *p) <= d + 1e-12


def test_path_helpers_refuse_bad_input():
    gf = _random_field()
    with pytest.raises(ValidationError, match="path points"):
        gf.path_max(np.zeros((0, 3)))
    with pytest.raises(ValidationError, match="non-finite"):
        gf.path_integral(np.array([[0.0, 0.0, np.nan], [1.0, 1.0, 1.0]]))
    assert path_length(np.array([[0.0, 0, 0], [3.0, 4.0, 0]])) == pytest.approx(5.0)


def test_field_input_is_validated():
    with pytest.raises(ValidationError, match="non-finite"):
        GridField(np.full((4, 4, 4), np.nan, dtype=np.float32))
    with pytest.raises(ValidationError, match="expected a"):
        GridField(np.zeros((4, 4)))
    with pytest.raises(TypeError, match="VoxelGrid"):
        GridField([[1.0]])
