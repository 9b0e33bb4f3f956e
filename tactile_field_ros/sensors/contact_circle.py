# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Finding the contact circle of a calibration ball press, and the sphere-cap gradients inside it.

With the ball radius R known, the circle (centre, contact radius a) fixes the whole indented
surface: a cap of depth ``R - sqrt(R^2 - a^2)``. So the colour change of each pixel inside the
circle can be paired with the true slope of the cap there, which is what the gradient table is
fitted from. The centre of a cap is flat and barely changes colour, so the thresholded region is a
ring; it is filled before the circle is fitted to its outer boundary (least squares, Kasa).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import ndimage


@dataclass(frozen=True)
class ContactCircle:
    """Circle in reduced-image pixel coordinates (x along columns, y along rows, pixel centres at +0.5)."""

    cx: float
    cy: float
    radius: float
    boundary_points: int


def detect_contact_circle(colour_change: np.ndarray, threshold: float, min_area_px: int = 20) -> ContactCircle | None:
    """The circle fitted to the largest region whose colour changed by more than ``threshold``, or None."""
    mask = ndimage.binary_fill_holes(colour_change > threshold)
    labels, count = ndimage.label(mask)
    if count == 0:
        return None
    sizes = np.bincount(labels.ravel())[1:]
    best = int(np.argmax(sizes)) + 1
    if sizes[best - 1] < min_area_px:
        return None
    region = labels == best
    edge = region & ~ndimage.binary_erosion(region)
    rows, cols = np.nonzero(edge)
    h, w = colour_change.shape
    inside = (rows > 0) & (cols > 0) & (rows < h - 1) & (cols < w - 1)  # the image border is not the circle
    x = cols[inside] + 0.5
    y = rows[inside] + 0.5
    if x.size < 8:
        return None
    a = np.stack([2 * x, 2 * y, np.ones_like(x)], axis=1)
    (cx, cy, c), *_ = np.linalg.lstsq(a, x * x + y * y, rcond=None)
    outer = float(np.sqrt(max(c + cx * cx + cy * cy, 0.0)))
    radius = _half_max_radius(colour_change, float(cx), float(cy), outer)
    return ContactCircle(float(cx), float(cy), radius, int(x.size))


def _half_max_radius(colour_change: np.ndarray, cx: float, cy: float, outer: float, bin_px: float = 0.25) -> float:
    """Radius where the radial colour-change profile falls to half its rim peak.

    The slope of a cap jumps from its largest value to 0 at the contact edge; optics and gel blur
    smear that step symmetrically, so the thresholded region overshoots the edge (by ~2 px here)
    while the half-height of the smeared step stays on it.
    """
    h, w = colour_change.shape
    yy, xx = np.mgrid[0:h, 0:w]
    r = np.hypot(xx + 0.5 - cx, yy + 0.5 - cy)
    near = r < outer + 4.0
    bins = (r[near] / bin_px).astype(np.int64)
    total = np.bincount(bins, weights=colour_change[near])
    count = np.bincount(bins)
    ok = count > 0
    radii = (np.arange(total.size) + 0.5) * bin_px
    profile = total[ok] / count[ok]
    radii = radii[ok]
    peak = int(np.argmax(profile))
    half = profile[peak] / 2.0
    beyond = np.nonzero(profile[peak:] < half)[0]
    if beyond.size == 0:
        return outer
    j = peak + int(beyond[0])
    r0, r1, p0, p1 = radii[j - 1], radii[j], profile[j - 1], profile[j]
    return float(r0 + (p0 - half) / max(p0 - p1, 1e-9) * (r1 - r0))


def sphere_cap_gradients(shape: tuple[int, int], circle: ContactCircle, ball_radius_m: float,
                         pixel_m: tuple[float, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Slopes (d depth/dx, d depth/dy) of the indentation by a ball of ``ball_radius_m`` and the radius map.

    Returns ``gx, gy, r_rel`` on the reduced grid, where ``r_rel`` is the distance from the centre in
    units of the contact radius (slopes are 0 where ``r_rel >= 1``). Depth is positive into the gel,
    largest at the centre, so the slopes point inwards.
    """
    rows, cols = shape
    x = (np.arange(cols) + 0.5 - circle.cx) * pixel_m[0]
    y = (np.arange(rows) + 0.5 - circle.cy) * pixel_m[1]
    yy, xx = np.meshgrid(y, x, indexing="ij")
    a_m = circle.radius * np.sqrt(pixel_m[0] * pixel_m[1])
    a_m = min(a_m, 0.999 * ball_radius_m)
    r2 = xx * xx + yy * yy
    inside = r2 < a_m * a_m
    root = np.sqrt(np.maximum(ball_radius_m**2 - r2, 1e-18))
    gx = np.where(inside, -xx / root, 0.0)
    gy = np.where(inside, -yy / root, 0.0)
    return gx, gy, np.sqrt(r2) / a_m
