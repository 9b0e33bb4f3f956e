# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""PointCloud2: any field layout, padding, endianness and organization; TactileCloud round trips."""

from __future__ import annotations

import struct

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from tactile_field_ros.types import TactileCloud, ValidationError
from tactile_field_ros_msg_adapters import typestore as ts
from tactile_field_ros_msg_adapters.convert._backend import make
from tactile_field_ros_msg_adapters.convert.pointcloud import (
    POINTCLOUD2_TYPE,
    build_cloud,
    cloud_view,
    read_fields,
    tactile_cloud_from_msg,
    tactile_cloud_to_msg,
)
from tactile_field_ros_msg_adapters.convert.stamps import header_msg

# PointField datatype -> struct format character (the independent packer the tests use).
_STRUCT = {1: "b", 2: "B", 3: "h", 4: "H", 5: "i", 6: "I", 7: "f", 8: "d"}
_SIZE = {k: struct.calcsize(v) for k, v in _STRUCT.items()}


def _cdr(msg):
    return ts.deserialize(ts.serialize(msg, POINTCLOUD2_TYPE), POINTCLOUD2_TYPE)


def _pack_cloud(layout, points, height, width, row_pad, big, is_dense=False):
    """Pack points (list of dicts name -> value or tuple) with struct, one point at a time."""
    end = ">" if big else "<"
    point_step = layout["point_step"]
    row_step = width * point_step + row_pad
    buf = bytearray(row_step * height)
    for n, values in enumerate(points):
        r, c = divmod(n, width)
        base = r * row_step + c * point_step
        for name, offset, datatype, count in layout["fields"]:
            v = values[name]
            vals = v if isinstance(v, tuple) else (v,)
            struct.pack_into(end + _STRUCT[datatype] * count, buf, base + offset, *vals)
    fields = [make("sensor_msgs/msg/PointField", name=nm, offset=o, datatype=dt, count=cn)
              for nm, o, dt, cn in layout["fields"]]
    return make(POINTCLOUD2_TYPE, header=header_msg(77, "gelsight_skin"), height=height, width=width, fields=fields,
                is_bigendian=big, point_step=point_step, row_step=row_step, data=np.frombuffer(bytes(buf), np.uint8),
                is_dense=is_dense)


@st.composite
def layouts(draw):
    """Random field order, types, extra fields, gaps and trailing point padding."""
    specs = [(name, draw(st.sampled_from([7, 8])), 1) for name in ("x", "y", "z", "pressure")]
    for i in range(draw(st.integers(0, 3))):
        specs.append((f"extra{i}", draw(st.sampled_from(sorted(_STRUCT))), draw(st.integers(1, 3))))
    specs = draw(st.permutations(specs))
    fields, offset = [], 0
    for name, datatype, count in specs:
        offset += draw(st.integers(0, 5))
        fields.append((name, offset, datatype, count))
        offset += _SIZE[datatype] * count
    return {"fields": fields, "point_step": offset + draw(st.integers(0, 7))}


def _extra_value(datatype, count, rng):
    lo, hi = {1: (-128, 127), 2: (0, 255), 3: (-2**15, 2**15 - 1), 4: (0, 2**16 - 1), 5: (-2**31, 2**31 - 1),
              6: (0, 2**32 - 1)}.get(datatype, (0, 0))
    vals = tuple(float(rng.normal()) if datatype in (7, 8) else int(rng.integers(lo, hi, endpoint=True))
                 for _ in range(count))
    return vals if count > 1 else vals[0]


@settings(max_examples=80, deadline=None)
@given(layout=layouts(), height=st.integers(1, 4), width=st.integers(0, 6), row_pad=st.integers(0, 9),
       big=st.booleans(), nan_rate=st.sampled_from([0.0, 0.3]), seed=st.integers(0, 2**16))
def test_any_layout_reads_the_same_cloud(layout, height, width, row_pad, big, nan_rate, seed):
    rng = np.random.default_rng(seed)
    n = height * width
    xyz = rng.normal(size=(n, 3)).astype(np.float32).astype(np.float64)
    pressure = rng.random(n).astype(np.float32).astype(np.float64)
    bad = rng.random(n) < nan_rate
    xyz[bad, rng.integers(0, 3, size=int(bad.sum()))] = np.nan
    points = []
    for i in range(n):
        p = {"x": xyz[i, 0], "y": xyz[i, 1], "z": xyz[i, 2], "pressure": pressure[i]}
        for name, _, datatype, count in layout["fields"]:
            if name.startswith("extra"):
                p[name] = _extra_value(datatype, count, rng)
        points.append(p)
    msg = _cdr(_pack_cloud(layout, points, height, width, row_pad, big))
    cloud = tactile_cloud_from_msg(msg)
    keep = ~bad
    np.testing.assert_array_equal(cloud.points, xyz[keep].astype(np.float32))
    np.testing.assert_array_equal(cloud.pressures, pressure[keep].astype(np.float32))
    assert (cloud.stamp, cloud.frame_id) == (77, "gelsight_skin")
    # Extra fields come out with their values too (count > 1 as (N, count)).
    for name, _, datatype, _count in layout["fields"]:
        if name.startswith("extra") and n:
            col = read_fields(msg, [name], np.float64)[name]
            want = np.array([p[name] for p in points], dtype=np.float64).reshape(col.shape)
            if datatype == 7:
                want = want.astype(np.float32).astype(np.float64)
            np.testing.assert_array_equal(col, want)


