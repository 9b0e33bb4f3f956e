# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Height map from a surface-gradient field by Poisson integration with the DCT (Neumann boundary).

A photometric sensor measures gradients, not heights, and the measured field is never exactly
integrable (noise, lookup-table error), so the height is the least-squares surface whose Laplacian
equals the divergence of the gradients. With zero normal derivative at the image border the
5-point Laplacian is diagonalised by the type-II DCT, so one forward and one inverse DCT solve it
(as gsrobotics' ``poisson_dct_neumann`` does). The solution is defined up to a constant: the DC
term is set to zero, so callers pick the offset (e.g. the level of the non-contact area).
"""

from __future__ import annotations

import numpy as np
from scipy import fft


class PoissonSolver:
    """Integrates gradient fields of one fixed shape; the DCT eigenvalues are computed once."""

    def __init__(self, shape: tuple[int, int], spacing: float = 1.0) -> None:
        rows, cols = (int(s) for s in shape)
        if rows < 2 or cols < 2:
            raise ValueError(f"PoissonSolver: shape must be at least 2x2, got {shape}")
        if not spacing > 0:
            raise ValueError(f"PoissonSolver: spacing must be positive, got {spacing}")
        self.shape = (rows, cols)
        self.spacing = float(spacing)
        ky = 2.0 * np.cos(np.pi * np.arange(rows) / rows) - 2.0
        kx = 2.0 * np.cos(np.pi * np.arange(cols) / cols) - 2.0
        denom = ky[:, None] + kx[None, :]
        denom[0, 0] = 1.0  # the DC term is free (height up to a constant); it is zeroed after the divide
        self._inv_denom = (1.0 / denom).astype(np.float32)
        self._inv_denom[0, 0] = 0.0

    def integrate(self, gx: np.ndarray, gy: np.ndarray) -> np.ndarray:
        """Height (same units as ``spacing``) whose x/y derivatives best match ``gx``, ``gy`` (dimensionless).

        ``gx[i, j]`` is dz/dx (along columns) and ``gy[i, j]`` is dz/dy (along rows) at pixel (i, j).
        """
        if gx.shape != self.shape or gy.shape != self.shape:
            raise ValueError(f"PoissonSolver.integrate: gradients must be {self.shape}, got {gx.shape} and {gy.shape}")
        gx = np.asarray(gx, dtype=np.float32)
        gy = np.asarray(gy, dtype=np.float32)
        # divergence with central differences; outside the image the gradient is taken as 0 (Neumann)
        div = np.empty(self.shape, dtype=np.float32)
        div[:, 1:-1] = gx[:, 2:] - gx[:, :-2]
        div[:, 0] = gx[:, 1] + gx[:, 0]
        div[:, -1] = -gx[:, -1] - gx[:, -2]
        div[1:-1, :] += gy[2:, :] - gy[:-2, :]
        div[0, :] += gy[1, :] + gy[0, :]
        div[-1, :] += -gy[-1, :] - gy[-2, :]
        div *= np.float32(0.5 * self.spacing)
        coeffs = fft.dctn(div, type=2, norm="ortho", workers=1)
        coeffs *= self._inv_denom
        return fft.idctn(coeffs, type=2, norm="ortho", workers=1)


def poisson_dct_neumann(gx: np.ndarray, gy: np.ndarray, spacing: float = 1.0) -> np.ndarray:
    """One-shot :meth:`PoissonSolver.integrate` (build a solver once when integrating many frames)."""
    return PoissonSolver(np.shape(gx), spacing).integrate(gx, gy)
