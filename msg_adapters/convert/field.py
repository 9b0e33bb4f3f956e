# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""VoxelGrid <-> the field message: an organized sensor_msgs/PointCloud2 holding every voxel.

Why this layout: it is a common_interfaces type (no custom message to install), RViz and Foxglove
draw it as it is (colour by the ``tactile`` channel), and it is self-describing: a subscriber
rebuilds the exact grid from the message alone.

Layout (also in docs/messages.md) for a grid of shape (D, H, W) along (x, y, z):
  height = D * H, width = W; point (row r, column k) is voxel (i, j, k) with r = i * H + j, i.e. the
  points are the C-order ravel of ``values``; fields x, y, z, tactile, float32, little-endian,
  offsets 0, 4, 8, 12, point_step 16, row_step 16 * W, is_dense true; x, y, z are voxel centres in
  ``header.frame_id``; tactile is the value, stored bit-exactly.
Reading recovers W from ``width``, H from where y wraps within column 0, D = height / H, the axis
centres from the points, and the bounds as first centre - half spacing .. last centre + half
spacing. A grid needs at least 2 voxels on every axis to carry its bounds this way.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tactile_field_ros.types import ValidationError, VoxelGrid
from tactile_field_ros_msg_adapters.convert._backend import byte_buffer, make
from tactile_field_ros_msg_adapters.convert.pointcloud import POINTCLOUD2_TYPE, cloud_view
from tactile_field_ros_msg_adapters.convert.stamps import header_msg, read_header

__all__ = ["FIELD_CHANNEL", "FIELD_TYPE", "LATTICE_TOLERANCE", "field_from_msg", "field_to_msg"]

FIELD_TYPE = POINTCLOUD2_TYPE
#: Name of the PointField holding the field value S(x).
FIELD_CHANNEL = "tactile"
#: Allowed deviation of a centre from the regular lattice, as a fraction of the voxel size
#: (our writer is exact; this leaves room for other producers' rounding).
LATTICE_TOLERANCE = 1e-3


def field_to_msg(grid: VoxelGrid) -> Any:
    """The organized PointCloud2 of every voxel of ``grid`` (layout in the module docstring)."""
    d, h, w = grid.shape
    if min(d, h, w) < 2:
        raise ValidationError(
            f"VoxelGrid.values: shape {grid.shape}; the field message needs >= 2 voxels per axis to carry the bounds"
        )
    xs, ys, zs = (c.astype(np.float32) for c in grid.axis_centres())
    data, raw = byte_buffer(POINTCLOUD2_TYPE, d * h * w * 16)  # packed in place, in the message's own buffer
    packed = raw.view("<f4").reshape(d, h, w, 4)
    packed[..., 0] = xs[:, None, None]
    packed[..., 1] = ys[None, :, None]
    packed[..., 2] = zs[None, None, :]
    packed[..., 3] = grid.values
    fields = [
        make("sensor_msgs/msg/PointField", name=name, offset=4 * i, datatype=7, count=1)
        for i, name in enumerate(("x", "y", "z", FIELD_CHANNEL))
    ]
    return make(
        POINTCLOUD2_TYPE,
        header=header_msg(grid.stamp, grid.frame_id),
        height=d * h,
        width=w,
        fields=fields,
        is_bigendian=False,
        point_step=16,
        row_step=16 * w,
        data=data,
        is_dense=True,
    )


def _axis(centres: np.ndarray, name: str) -> tuple[float, float]:
    """(bounds_min, bounds_max) of one axis from its strictly increasing, evenly spaced centres."""
    c = centres.astype(np.float64)
    n = c.shape[0]
    if n < 2:
        raise ValidationError(f"field.{name}: {n} voxel along {name}; need >= 2 to recover the bounds")
    spacing = (c[-1] - c[0]) / (n - 1)
    if not spacing > 0 or np.max(np.abs(np.diff(c) - spacing)) > LATTICE_TOLERANCE * spacing:
        raise ValidationError(f"field.{name}: voxel centres are not evenly spaced and increasing")
    return c[0] - spacing / 2, c[-1] + spacing / 2


def _check_lattice(coord: np.ndarray, centre: np.ndarray, name: str, spacing: float) -> None:
    """Every point's coordinate must equal its axis centre (exactly for our writer, else within tolerance)."""
    if np.array_equal(coord, np.broadcast_to(centre, coord.shape)):
        return
    deviation = np.max(np.abs(coord.astype(np.float64) - centre.astype(np.float64)))
    if not deviation <= LATTICE_TOLERANCE * spacing:
        raise ValidationError(
            f"field.{name}: points are not on a regular (D, H, W) lattice in row-major order "
            f"(a centre is off by {deviation:.3g}, voxel size {spacing:.3g})"
        )


def field_from_msg(msg: Any) -> VoxelGrid:
    """VoxelGrid of a field message (any PointCloud2 layout carrying x, y, z, tactile on the lattice)."""
    stamp, frame_id = read_header(msg.header, "field.header")
    view = cloud_view(msg, ("x", "y", "z", FIELD_CHANNEL))
    rows, w = view.shape
    if rows == 0 or w == 0:
        raise ValidationError(f"field: empty cloud of {rows} x {w} points")
    y0 = view["y"][:, 0].astype(np.float64)
    wraps = np.flatnonzero(np.diff(y0) <= 0)
    h = int(wraps[0]) + 1 if wraps.size else rows
    if rows % h:
        raise ValidationError(f"field: height {rows} is not a multiple of the {h} rows per x slice")
    d = rows // h
    shape = (d, h, w)
    coords = [view[name].reshape(shape) for name in ("x", "y", "z")]
    cx, cy, cz = coords[0][:, 0, 0], coords[1][0, :, 0], coords[2][0, 0, :]
    lo_hi = [_axis(cx, "x"), _axis(cy, "y"), _axis(cz, "z")]
    axes = (cx[:, None, None], cy[None, :, None], cz[None, None, :])
    for a, name in enumerate(("x", "y", "z")):
        _check_lattice(coords[a], axes[a], name, (lo_hi[a][1] - lo_hi[a][0]) / shape[a])
    values = view[FIELD_CHANNEL].astype(np.float32, order="C").reshape(shape)
    bounds_min = np.array([b[0] for b in lo_hi])
    bounds_max = np.array([b[1] for b in lo_hi])
    return VoxelGrid(values, bounds_min, bounds_max, frame_id, stamp)
