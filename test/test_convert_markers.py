# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Superlevel-set markers: DELETEALL first, one CUBE_LIST at the voxel centres, blue to red."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.types import SuperlevelSet, ValidationError, VoxelGrid
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.convert.markers import MARKER_ARRAY_TYPE, superlevel_colors, superlevel_markers


def test_cube_list_holds_exactly_the_voxels_above_tau():
    values = np.zeros((4, 5, 6), np.float32)
    values[1, 2, 3], values[3, 0, 5], values[2, 2, 2] = 0.9, 0.6, 0.5  # 0.5 is not > 0.5
    grid = VoxelGrid(values, np.array([0.0, 0.0, 0.0]), np.array([0.4, 1.0, 0.6]), "object", 17)
    arr = ts.deserialize(ts.serialize(superlevel_markers(grid, 0.5, ns="s"), MARKER_ARRAY_TYPE), MARKER_ARRAY_TYPE)
    clear, cubes = arr.markers
    assert (clear.action, clear.ns) == (3, "s")
    assert (cubes.type, cubes.action, cubes.ns, cubes.header.frame_id, cubes.header.stamp.nanosec) == (
        6, 0, "s", "object", 17)
    np.testing.assert_allclose([cubes.scale.x, cubes.scale.y, cubes.scale.z], [0.1, 0.2, 0.1])
    pts = np.array([[p.x, p.y, p.z] for p in cubes.points])
    np.testing.assert_allclose(pts, [[0.15, 0.5, 0.35], [0.35, 0.1, 0.55]])
    colors = np.array([[c.r, c.g, c.b, c.a] for c in cubes.colors])
    # t = (0.6 - 0.5) / (0.9 - 0.5) = 0.25 for the second voxel
    np.testing.assert_allclose(colors, [[1, 0, 0, 1], [0.25, 0, 0.75, 1]], atol=1e-6)


def test_empty_set_only_clears():
    grid = VoxelGrid.unit_cube(np.zeros((3, 3, 3), np.float32))
    arr = superlevel_markers(grid, 0.5, stamp=5)
    assert [m.action for m in arr.markers] == [3]


def test_colors_blue_at_tau_red_at_top_and_flat_sets_red():
    np.testing.assert_allclose(superlevel_colors(np.array([0.5, 1.0]), 0.0), [[0.5, 0, 0.5, 1], [1, 0, 0, 1]])
    np.testing.assert_allclose(superlevel_colors(np.array([0.7, 0.7]), 0.5), [[1, 0, 0, 1]] * 2)


def test_a_superlevel_set_is_drawn_through_the_registry_and_cannot_be_read_back() -> None:
    values = np.zeros((6, 6, 6), np.float32)
    values[2:4, 2:4, 2:4] = 0.7
    grid = VoxelGrid.unit_cube(values, "object", 42)
    data = registry.encode(SuperlevelSet(grid, 0.5))
    msg = ts.deserialize(data, MARKER_ARRAY_TYPE)
    assert registry.default_typename(SuperlevelSet) == MARKER_ARRAY_TYPE
    assert len(msg.markers[1].points) == 8 and msg.markers[1].header.frame_id == "object"
    with pytest.raises(TypeError, match="cannot be read back"):
        registry.decode(data, MARKER_ARRAY_TYPE, SuperlevelSet)
    with pytest.raises(ValidationError, match="tau"):
        SuperlevelSet(grid, float("nan"))
