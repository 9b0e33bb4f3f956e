# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The voxel-field message: lossless, self-describing, readable by an independent (Foxglove) decoder."""

from __future__ import annotations

import numpy as np
import pytest
from mcap_ros2._dynamic import generate_dynamic

from tactile_field_ros.types import ValidationError, VoxelGrid
from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.convert._backend import make
from tactile_field_ros_msg_adapters.convert.field import FIELD_CHANNEL, FIELD_TYPE, field_from_msg, field_to_msg
from tactile_field_ros_msg_adapters.convert.pointcloud import build_cloud
from tactile_field_ros_msg_adapters.convert.stamps import header_msg


def _cdr_round_trip(grid: VoxelGrid) -> VoxelGrid:
    return field_from_msg(ts.deserialize(ts.serialize(field_to_msg(grid), FIELD_TYPE), FIELD_TYPE))


def test_100_cubed_grid_round_trips_bit_exactly():
    rng = np.random.default_rng(7)
    values = rng.random((100, 100, 100), dtype=np.float32)
    values[0, 0, 0], values[-1, -1, -1] = np.float32(1e-30), np.float32(0.1)  # denormal-ish and inexact decimal
    grid = VoxelGrid.unit_cube(values, frame_id="object", stamp=1_700_000_000_000_000_001)
    back = _cdr_round_trip(grid)
    assert back.shape == (100, 100, 100)
    assert back.values.tobytes() == values.tobytes()
    assert (back.frame_id, back.stamp) == ("object", grid.stamp)
    np.testing.assert_allclose(back.bounds_min, -1.0, rtol=0, atol=1e-6)
    np.testing.assert_allclose(back.bounds_max, 1.0, rtol=0, atol=1e-6)


@pytest.mark.parametrize("shape", [(2, 2, 2), (3, 4, 5), (5, 2, 3), (7, 3, 2)])
def test_shape_and_metric_bounds_are_recovered_from_the_message(shape):
    rng = np.random.default_rng(sum(shape))
    lo = np.array([0.31, -0.12, 0.05])
    hi = lo + np.array([0.07, 0.21, 0.013])
    grid = VoxelGrid(rng.random(shape, dtype=np.float32), lo, hi, frame_id="world", stamp=9)
    msg = field_to_msg(grid)
    assert (msg.height, msg.width, msg.point_step) == (shape[0] * shape[1], shape[2], 16)
    back = _cdr_round_trip(grid)
    assert back.shape == shape
    np.testing.assert_array_equal(back.values, grid.values)
    extent = hi - lo
    np.testing.assert_allclose(back.bounds_min, lo, rtol=0, atol=1e-6 * np.abs(hi).max())
    np.testing.assert_allclose(back.bounds_max, hi, rtol=0, atol=1e-6 * np.abs(hi).max())
    np.testing.assert_allclose(back.voxel_size, grid.voxel_size, rtol=1e-5 * np.abs(hi).max() / extent.min())


def test_points_are_voxel_centres_in_c_order_for_an_independent_decoder():
    grid = VoxelGrid.unit_cube(np.arange(24, dtype=np.float32).reshape(2, 3, 4), stamp=3)
    raw = ts.serialize(field_to_msg(grid), FIELD_TYPE)
    decoders = generate_dynamic(FIELD_TYPE, ts.message_definition(FIELD_TYPE))
    decode = decoders.get(FIELD_TYPE) or decoders["sensor_msgs/PointCloud2"]
    msg = decode(raw)  # Foxglove's own CDR decoder, as its 3D panel would read the topic
    assert [(f.name, f.offset, f.datatype) for f in msg.fields] == [
        ("x", 0, 7), ("y", 4, 7), ("z", 8, 7), (FIELD_CHANNEL, 12, 7)]
    pts = np.frombuffer(bytes(msg.data), "<f4").reshape(-1, 4)
    np.testing.assert_array_equal(pts[:, 3], np.arange(24))
    np.testing.assert_allclose(pts[:, :3], grid.centres(), atol=1e-7)


def test_foreign_layout_with_float64_coordinates_and_extras_is_read():
    grid = VoxelGrid.unit_cube(np.random.default_rng(1).random((3, 4, 5), dtype=np.float32))
    c = grid.centres()
    msg = build_cloud(4, "object", {
        "intensity": np.ones(60, np.uint8), "tactile": grid.values.reshape(-1),
        "x": c[:, 0], "y": c[:, 1], "z": c[:, 2],
    }, height=12, width=5)
    back = field_from_msg(ts.deserialize(ts.serialize(msg, FIELD_TYPE), FIELD_TYPE))
    np.testing.assert_array_equal(back.values, grid.values)
    np.testing.assert_allclose(back.bounds_min, -1, atol=1e-12)


def test_degenerate_and_off_lattice_fields_are_refused():
    with pytest.raises(ValidationError, match=">= 2 voxels per axis"):
        field_to_msg(VoxelGrid.unit_cube(np.zeros((1, 4, 4), np.float32)))
    grid = VoxelGrid.unit_cube(np.zeros((3, 3, 3), np.float32))
    c = grid.centres().astype(np.float32)
    c[13, 2] += 0.05  # one centre off the lattice
    cols = {"x": c[:, 0], "y": c[:, 1], "z": c[:, 2], "tactile": np.zeros(27, np.float32)}
    with pytest.raises(ValidationError, match="field.z: points are not on a regular"):
        field_from_msg(build_cloud(0, "object", cols, height=9, width=3))
    shuffled = {k: v[::-1].copy() for k, v in cols.items()}
    with pytest.raises(ValidationError, match="field"):
        field_from_msg(build_cloud(0, "object", shuffled, height=9, width=3))
    no_value = make(FIELD_TYPE, header=header_msg(0, "object"), height=1, width=1, fields=[], point_step=4,
                    row_step=4, data=np.zeros(4, np.uint8), is_dense=True)
    with pytest.raises(ValidationError, match="missing"):
        field_from_msg(no_value)
