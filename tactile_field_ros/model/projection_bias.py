# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A camera-projection prior for the triplane transformer's cross-attention (an option; off in OpenLRM presets).

Why: an LRM learns *where* in the image each triplane cell should look only through its learned tokens and
attention, which takes Objaverse-scale training. The tiny CPU model never got there: after ~2000 steps both
its photometric-only and its tactile fields were nearly the same centred blob for every input (the geometry
reads like the mean shape). This module hands the transformer that geometry instead: each low-resolution
triplane cell covers a line through the box along the plane's free axis; projected with the source camera,
the line falls on some image patches, and the cross-attention logits of that token get the additive bias
``-d^2 / (2 sigma^2)``, with d the distance (in patch units) from a patch centre to the projected line. The
CLS token gets 0 (global context stays reachable). Attention, weights and key layout are unchanged: the
bias is a mask computed from the camera alone, so an OpenLRM checkpoint loads as before and sigma = 0 turns
it off.

Conventions follow ``camera.py`` (16-d OpenLRM camera, normalized intrinsics) and ``triplane.py`` (plane 0
reads (x, y), plane 1 (x, z), plane 2 (z, y); a plane's columns index its first coordinate, rows its second).
"""

from __future__ import annotations

import torch

# which point coordinate a plane's columns, rows and free axis are (triplane.sample_triplane's layout)
_PLANE_AXES = ((0, 1, 2), (0, 2, 1), (2, 1, 0))


def triplane_cell_lines(resolution: int, samples: int, device: torch.device | None = None,
                        dtype: torch.dtype = torch.float32) -> torch.Tensor:
    """Points (3 * r * r, samples, 3) along the free axis of every low-res triplane cell (plane-major, row-major).

    The order equals the transformer's token order (``TactileLRM.upsample`` reshapes tokens as (3, r, r)).
    """
    centres = -1.0 + (torch.arange(resolution, device=device, dtype=dtype) + 0.5) * 2.0 / resolution
    along = -1.0 + (torch.arange(samples, device=device, dtype=dtype) + 0.5) * 2.0 / samples
    rows, cols = torch.meshgrid(centres, centres, indexing="ij")
    planes = []
    for col_axis, row_axis, free_axis in _PLANE_AXES:
        pts = torch.zeros(resolution, resolution, samples, 3, device=device, dtype=dtype)
        pts[..., col_axis] = cols[..., None]
        pts[..., row_axis] = rows[..., None]
        pts[..., free_axis] = along
        planes.append(pts.reshape(-1, samples, 3))
    return torch.cat(planes)


def project_points(camera: torch.Tensor, points: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Normalized image coordinates (N, ..., 2) and depths (N, ...) of points (..., 3) in N 16-d cameras."""
    n = camera.shape[0]
    flat = points.reshape(-1, 3).to(camera.dtype)
    uv, depth = project_per_camera(camera, flat[None].expand(n, -1, -1))
    shape = points.shape[:-1]
    return uv.reshape(n, *shape, 2), depth.reshape(n, *shape)


def project_per_camera(camera: torch.Tensor, points: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
    """Normalized image coordinates (N, M, 2) and depths (N, M) of points (N, M, 3), row n in camera n.

    The camera feature holds the OpenGL camera-to-world top rows (camera looks down -z) and normalized
    (fx, fy, cx, cy); image u runs right and v down, as ``camera.pixel_rays`` casts them. A point behind the
    camera (depth <= 0) gets a finite but meaningless (u, v): ``cross_attention_bias`` masks it by its depth;
    ``pixel_features`` reads the image border there and also gets the depth itself.
    """
    n = camera.shape[0]
    c2w = camera[:, :12].reshape(n, 3, 4)
    rot_gl, origin = c2w[:, :, :3], c2w[:, :, 3]
    local = torch.einsum("nji,nmj->nmi", rot_gl, points - origin[:, None])  # R^T (p - t), OpenGL axes
    x, y, depth = local[..., 0], -local[..., 1], -local[..., 2]  # to OpenCV: y down, z forward
    safe = depth.clamp_min(1e-6)
    fx, fy, cx, cy = (camera[:, 12 + i, None] for i in range(4))
    return torch.stack([fx * x / safe + cx, fy * y / safe + cy], dim=-1), depth


def cross_attention_bias(camera: torch.Tensor, resolution: int, patch_grid: int, sigma: float,
                         samples: int = 8) -> torch.Tensor:
    """Additive logits (N, 3 * r * r, 1 + G * G) for triplane tokens attending to [CLS, G x G patches]."""
    if sigma <= 0:
        raise ValueError(f"cross_attention_bias: sigma must be > 0, got {sigma}")
    lines = triplane_cell_lines(resolution, samples, camera.device, camera.dtype)
    uv, depth = project_points(camera, lines)  # (N, T, K, 2), (N, T, K)
    grid = uv * patch_grid  # patch units: patch (i, j) covers [j, j + 1) x [i, i + 1)
    centres = torch.arange(patch_grid, device=camera.device, dtype=camera.dtype) + 0.5
    du = (grid[..., 0, None] - centres) ** 2  # (N, T, K, G) over columns j
    dv = (grid[..., 1, None] - centres) ** 2  # over rows i
    d2 = dv[..., :, None] + du[..., None, :]  # (N, T, K, G_rows, G_cols)
    d2 = torch.where((depth > 1e-3)[..., None, None], d2, torch.full_like(d2, float("inf")))
    nearest = d2.amin(dim=2).flatten(2)  # (N, T, G*G), row-major as the encoder's patch tokens
    bias = (-nearest / (2.0 * sigma * sigma)).clamp_min(-1e4)  # a finite floor: softmax never sees all -inf
    return torch.cat([torch.zeros_like(bias[..., :1]), bias], dim=-1)
