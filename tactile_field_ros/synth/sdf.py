# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Analytic signed distance functions (metres), vectorized over (N, 3) point arrays.

The synthetic world is built from these primitives because they ray-cast exactly and fast: sphere
tracing steps by the SDF value, and every node here returns either the exact distance or a lower
bound of it (max/min combinations), which is what keeps sphere tracing from stepping through a
surface. Negative inside, positive outside. Each node also reports a bounding sphere so unions and
the ray caster can skip far-away parts without evaluating them.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np


def _norm(v: np.ndarray) -> np.ndarray:
    return np.sqrt(np.einsum("ij,ij->i", v, v))


def rows_times(p: np.ndarray, m: np.ndarray) -> np.ndarray:
    """``p @ m`` for (N, 3) rows and a 3x3 matrix.

    Multi-threaded BLAS is ~10x slower than plain column arithmetic on tall, 3-wide products (thread
    start-up dominates), so large inputs take the column route; small ones keep the BLAS call.
    """
    if p.shape[0] < 4096:
        return p @ m
    return p[:, 0:1] * m[0] + p[:, 1:2] * m[1] + p[:, 2:3] * m[2]


class Node:
    """An SDF node: ``sdf(points)`` gives (N,) distances; ``bound()`` a bounding sphere (centre, radius)."""

    def sdf(self, p: np.ndarray) -> np.ndarray:  # pragma: no cover - interface
        """Signed distances of (N, 3) points."""
        raise NotImplementedError

    def bound(self) -> tuple[np.ndarray, float]:  # pragma: no cover - interface
        """Centre (3,) and radius of a sphere containing the whole shape, in this node's coordinates."""
        raise NotImplementedError


@dataclass(frozen=True)
class Sphere(Node):
    """Sphere of ``radius`` at the origin."""

    radius: float

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        return _norm(p) - self.radius

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return np.zeros(3), self.radius


@dataclass(frozen=True)
class Box(Node):
    """Box with half extents ``half`` (3,) and edges rounded by ``rounding`` (inside the extents)."""

    half: tuple[float, float, float]
    rounding: float = 0.0

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        q = np.abs(p) - (np.asarray(self.half) - self.rounding)
        outside = _norm(np.maximum(q, 0.0))
        inside = np.minimum(q.max(axis=1), 0.0)
        return outside + inside - self.rounding

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return np.zeros(3), float(np.linalg.norm(self.half))


@dataclass(frozen=True)
class Capsule(Node):
    """Segment ``a``-``b`` swept by a ball of ``radius`` (stems, blades, bars)."""

    a: tuple[float, float, float]
    b: tuple[float, float, float]
    radius: float

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        a, b = np.asarray(self.a), np.asarray(self.b)
        ab = b - a
        pa = p - a
        h = np.clip(pa @ ab / max(float(ab @ ab), 1e-18), 0.0, 1.0)
        return _norm(pa - h[:, None] * ab) - self.radius

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        a, b = np.asarray(self.a), np.asarray(self.b)
        return (a + b) / 2.0, float(np.linalg.norm(b - a)) / 2.0 + self.radius


@dataclass(frozen=True)
class Cylinder(Node):
    """Capped cylinder along z, centred at the origin: ``radius`` and ``half_height``."""

    radius: float
    half_height: float

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        dx = np.hypot(p[:, 0], p[:, 1]) - self.radius
        dz = np.abs(p[:, 2]) - self.half_height
        return np.minimum(np.maximum(dx, dz), 0.0) + np.hypot(np.maximum(dx, 0.0), np.maximum(dz, 0.0))

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return np.zeros(3), float(np.hypot(self.radius, self.half_height))


@dataclass(frozen=True)
class Frustum(Node):
    """Capped cone along z from ``-half_height`` (radius ``r_bottom``) to ``+half_height`` (``r_top``); exact."""

    half_height: float
    r_bottom: float
    r_top: float

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        h, r1, r2 = self.half_height, self.r_bottom, self.r_top
        qx = np.hypot(p[:, 0], p[:, 1])
        qy = p[:, 2]
        k1 = np.array([r2, h])
        k2 = np.array([r2 - r1, 2.0 * h])
        cax = qx - np.minimum(qx, np.where(qy < 0.0, r1, r2))
        cay = np.abs(qy) - h
        t = np.clip(((k1[0] - qx) * k2[0] + (k1[1] - qy) * k2[1]) / float(k2 @ k2), 0.0, 1.0)
        cbx = qx - k1[0] + k2[0] * t
        cby = qy - k1[1] + k2[1] * t
        s = np.where((cbx < 0.0) & (cay < 0.0), -1.0, 1.0)
        return s * np.sqrt(np.minimum(cax * cax + cay * cay, cbx * cbx + cby * cby))

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return np.zeros(3), float(np.hypot(max(self.r_bottom, self.r_top), self.half_height))


