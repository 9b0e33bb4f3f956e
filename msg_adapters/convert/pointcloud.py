# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""sensor_msgs/PointCloud2 reading for any layout, packed writing, and TactileCloud <-> PointCloud2.

Why a general reader: producers differ in field order, extra fields (intensity, rgb, ring),
padding inside a point and at row ends, float64 coordinates, big-endian data and organized
(height > 1) clouds. The reader maps the bytes onto a strided numpy structured view (no copy, no
per-point Python) and copies out only the fields asked for. The writer emits packed little-endian
float32 fields, ``row_step = width * point_step``.

TactileCloud rule: a point with a non-finite x, y, z or pressure is an invalid return and is
dropped, whatever ``is_dense`` says (``is_dense`` is only a producer's hint). Organized clouds are
flattened in row-major order.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from tactile_field_ros.types import TactileCloud, ValidationError
from tactile_field_ros_msg_adapters.convert._backend import as_numpy, byte_buffer, make
from tactile_field_ros_msg_adapters.convert.stamps import header_msg, read_header

__all__ = [
    "POINTCLOUD2_TYPE",
    "POINTFIELD_DTYPES",
    "build_cloud",
    "cloud_view",
    "read_fields",
    "tactile_cloud_from_msg",
    "tactile_cloud_to_msg",
]

POINTCLOUD2_TYPE = "sensor_msgs/msg/PointCloud2"

#: sensor_msgs/PointField datatype constants -> numpy dtypes (byte order added per message).
POINTFIELD_DTYPES: dict[int, np.dtype] = {
    1: np.dtype(np.int8), 2: np.dtype(np.uint8), 3: np.dtype(np.int16), 4: np.dtype(np.uint16),
    5: np.dtype(np.int32), 6: np.dtype(np.uint32), 7: np.dtype(np.float32), 8: np.dtype(np.float64),
}
_DATATYPE_OF = {dt: code for code, dt in POINTFIELD_DTYPES.items()}


def _layout(msg: Any, wanted: Sequence[str] | None) -> np.dtype:
    """Structured dtype of one point: the wanted fields (all readable ones when None)."""
    point_step = int(msg.point_step)
    if point_step <= 0:
        raise ValidationError(f"PointCloud2.point_step: must be positive, got {point_step}")
    order = ">" if bool(msg.is_bigendian) else "<"
    names, formats, offsets = [], [], []
    for f in msg.fields:
        name, datatype, count, offset = str(f.name), int(f.datatype), int(f.count), int(f.offset)
        needed = wanted is not None and name in wanted
        if wanted is not None and not needed:
            continue
        if name in names:
            if needed:
                raise ValidationError(f"PointCloud2.fields: field {name!r} appears more than once")
            continue
        if datatype not in POINTFIELD_DTYPES or count < 1 or not name:
            if needed:
                raise ValidationError(
                    f"PointCloud2.fields[{name!r}]: unsupported datatype {datatype} or count {count}"
                )
            continue  # an extra field we cannot read is harmless: skip it
        base = POINTFIELD_DTYPES[datatype].newbyteorder(order)
        if offset < 0 or offset + base.itemsize * count > point_step:
            raise ValidationError(
                f"PointCloud2.fields[{name!r}]: offset {offset} + {base.itemsize * count} bytes "
                f"exceeds point_step {point_step}"
            )
        names.append(name)
        formats.append(base if count == 1 else (base, (count,)))
        offsets.append(offset)
    if wanted is not None:
        missing = [n for n in wanted if n not in names]
        if missing:
            have = [str(f.name) for f in msg.fields]
            raise ValidationError(f"PointCloud2.fields: missing {missing}; the cloud has {have}")
    return np.dtype({"names": names, "formats": formats, "offsets": offsets, "itemsize": point_step})


def cloud_view(msg: Any, fields: Sequence[str] | None = None) -> np.ndarray:
    """A zero-copy structured (height, width) view of the points (wire byte order, read-only use).

    ``fields`` restricts the view to those names (and raises if one is missing); by default every
    field with a known datatype is included.
    """
    height, width = int(msg.height), int(msg.width)
    point_step, row_step = int(msg.point_step), int(msg.row_step)
    if height < 0 or width < 0:
        raise ValidationError(f"PointCloud2.height/width: negative size {height} x {width}")
    dtype = _layout(msg, fields)
    if row_step < width * point_step:
        raise ValidationError(
            f"PointCloud2.row_step: {row_step} is less than width * point_step = {width} * {point_step}"
        )
    raw = as_numpy(msg.data, np.uint8)
    if raw.size != row_step * height:
        raise ValidationError(
            f"PointCloud2.data: {raw.size} bytes, expected row_step * height = {row_step} * {height} = "
            f"{row_step * height}"
        )
    if height == 0 or width == 0:
        return np.zeros((height, width), dtype=dtype)
    return np.ndarray((height, width), dtype=dtype, buffer=raw, strides=(row_step, point_step))


def read_fields(msg: Any, names: Sequence[str], dtype: np.dtype | type = np.float32) -> dict[str, np.ndarray]:
    """Native-endian copies of the named fields, each (height * width,) (or (N, count)), row-major."""
    view = cloud_view(msg, list(names))
    n = view.shape[0] * view.shape[1]
    out = {}
    for name in names:
        col = view[name]
        out[name] = col.astype(dtype, order="C").reshape((n,) + col.shape[2:])
    return out


def build_cloud(
    stamp: int,
    frame_id: str,
    columns: Mapping[str, np.ndarray],
    height: int = 1,
    width: int | None = None,
    is_dense: bool = True,
) -> Any:
    """A packed little-endian PointCloud2 from 1-D columns (name -> array of height * width values).

    Fields are laid out in the mapping's order at consecutive offsets with their own dtypes
    (which must be PointField datatypes).
    """
    cols = {name: np.asarray(col).reshape(-1) for name, col in columns.items()}
    if not cols:
        raise ValidationError("columns: a point cloud needs at least one field")
    n = {c.shape[0] for c in cols.values()}
    if len(n) != 1:
        raise ValidationError(f"columns: fields have different lengths {sorted(n)}")
    (count,) = n
    width = count // max(height, 1) if width is None else width
    if height * width != count:
        raise ValidationError(f"columns: {count} points do not fill {height} x {width}")
    fields, specs, offset = [], [], 0
    for name, col in cols.items():
        native = col.dtype.newbyteorder("=")
        if native not in _DATATYPE_OF:
            raise ValidationError(f"columns[{name!r}]: dtype {col.dtype} has no PointField datatype")
        fields.append(make("sensor_msgs/msg/PointField", name=name, offset=offset, datatype=_DATATYPE_OF[native],
                           count=1))
        specs.append((name, native.newbyteorder("<"), offset))
        offset += native.itemsize
    point_step = offset
    data, raw = byte_buffer(POINTCLOUD2_TYPE, count * point_step)  # packed in the message's own buffer
    packed = raw.view(np.dtype({
        "names": [s[0] for s in specs], "formats": [s[1] for s in specs],
        "offsets": [s[2] for s in specs], "itemsize": point_step,
    }))
    for name, col in cols.items():
        packed[name] = col
    return make(
        POINTCLOUD2_TYPE,
        header=header_msg(stamp, frame_id),
        height=height,
        width=width,
        fields=fields,
        is_bigendian=False,
        point_step=point_step,
        row_step=point_step * width,
        data=data,
        is_dense=bool(is_dense),
    )


def tactile_cloud_to_msg(cloud: TactileCloud) -> Any:
    """Unorganized PointCloud2 with float32 fields x, y, z, pressure (16 bytes per point)."""
    columns = {
        "x": cloud.points[:, 0], "y": cloud.points[:, 1], "z": cloud.points[:, 2],
        "pressure": cloud.pressures,
    }
    return build_cloud(cloud.stamp, cloud.frame_id, {k: v.astype(np.float32) for k, v in columns.items()})


def tactile_cloud_from_msg(msg: Any) -> TactileCloud:
    """TactileCloud of any PointCloud2 with numeric x, y, z and pressure fields; invalid points dropped."""
    stamp, frame_id = read_header(msg.header, "PointCloud2.header")
    cols = read_fields(msg, ("x", "y", "z", "pressure"), np.float64)
    for name in ("x", "y", "z", "pressure"):
        if cols[name].ndim != 1:
            raise ValidationError(f"PointCloud2.fields[{name!r}]: count must be 1, got {cols[name].shape[1]}")
    points = np.stack([cols["x"], cols["y"], cols["z"]], axis=1)
    pressures = cols["pressure"]
    keep = np.isfinite(points).all(axis=1) & np.isfinite(pressures)
    return TactileCloud(stamp, frame_id, points[keep].astype(np.float32), pressures[keep].astype(np.float32))