def test_tactile_cloud_round_trip_and_written_layout():
    rng = np.random.default_rng(0)
    cloud = TactileCloud(123, "object", rng.normal(size=(50, 3)).astype(np.float32), rng.random(50, np.float32))
    msg = tactile_cloud_to_msg(cloud)
    assert [(f.name, f.offset, f.datatype, f.count) for f in msg.fields] == [
        ("x", 0, 7, 1), ("y", 4, 7, 1), ("z", 8, 7, 1), ("pressure", 12, 7, 1)]
    assert (msg.height, msg.width, msg.point_step, msg.row_step, msg.is_bigendian, msg.is_dense) == (
        1, 50, 16, 800, False, True)
    back = tactile_cloud_from_msg(_cdr(msg))
    np.testing.assert_array_equal(back.points, cloud.points)
    np.testing.assert_array_equal(back.pressures, cloud.pressures)
    empty = tactile_cloud_from_msg(_cdr(tactile_cloud_to_msg(TactileCloud(1, "object", np.zeros((0, 3)), []))))
    assert len(empty) == 0


def test_organized_view_keeps_rows_and_columns():
    cols = {"x": np.arange(6, dtype=np.float32), "y": np.zeros(6, np.float32), "z": np.ones(6, np.float32)}
    msg = _cdr(build_cloud(0, "f", cols, height=2, width=3))
    view = cloud_view(msg, ["x"])
    assert view.shape == (2, 3)
    np.testing.assert_array_equal(view["x"], [[0, 1, 2], [3, 4, 5]])


def _simple(fields, point_step=16, data_len=16, height=1, width=1, row_step=None):
    pf = [make("sensor_msgs/msg/PointField", name=n, offset=o, datatype=d, count=c) for n, o, d, c in fields]
    return make(POINTCLOUD2_TYPE, header=header_msg(0, "f"), height=height, width=width, fields=pf,
                point_step=point_step, row_step=point_step * width if row_step is None else row_step,
                data=np.zeros(data_len, np.uint8), is_dense=True)


def test_bad_clouds_are_refused_by_field():
    xyz = [("x", 0, 7, 1), ("y", 4, 7, 1), ("z", 8, 7, 1)]
    with pytest.raises(ValidationError, match=r"missing \['pressure'\]"):
        tactile_cloud_from_msg(_simple(xyz))
    with pytest.raises(ValidationError, match="exceeds point_step"):
        tactile_cloud_from_msg(_simple(xyz + [("pressure", 14, 7, 1)]))
    with pytest.raises(ValidationError, match="more than once"):
        tactile_cloud_from_msg(_simple(xyz + [("pressure", 12, 7, 1), ("x", 12, 7, 1)]))
    with pytest.raises(ValidationError, match="unsupported datatype 9"):
        tactile_cloud_from_msg(_simple(xyz + [("pressure", 12, 9, 1)]))
    with pytest.raises(ValidationError, match="PointCloud2.data: 15 bytes"):
        tactile_cloud_from_msg(_simple(xyz + [("pressure", 12, 7, 1)], data_len=15))
    with pytest.raises(ValidationError, match="row_step"):
        tactile_cloud_from_msg(_simple(xyz + [("pressure", 12, 7, 1)], row_step=8))
    with pytest.raises(ValidationError, match="count must be 1"):
        tactile_cloud_from_msg(_simple(xyz + [("pressure", 12, 2, 4)]))
    # Pressures outside [0, 1] are the core type's refusal, named by field.
    msg = build_cloud(0, "f", {n: np.full(1, 2.0, np.float32) for n in ("x", "y", "z", "pressure")})
    with pytest.raises(ValidationError, match="TactileCloud.pressures"):
        tactile_cloud_from_msg(msg)
    with pytest.raises(ValidationError, match="different lengths"):
        build_cloud(0, "f", {"x": np.zeros(2, np.float32), "y": np.zeros(3, np.float32)})
    with pytest.raises(ValidationError, match="complex128"):
        build_cloud(0, "f", {"x": np.zeros(2, np.complex128)})