@dataclass(frozen=True)
class Torus(Node):
    """Torus in the xy-plane: ring radius ``major``, tube radius ``minor``."""

    major: float
    minor: float

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        qx = np.hypot(p[:, 0], p[:, 1]) - self.major
        return np.hypot(qx, p[:, 2]) - self.minor

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return np.zeros(3), self.major + self.minor


@dataclass(frozen=True)
class ArcTorus(Node):
    """Part of a torus in the xy-plane, symmetric about +y, spanning ``2 * half_angle`` (handles, arches)."""

    major: float
    minor: float
    half_angle: float

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        sc = np.array([np.sin(self.half_angle), np.cos(self.half_angle)])
        px = np.abs(p[:, 0])
        py = p[:, 1]
        in_cap = sc[1] * px > sc[0] * py
        k = np.where(in_cap, px * sc[0] + py * sc[1], np.hypot(px, py))
        sq = px * px + py * py + p[:, 2] ** 2 + self.major**2 - 2.0 * self.major * k
        return np.sqrt(np.maximum(sq, 0.0)) - self.minor

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return np.zeros(3), self.major + self.minor


@dataclass(frozen=True)
class Ellipsoid(Node):
    """Axis-aligned ellipsoid with semi-axes ``radii``; a close bound of the distance (good for tracing)."""

    radii: tuple[float, float, float]

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        r = np.asarray(self.radii)
        k0 = _norm(p / r)
        k1 = _norm(p / (r * r))
        return np.where(k1 > 1e-12, k0 * (k0 - 1.0) / np.maximum(k1, 1e-12), -float(r.min()))

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return np.zeros(3), float(max(self.radii))


@dataclass(frozen=True)
class Leaf(Node):
    """A pointed leaf blade: a vesica (two-arc lens) of ``length`` along x and ``width`` along y, ``thickness`` in z.

    The blade is the intersection of two cylinders and a slab, so its SDF (a max of exact SDFs) is a
    lower bound of the distance, safe for sphere tracing.
    """

    length: float
    width: float
    thickness: float

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        half_l, half_w = self.length / 2.0, self.width / 2.0
        rho = (half_l**2 + half_w**2) / self.width
        off = rho - half_w
        d1 = np.hypot(p[:, 0], p[:, 1] + off) - rho
        d2 = np.hypot(p[:, 0], p[:, 1] - off) - rho
        slab = np.abs(p[:, 2]) - self.thickness / 2.0
        return np.maximum(np.maximum(d1, d2), slab)

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return np.zeros(3), self.length / 2.0 + self.thickness


@dataclass(frozen=True)
class HalfSpace(Node):
    """Points with ``normal . p <= offset`` (unit normal); used to cut shells open."""

    normal: tuple[float, float, float]
    offset: float

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        return p @ np.asarray(self.normal) - self.offset

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return np.zeros(3), np.inf


class Placed(Node):
    """``child`` moved by rotation ``rotation`` (3x3, child -> parent) and ``translation`` (3,)."""

    def __init__(self, child: Node, translation: Sequence[float] = (0.0, 0.0, 0.0),
                 rotation: np.ndarray | None = None) -> None:
        self.child = child
        self.translation = np.asarray(translation, dtype=np.float64).reshape(3)
        self.rotation = np.eye(3) if rotation is None else np.asarray(rotation, dtype=np.float64).reshape(3, 3)
        c, r = child.bound()
        self._bound = (self.rotation @ c + self.translation, r)

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        return self.child.sdf(rows_times(p - self.translation, self.rotation))

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return self._bound


