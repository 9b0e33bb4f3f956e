# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""GelSight Mini simulator: gel height map against an object, pressure on the skin grid, tactile image.

Per press the object's surface is ray-cast once on a fine grid of the sensing area (rays along the
sensor's +z, the press direction), giving the surface height ``h(u)`` above the gel plane. The
sensor then only translates along its own z, so at a gel-plane position ``s`` the total indentation
is ``max(0, s - h(u))`` and every frame of the press is cheap. Pressure comes from
:mod:`tactile_field_ros.synth.tactile` (gel and part in series); the gel's own compression
``P / k_gel`` is what the internal camera sees: its surface normals are shaded by three coloured
lights at grazing elevation (red, green, blue at azimuths 30, 150, 270 degrees, as TACTO does), on
top of a no-contact reference image, plus Gaussian noise and an optional marker-dot pattern.

The fine grid is 72 x 96 (3 x 3 cells per skin-grid cell), so the 24x32 truth is a block mean.
"""

from __future__ import annotations

from dataclasses import dataclass

import cv2
import numpy as np

from tactile_field_ros.geometry import Pose
from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.synth.objects.base import SynthObject
from tactile_field_ros.synth.tactile import GEL_STIFFNESS, P_MAX, effective_stiffness

#: Fine grid per skin cell along each axis.
SUBSAMPLE = 3
FINE_ROWS = mini.GRID_ROWS * SUBSAMPLE
FINE_COLS = mini.GRID_COLS * SUBSAMPLE


@dataclass(frozen=True)
class GelSightConfig:
    """Optics and noise of the simulated sensor."""

    light_azimuths_deg: tuple[float, float, float] = (30.0, 150.0, 270.0)
    light_elevation_deg: float = 30.0
    shading_gain: float = 110.0
    noise_std: float = 3.0
    markers: bool = True
    marker_rows: int = 7
    marker_cols: int = 9
    marker_radius_px: float = 3.5
    gel_blur_px: float = 1.5
    p_max: float = P_MAX
    gel_stiffness: float = GEL_STIFFNESS


@dataclass(frozen=True)
class HeightMap:
    """Object surface height ahead of the gel plane of a reference pose, on the fine grid.

    ``stiffness`` is the effective (gel + part) modulus seen at each fine cell, 0 where the ray misses.
    """

    height: np.ndarray
    stiffness: np.ndarray
    part: np.ndarray

    @property
    def first_contact(self) -> float:
        """Gel-plane position (m along +z) at which the gel first touches the object (inf = never)."""
        return float(self.height.min())


def fine_grid_points() -> np.ndarray:
    """Centres of the fine cells (FINE_ROWS*FINE_COLS, 3) on the undeformed gel, ``gelsight_skin`` frame."""
    return mini.skin_grid_points(FINE_ROWS, FINE_COLS)


def height_map(obj: SynthObject, sensor_in_object: Pose, back_off: float = 0.012, reach: float = 0.02) -> HeightMap:
    """Cast the fine grid along the sensor's +z from ``back_off`` behind the gel plane, up to ``reach`` ahead.

    ``height`` is the distance ahead of the gel plane of ``sensor_in_object`` at which each ray meets
    the object (negative if the surface is already behind the plane; inf where nothing is hit).
    """
    grid = fine_grid_points()
    rot = sensor_in_object.rotation.as_matrix()
    z_axis = rot[:, 2]
    origins = sensor_in_object.transform_points(grid) - back_off * z_axis
    dirs = np.broadcast_to(z_axis, origins.shape)
    hits = obj.raycast(origins, dirs, t_max=back_off + reach)
    h = np.where(hits.hit, hits.t - back_off, np.inf).reshape(FINE_ROWS, FINE_COLS)
    k_part = np.array([p.material.stiffness for p in obj.parts])
    k = np.where(hits.hit, effective_stiffness(k_part[np.maximum(hits.part, 0)]), 0.0).reshape(FINE_ROWS, FINE_COLS)
    return HeightMap(h, k, hits.part.reshape(FINE_ROWS, FINE_COLS))


def pressure_at(hmap: HeightMap, plane: float) -> np.ndarray:
    """Fine-grid pressure (Pa) with the gel plane advanced to ``plane`` along +z."""
    depth = plane - hmap.height
    return np.where(depth > 0.0, depth, 0.0) * hmap.stiffness


def force_at(hmap: HeightMap, plane: float) -> float:
    """Total normal force (N) at gel-plane position ``plane``."""
    cell = mini.cell_area_m2(FINE_ROWS, FINE_COLS)
    return float(pressure_at(hmap, plane).sum() * cell)


def plane_for_force(hmap: HeightMap, force: float, max_plane: float) -> float:
    """Gel-plane position at which the press force reaches ``force``, capped at ``max_plane``.

    The force is piecewise linear and increasing in the plane position (each contacting cell adds its
    stiffness), so the exact position is found from sorted heights with cumulative sums.
    """
    if force <= 0.0:
        return hmap.first_contact
    cell = mini.cell_area_m2(FINE_ROWS, FINE_COLS)
    h = hmap.height.ravel()
    w = hmap.stiffness.ravel() * cell
    ok = np.isfinite(h) & (w > 0)
    h, w = h[ok], w[ok]
    if h.size == 0:
        return max_plane
    order = np.argsort(h, kind="stable")
    h, w = h[order], w[order]
    cw = np.cumsum(w)
    cwh = np.cumsum(w * h)
    f_at_breaks = cw * h - cwh  # force when the plane reaches each breakpoint (before that cell engages)
    k = int(np.searchsorted(f_at_breaks, force, side="right")) - 1
    k = max(k, 0)
    plane = (force + cwh[k]) / cw[k]
    return float(min(plane, max_plane))


def skin_pressure(fine_pressure: np.ndarray, p_max: float = P_MAX) -> np.ndarray:
    """24x32 normalized pressure s = min(P / P_max, 1) as the mean over each skin cell (float32)."""
    blocks = fine_pressure.reshape(mini.GRID_ROWS, SUBSAMPLE, mini.GRID_COLS, SUBSAMPLE).mean(axis=(1, 3))
    return np.clip(blocks / p_max, 0.0, 1.0).astype(np.float32)


class TactileImager:
    """Shades gel compression maps into 320x240 rgb8 tactile images (precomputes lights, background, markers)."""

    def __init__(self, cfg: GelSightConfig | None = None) -> None:
        self.cfg = cfg or GelSightConfig()
        c = self.cfg
        el = np.radians(c.light_elevation_deg)
        az = np.radians(np.asarray(c.light_azimuths_deg))
        # light directions in the skin frame, pointing from the gel towards the lights inside the sensor
        self.lights = np.stack([np.cos(el) * np.cos(az), np.cos(el) * np.sin(az), -np.full(3, np.sin(el))], axis=1)
        h, w = mini.IMAGE_HEIGHT, mini.IMAGE_WIDTH
        yy, xx = np.meshgrid((np.arange(h) + 0.5) / h - 0.5, (np.arange(w) + 0.5) / w - 0.5, indexing="ij")
        base = np.array([118.0, 126.0, 138.0])
        bg = np.empty((h, w, 3), dtype=np.float32)
        for ch in range(3):  # each light brightens the side of the pad it sits on, as in a real Mini
            bg[:, :, ch] = base[ch] + 28.0 * (xx * np.cos(az[ch]) + yy * np.sin(az[ch])) - 40.0 * (xx**2 + yy**2)
        if c.markers:
            mask = np.zeros((h, w), dtype=np.float32)
            for r in range(c.marker_rows):
                for q in range(c.marker_cols):
                    centre = (int(round((q + 0.5) * w / c.marker_cols)), int(round((r + 0.5) * h / c.marker_rows)))
                    cv2.circle(mask, centre, int(round(c.marker_radius_px)), 1.0, -1, lineType=cv2.LINE_AA)
            bg *= (1.0 - 0.7 * mask)[:, :, None]
        self.background = bg
        bank_rng = np.random.default_rng(0x6E015E)
        self._noise_bank = bank_rng.standard_normal((2 * h, 2 * w, 3), dtype=np.float32) * np.float32(c.noise_std)
        self.px_x = mini.SENSING_WIDTH_M / w
        self.px_y = mini.SENSING_HEIGHT_M / h

    def image(self, gel_compression: np.ndarray | None, rng: np.random.Generator | None) -> np.ndarray:
        """rgb8 image for a fine-grid gel compression map in metres (None = no contact)."""
        img = self.background.copy()
        if gel_compression is not None and np.any(gel_compression > 0):
            depth = cv2.resize(gel_compression.astype(np.float32), (mini.IMAGE_WIDTH, mini.IMAGE_HEIGHT),
                               interpolation=cv2.INTER_LINEAR)
            if self.cfg.gel_blur_px > 0:
                depth = cv2.GaussianBlur(depth, (0, 0), self.cfg.gel_blur_px)
            # the gel surface is pushed back (towards -z) by the compression: z_surface = -depth
            gy, gx = np.gradient(-depth, self.px_y, self.px_x)
            inv = 1.0 / np.sqrt(gx * gx + gy * gy + 1.0)
            # normal of the surface seen from inside the sensor (pointing back at the camera, -z)
            nx, ny, nz = gx * inv, gy * inv, -inv
            for ch in range(3):  # brightness change relative to the flat gel, whose n.l is -lz
                lx, ly, lz = self.lights[ch]
                img[:, :, ch] += self.cfg.shading_gain * (nx * lx + ny * ly + nz * lz + lz)
        if rng is not None and self.cfg.noise_std > 0:
            # a window at a random offset into a 2x-size bank of Gaussian noise: independent-looking noise
            # per frame for a tenth of the cost of fresh draws (the GelSight stream is 7,000 frames)
            dy, dx = rng.integers(0, mini.IMAGE_HEIGHT), rng.integers(0, mini.IMAGE_WIDTH)
            img += self._noise_bank[dy:dy + mini.IMAGE_HEIGHT, dx:dx + mini.IMAGE_WIDTH]
        return np.clip(np.rint(img), 0, 255).astype(np.uint8)


def ball_height_map(radius: float, depth: float, centre_xy: tuple[float, float] = (0.0, 0.0)) -> HeightMap:
    """Height map of a rigid calibration ball of ``radius`` whose apex has pushed ``depth`` past the gel plane.

    Real GelSight calibration presses a ball of known radius; here the plane is at 0 and the apex
    sits at ``-depth``, so ``pressure_at(hmap, 0.0)`` is the calibration frame.
    """
    grid = fine_grid_points()
    r2 = (grid[:, 0] - centre_xy[0]) ** 2 + (grid[:, 1] - centre_xy[1]) ** 2
    inside = r2 < radius * radius
    h = np.where(inside, radius - np.sqrt(np.maximum(radius * radius - r2, 0.0)) - depth, np.inf)
    k = np.where(inside, effective_stiffness(1e11), 0.0)
    return HeightMap(h.reshape(FINE_ROWS, FINE_COLS), k.reshape(FINE_ROWS, FINE_COLS),
                     np.where(inside, 0, -1).reshape(FINE_ROWS, FINE_COLS))


@dataclass(frozen=True)
class CalibrationFrame:
    """A calibration press: the tactile image with the ground truth it was made from."""

    image: np.ndarray  # rgb8 (240, 320, 3)
    gel_compression: np.ndarray  # fine grid, metres
    pressure: np.ndarray  # 24x32 normalized
    height: HeightMap


def calibration_press(radius: float, depth: float, centre_xy: tuple[float, float] = (0.0, 0.0),
                      cfg: GelSightConfig | None = None, rng: np.random.Generator | None = None) -> CalibrationFrame:
    """Press a rigid ball of ``radius`` ``depth`` metres into the gel, as real GelSight calibration does.

    The reference (no-contact) frame is ``TactileImager(cfg).image(None, rng)``.
    """
    if not 0.0 < depth < radius:
        raise ValueError(f"calibration_press: depth must lie in (0, radius={radius}), got {depth}")
    cfg = cfg or GelSightConfig()
    hmap = ball_height_map(radius, depth, centre_xy)
    fine = pressure_at(hmap, 0.0)
    compression = fine / cfg.gel_stiffness
    return CalibrationFrame(TactileImager(cfg).image(compression, rng), compression, skin_pressure(fine, cfg.p_max),
                            hmap)
