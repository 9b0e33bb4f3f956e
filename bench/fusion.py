# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Benchmark eq. 5 on the paper's scale: 10^7 tactile points into a 100^3 grid.

Prints the fast grid path's seconds and peak traced memory, then runs the straightforward per-voxel
cKDTree radius query (``tactile_field`` at every occupied voxel centre) on the same input, prints the
speed ratio, and checks that the two fields are identical. Goals: <= 5 s on 2 cores,
>= 20x the KD-tree version, <= 4 GB.

The input imitates real presses: GelSight-sized patches (24 x 32 skin points, 18.6 x 14.3 mm on a
~20 cm object) pressed all over an ellipsoid, a paraboloid pressure profile per press with a random
peak, zero pressure towards the patch edges (as real frames have).
"""

from __future__ import annotations

import argparse
import resource
import sys
import time
import tracemalloc
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1]))

from tactile_field_ros.fusion.field import (  # noqa: E402
    DEFAULT_EPS,
    DEFAULT_K,
    DEFAULT_RADIUS,
    tactile_field,
    tactile_field_on_grid,
)
from tactile_field_ros.fusion.grid import voxel_centres  # noqa: E402
from tactile_field_ros.sensors.gelsight_mini import skin_grid_points  # noqa: E402

RADII = np.array([0.8, 0.6, 0.5])
OBJECT_SIZE_M = 0.2  # the cube's 2 units span ~20 cm


def pressed_ellipsoid(n_points: int, seed: int = 0) -> tuple[np.ndarray, np.ndarray]:
    """Skin points of many presses on an ellipsoid (cube units) and their pressures."""
    rng = np.random.default_rng(seed)
    skin = skin_grid_points()[:, :2] * (2.0 / OBJECT_SIZE_M)  # (768, 2) in cube units
    n_frames = -(-n_points // skin.shape[0])
    d = rng.normal(size=(n_frames, 3))
    d /= np.linalg.norm(d, axis=1, keepdims=True)
    centre = d * RADII
    normal = centre / RADII**2
    normal /= np.linalg.norm(normal, axis=1, keepdims=True)
    t1 = np.cross(normal, [0.0, 0.0, 1.0])
    t1[np.linalg.norm(t1, axis=1) < 1e-6] = [1.0, 0.0, 0.0]
    t1 /= np.linalg.norm(t1, axis=1, keepdims=True)
    t2 = np.cross(normal, t1)
    depth = rng.uniform(0.0, 0.01, size=(n_frames, 1, 1))
    pts = (centre[:, None, :] + skin[None, :, 0:1] * t1[:, None, :] + skin[None, :, 1:2] * t2[:, None, :]
           - depth * normal[:, None, :])
    rho2 = (skin**2).sum(axis=1) / (skin**2).sum(axis=1).max()
    peak = rng.uniform(0.05, 1.0, size=(n_frames, 1))
    spread = rng.uniform(0.3, 1.0, size=(n_frames, 1))
    pressure = np.clip(peak * (1.0 - rho2[None, :] / spread), 0.0, 1.0).astype(np.float32)
    return pts.reshape(-1, 3)[:n_points], pressure.reshape(-1)[:n_points]


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=10_000_000)
    parser.add_argument("--grid", type=int, default=100)
    parser.add_argument("--workers", type=int, default=2)
    parser.add_argument("--skip-reference", action="store_true", help="only time the fast path")
    args = parser.parse_args()

    shape = (args.grid,) * 3
    pts, s = pressed_ellipsoid(args.points)
    centres = voxel_centres(shape)
    occupied = ((centres / (RADII * 1.03)) ** 2).sum(axis=1) <= 1.0
    print(f"input: {pts.shape[0]:,} points, grid {shape}, {int(occupied.sum()):,} occupied voxels, "
          f"r={DEFAULT_RADIUS} K={DEFAULT_K} eps={DEFAULT_EPS}, {np.count_nonzero(s == 0) / s.size:.0%} zero pressures")

    # Warm-up on a few points: loads numba and the compiled kernels (compiles them on a first run),
    # a once-per-process cost kept out of the timing but reported.
    t0, c0 = time.perf_counter(), time.process_time()
    tactile_field_on_grid(pts[:1000], s[:1000], occupied.reshape(shape), workers=args.workers)
    print(f"warm-up (numba import + kernel load/compile): {time.perf_counter() - t0:.2f} s wall "
          f"({time.process_time() - c0:.2f} s CPU)")

    tracemalloc.start()
    t0, c0 = time.perf_counter(), time.process_time()
    fast = tactile_field_on_grid(pts, s, occupied.reshape(shape), workers=args.workers)
    t_fast, c_fast = time.perf_counter() - t0, time.process_time() - c0
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 2**20
    touched = int(np.count_nonzero(fast > DEFAULT_EPS))
    print(f"fast grid path: {t_fast:.2f} s wall ({c_fast:.2f} s CPU, {args.workers} workers), "
          f"peak traced memory {peak / 2**30:.2f} GiB "
          f"(process max RSS so far {rss:.2f} GiB, input included), {touched:,} voxels above eps")
    ok = t_fast <= 5.0 and peak <= 4 * 2**30
    if args.skip_reference:
        return 0 if ok else 1

    t0, c0 = time.perf_counter(), time.process_time()
    ref = tactile_field(pts, s, centres, occupied).reshape(shape)
    t_ref, c_ref = time.perf_counter() - t0, time.process_time() - c0
    same = bool(np.array_equal(fast, ref))
    print(f"reference per-voxel cKDTree query: {t_ref:.2f} s wall ({c_ref:.2f} s CPU); ratio {t_ref / t_fast:.1f}x "
          f"wall, {c_ref / c_fast:.1f}x CPU; "
          f"identical fields: {same} (max |diff| {float(np.abs(fast - ref).max()):.3g})")
    ok = ok and same and t_ref / t_fast >= 20.0
    print("goals (<= 5 s, >= 20x, <= 4 GB, identical):", "met" if ok else "NOT met")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