class Union(Node):
    """Hard union (min) of children, evaluating a child only where its bounding sphere could beat the minimum.

    Skipping is exact: where the distance to a child's bounding sphere is at least an upper bound of
    the minimum (the running minimum, or the nearest ``|p - c| + r`` of any child), the child cannot
    change the minimum. Unions of many children are split into a small bounding-sphere hierarchy so a
    point far from a group of leaves skips the whole group.
    """

    #: above this many children the union nests itself into spatial groups
    MAX_FLAT = 6

    def __init__(self, children: Sequence[Node]) -> None:
        if not children:
            raise ValueError("Union: needs at least one child")
        children = list(children)
        if len(children) > self.MAX_FLAT:
            children = _split_groups(children, self.MAX_FLAT)
        self.children = children
        bounds = [c.bound() for c in self.children]
        self._centres = np.stack([b[0] for b in bounds])
        self._radii = np.array([b[1] for b in bounds])
        lo = (self._centres - self._radii[:, None]).min(axis=0)
        hi = (self._centres + self._radii[:, None]).max(axis=0)
        centre = (lo + hi) / 2.0
        self._bound = (centre, float(np.max(np.linalg.norm(self._centres - centre, axis=1) + self._radii)))

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        if len(self.children) == 1:
            return self.children[0].sdf(p)
        diff = p[:, None, :] - self._centres[None, :, :]
        centre_dist = np.sqrt(np.einsum("ncj,ncj->nc", diff, diff))
        lb = centre_dist - self._radii
        ub = (centre_dist + self._radii).min(axis=1)
        d = np.full(p.shape[0], np.inf)
        n = p.shape[0]
        for index in np.argsort(lb.min(axis=0)):
            limit = np.minimum(d, ub)
            idx = np.flatnonzero(lb[:, index] < limit)
            if idx.size == 0:
                continue
            child = self.children[index]
            if idx.size == n:
                d = np.minimum(d, child.sdf(p))
            else:
                d[idx] = np.minimum(d[idx], child.sdf(p[idx]))
        return d

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return self._bound


def _split_groups(children: list[Node], leaf_size: int) -> list[Node]:
    """Split children into two spatial halves along the widest axis of their centres, recursively."""
    if len(children) <= leaf_size:
        return children
    centres = np.stack([c.bound()[0] for c in children])
    axis = int(np.argmax(centres.max(axis=0) - centres.min(axis=0)))
    order = np.argsort(centres[:, axis], kind="stable")
    half = len(children) // 2
    groups = [[children[i] for i in order[:half]], [children[i] for i in order[half:]]]
    return [Union(g) if len(g) > 1 else g[0] for g in groups]


@dataclass(frozen=True)
class Intersect(Node):
    """Intersection (max) of ``a`` and ``b``; bounded by ``a``."""

    a: Node
    b: Node

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        return np.maximum(self.a.sdf(p), self.b.sdf(p))

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return self.a.bound()


@dataclass(frozen=True)
class Subtract(Node):
    """``a`` with ``b`` carved out (max(a, -b))."""

    a: Node
    b: Node

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        return np.maximum(self.a.sdf(p), -self.b.sdf(p))

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        return self.a.bound()


@dataclass(frozen=True)
class Shell(Node):
    """A wall of ``thickness`` centred on the surface of ``child`` (cups, pots, baskets)."""

    child: Node
    thickness: float

    def sdf(self, p: np.ndarray) -> np.ndarray:  # noqa: D102
        return np.abs(self.child.sdf(p)) - self.thickness / 2.0

    def bound(self) -> tuple[np.ndarray, float]:  # noqa: D102
        c, r = self.child.bound()
        return c, r + self.thickness


def open_shell(child: Node, thickness: float, top_z: float) -> Node:
    """A shell of ``child`` cut off at height ``top_z``: an open container wall with its floor."""
    return Intersect(Shell(child, thickness), HalfSpace((0.0, 0.0, 1.0), top_z))


def sdf_normals(node: Node, p: np.ndarray, eps: float = 1e-5) -> np.ndarray:
    """Outward unit normals at (N, 3) points by central differences of the SDF."""
    n = np.empty_like(p)
    for axis in range(3):
        dp = np.zeros(3)
        dp[axis] = eps
        n[:, axis] = node.sdf(p + dp) - node.sdf(p - dp)
    length = np.maximum(_norm(n), 1e-12)
    return n / length[:, None]


def rotation_z(angle: float) -> np.ndarray:
    """Rotation by ``angle`` radians about z."""
    c, s = np.cos(angle), np.sin(angle)
    return np.array([[c, -s, 0.0], [s, c, 0.0], [0.0, 0.0, 1.0]])


def rotation_align(z_axis: np.ndarray, roll: float = 0.0) -> np.ndarray:
    """A rotation whose third column is ``z_axis`` (normalized), turned by ``roll`` about it."""
    z = np.asarray(z_axis, dtype=np.float64)
    z = z / np.linalg.norm(z)
    helper = np.array([1.0, 0.0, 0.0]) if abs(z[0]) < 0.9 else np.array([0.0, 1.0, 0.0])
    x = np.cross(helper, z)
    x /= np.linalg.norm(x)
    y = np.cross(z, x)
    base = np.stack([x, y, z], axis=1)
    return base @ rotation_z(roll)
