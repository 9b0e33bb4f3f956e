# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Poisson (DCT) integration recovers known height maps from their analytic gradients."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.sensors.poisson import PoissonSolver, poisson_dct_neumann


def _bump(shape, spacing):
    rows, cols = shape
    y, x = np.mgrid[0:rows, 0:cols] * spacing
    cx, cy, s = 0.45 * cols * spacing, 0.55 * rows * spacing, 0.12 * cols * spacing
    z = 1e-3 * np.exp(-((x - cx) ** 2 + (y - cy) ** 2) / (2 * s * s))
    gx = -(x - cx) / (s * s) * z  # analytic derivatives, not finite differences
    gy = -(y - cy) / (s * s) * z
    return z, gx, gy


@pytest.mark.parametrize("shape", [(120, 160), (61, 47)])
def test_recovers_gaussian_bump_from_analytic_gradients(shape):
    spacing = 1e-4
    z, gx, gy = _bump(shape, spacing)
    rec = PoissonSolver(shape, spacing).integrate(gx, gy)
    rec += z.mean() - rec.mean()  # the constant is free
    assert np.abs(rec - z).max() < 0.01 * z.max()


def test_recovers_sphere_cap_with_kink():
    # a cap has a slope discontinuity at its rim: the hard case for any integrator
    rows, cols, h = 120, 160, 1e-4
    y, x = (np.mgrid[0:rows, 0:cols] + 0.5) * h
    r2 = (x - 0.008) ** 2 + (y - 0.006) ** 2
    big_r, depth = 0.0025, 0.0006
    a2 = 2 * big_r * depth - depth**2
    inside = r2 < a2
    root = np.sqrt(np.maximum(big_r**2 - r2, 1e-18))
    z = np.where(inside, root - np.sqrt(big_r**2 - a2), 0.0)
    gx = np.where(inside, -(x - 0.008) / root, 0.0)
    gy = np.where(inside, -(y - 0.006) / root, 0.0)
    rec = poisson_dct_neumann(gx, gy, h)
    rec -= np.median(rec[~inside])  # untouched level
    assert abs(rec.max() - depth) < 0.05 * depth
    assert np.abs(rec - z).mean() < 0.02 * depth


def test_constant_gradient_free_constant_and_bad_shapes():
    solver = PoissonSolver((10, 12))
    flat = solver.integrate(np.zeros((10, 12)), np.zeros((10, 12)))
    assert np.allclose(flat, 0.0)
    with pytest.raises(ValueError, match="gradients must be"):
        solver.integrate(np.zeros((10, 11)), np.zeros((10, 12)))
    with pytest.raises(ValueError, match="at least 2x2"):
        PoissonSolver((1, 5))
