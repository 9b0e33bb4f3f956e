# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Volume renderer over the [-1, 1]^3 box: stratified + importance samples, OpenLRM-style compositing.

Rays are clipped to the box (slab test); half of ``samples_per_ray`` are stratified, half drawn from the
coarse weights (max-pool, avg-pool, +0.01, NeRF's inverse-CDF); all samples are merged, sorted and
composited on interval midpoints: sigma_mid, rgb_mid = means of the end points, alpha = 1 - exp(-sigma * dt),
w_i = alpha_i * prod_{j<i}(1 - alpha_j + 1e-10), rgb = sum w c + bg (1 - sum w). Density outside the box is 0.
"""

from __future__ import annotations

from collections.abc import Callable

import torch
import torch.nn.functional as F

FieldFn = Callable[[torch.Tensor], tuple[torch.Tensor, torch.Tensor]]  # points (N,M,3) -> sigma (N,M), rgb


def ray_box(origins: torch.Tensor, dirs: torch.Tensor, half: float = 1.0) -> tuple[torch.Tensor, torch.Tensor,
                                                                                       torch.Tensor]:
    """Near/far distances of rays against the cube [-half, half]^3 and a hit mask."""
    safe = torch.where(dirs.abs() < 1e-9, torch.full_like(dirs, 1e-9), dirs)
    t0 = (-half - origins) / safe
    t1 = (half - origins) / safe
    near = torch.minimum(t0, t1).amax(-1).clamp_min(0.0)
    far = torch.maximum(t0, t1).amin(-1)
    hit = far > near + 1e-6
    far = torch.where(hit, far, near)
    return near, far, hit


def sample_pdf(bins: torch.Tensor, weights: torch.Tensor, n: int, deterministic: bool) -> torch.Tensor:
    """NeRF inverse-CDF sampling: n depths per ray from piecewise-constant weights over ``bins`` edges."""
    pdf = (weights + 1e-5) / (weights + 1e-5).sum(-1, keepdim=True)
    cdf = torch.cat([torch.zeros_like(pdf[..., :1]), torch.cumsum(pdf, -1)], -1)
    shape = (*cdf.shape[:-1], n)
    if deterministic:
        u = torch.linspace(0.0, 1.0, n, device=cdf.device, dtype=cdf.dtype).expand(shape).contiguous()
    else:
        u = torch.rand(shape, device=cdf.device, dtype=cdf.dtype)
    idx = torch.searchsorted(cdf.contiguous(), u, right=True)
    below = (idx - 1).clamp(0, cdf.shape[-1] - 1)
    above = idx.clamp(0, cdf.shape[-1] - 1)
    c0, c1 = cdf.gather(-1, below), cdf.gather(-1, above)
    b0, b1 = bins.gather(-1, below), bins.gather(-1, above)
    denom = torch.where(c1 - c0 < 1e-5, torch.ones_like(c1), c1 - c0)
    return b0 + (u - c0) / denom * (b1 - b0)


def composite(depths: torch.Tensor, sigma: torch.Tensor, rgb: torch.Tensor, bg: torch.Tensor
              ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Midpoint compositing: returns rgb (..., 3), opacity (...), interval weights (..., S-1)."""
    dt = depths[..., 1:] - depths[..., :-1]
    sig_mid = 0.5 * (sigma[..., 1:] + sigma[..., :-1])
    rgb_mid = 0.5 * (rgb[..., 1:, :] + rgb[..., :-1, :])
    alpha = 1.0 - torch.exp(-sig_mid * dt)
    trans = torch.cumprod(torch.cat([torch.ones_like(alpha[..., :1]), 1.0 - alpha + 1e-10], -1), -1)[..., :-1]
    w = alpha * trans
    opacity = w.sum(-1)
    color = (w[..., None] * rgb_mid).sum(-2) + bg * (1.0 - opacity[..., None])
    return color, opacity, w


def render_rays(field: FieldFn, origins: torch.Tensor, dirs: torch.Tensor, samples_per_ray: int,
                bg_color: torch.Tensor, *, deterministic: bool = False, box_half: float = 1.0
                ) -> dict[str, torch.Tensor]:
    """Render rays (N, R, 3) through ``field`` (density already activated). Returns rgb (N, R, 3), opacity."""
    n_coarse = max(2, samples_per_ray // 2)
    n_fine = samples_per_ray - n_coarse
    near, far, hit = ray_box(origins, dirs, box_half)
    steps = torch.linspace(0.0, 1.0, n_coarse, device=origins.device, dtype=origins.dtype)
    if deterministic:
        t = steps.expand(*near.shape, n_coarse)
    else:  # stratified: jitter within each of the n_coarse bins
        t = (steps * (n_coarse - 1) + torch.rand(*near.shape, n_coarse, device=origins.device,
                                                 dtype=origins.dtype)) / n_coarse
        t, _ = t.sort(-1)
    depths = near[..., None] + (far - near)[..., None] * t

    def evaluate(d: torch.Tensor) -> tuple[torch.Tensor, torch.Tensor]:
        pts = origins[..., None, :] + dirs[..., None, :] * d[..., None]
        n, r, s, _ = pts.shape
        sigma, rgb = field(pts.reshape(n, r * s, 3))
        inside = (pts.abs() <= box_half).all(-1).reshape(n, r * s)
        sigma = torch.where(inside, sigma, torch.zeros_like(sigma))
        return sigma.reshape(n, r, s), rgb.reshape(n, r, s, 3)

    bg = bg_color.to(origins.dtype).reshape(-1, 1, 3).expand(origins.shape[0], origins.shape[1], 3)
    sigma, rgb = evaluate(depths)
    if n_fine > 0:
        _, _, w = composite(depths, sigma, rgb, bg)
        w = w.detach()
        # OpenLRM's smoothing of the coarse weights: max-pool then avg-pool (window 2) and +0.01
        flat = w.reshape(-1, 1, w.shape[-1])
        flat = F.max_pool1d(F.pad(flat, (1, 1), mode="replicate"), 2, 1)
        flat = F.avg_pool1d(flat, 2, 1) + 0.01
        fine = sample_pdf(depths.detach(), flat.reshape(w.shape), n_fine, deterministic)
        sigma_f, rgb_f = evaluate(fine)
        depths = torch.cat([depths, fine], -1)
        order = depths.argsort(-1)
        depths = depths.gather(-1, order)
        sigma = torch.cat([sigma, sigma_f], -1).gather(-1, order)
        rgb = torch.cat([rgb, rgb_f], -2).gather(-2, order[..., None].expand(*order.shape, 3))
    color, opacity, _ = composite(depths, sigma, rgb, bg)
    hitf = hit[..., None].to(color.dtype)
    color = hitf * color + (1 - hitf) * bg
    return {"rgb": color, "opacity": opacity * hit.to(opacity.dtype)}
