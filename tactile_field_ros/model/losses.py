# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
r"""Training losses of the paper (§III-B-1), each its own function.

All volumetric terms accept optional per-sample ``weights``: the training loop evaluates the field on a
random subset of voxels instead of all 100^3 (see ``voxel_sampling.py``), and the weights are the inverse
sampling probabilities, so weighted sums estimate the full-grid sums of the paper's equations.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import torch

# Our choice (the paper gives neither): 8 thresholds over the pressure range, the first below the
# ground truth's epsilon (0.01, fusion.field.DEFAULT_EPS) so that one level is the whole object, and a beta
# sharp enough to separate 0 from epsilon there (sigmoid(500 * -0.005) = 0.08 vs 0.92).
DEFAULT_TAUS: tuple[float, ...] = (0.005, 0.05, 0.15, 0.25, 0.35, 0.45, 0.55, 0.65)
DEFAULT_BETA = 500.0
#: a contact (touched) voxel has S > CONTACT_EPS: above the GT epsilon 0.01 of untouched voxels, safe in float16
CONTACT_EPS = 0.02


@dataclass(frozen=True)
class LossWeights:
    """The paper's loss weights (§III-B-2) and the constants of the terms."""

    w1: float = 0.8  # contact voxels (S > eps) in the weighted MSE
    w2: float = 0.2  # the rest
    lambda1: float = 0.5  # weighted MSE inside L_v
    lambda2: float = 1.0  # soft IoU inside L_v
    lambda3: float = 0.25  # photometric loss
    lambda4: float = 0.5  # volumetric loss
    eps: float = CONTACT_EPS  # contact: S > eps
    beta: float = DEFAULT_BETA
    taus: tuple[float, ...] = DEFAULT_TAUS
    lpips_weight: float = 1.0
    # Weight of the object's untouched voxels (0 < S <= eps) in both volumetric terms; 1 is the paper's.
    # Eq. 5 gives them the epsilon level because no press reached them, which says nothing of what a press
    # there would feel, and where the presses landed cannot be seen in the image: at 1 the best field under
    # MSE is the part's level times its press coverage. Below 1 the field is taught the level a press would
    # feel, on every surface (measured against 1 in weights/EVALUATION.md).
    untouched_weight: float = 1.0
    # Weight of the kind cross-entropy (kind_head.kind_loss) for a model with a kind head; not in the paper.
    # At 0.5 the untrained head's loss (ln 3 = 1.1) starts about as large as lambda4 * L_v.
    lambda_kind: float = 0.5

    def __post_init__(self) -> None:
        u = self.untouched_weight
        if isinstance(u, bool) or not isinstance(u, int | float) or not (math.isfinite(u) and 0.0 <= u <= 1.0):
            raise ValueError(f"untouched_weight must be a number in [0, 1], got {u!r}")
        k = self.lambda_kind
        if isinstance(k, bool) or not isinstance(k, int | float) or not (math.isfinite(k) and k >= 0.0):
            raise ValueError(f"lambda_kind must be a finite number >= 0, got {k!r}")


def _weighted_mean(values: torch.Tensor, weights: torch.Tensor | None, mask: torch.Tensor) -> torch.Tensor:
    w = mask.to(values.dtype) if weights is None else weights * mask.to(values.dtype)
    return (values * w).sum() / w.sum().clamp_min(1e-12)


def weighted_mse(pred: torch.Tensor, target: torch.Tensor, *, eps: float = CONTACT_EPS, w1: float = 0.8,
                 w2: float = 0.2, weights: torch.Tensor | None = None) -> torch.Tensor:
    r"""Weighted MSE between predicted and ground-truth tactile fields (paper eq. 9).

    .. math::
        \mathcal{L}_{wMSE} = \frac{w_1}{A}\sum_{i: S_i > \epsilon} (\hat S_i - S_i)^2
                           + \frac{w_2}{B}\sum_{i: S_i \le \epsilon} (\hat S_i - S_i)^2

    with A and B the numbers of contact and non-contact voxels (the paper writes the two cases of one
    expression; we sum them, which is what balancing the classes means). A class that is absent contributes 0.
    """
    err = (pred - target) ** 2
    contact = target > eps
    total = err.new_zeros(())
    if bool(contact.any()):
        total = total + w1 * _weighted_mean(err, weights, contact)
    if bool((~contact).any()):
        total = total + w2 * _weighted_mean(err, weights, ~contact)
    return total


def soft_iou_loss(pred: torch.Tensor, target: torch.Tensor, *, taus: Sequence[float] = DEFAULT_TAUS,
                  beta: float = DEFAULT_BETA, weights: torch.Tensor | None = None) -> torch.Tensor:
    r"""Differentiable IoU loss over the superlevel sets of 8 thresholds (paper eq. 10).

    .. math::
        \hat O_{ij} = \mathrm{sigmoid}(\beta(\hat S_i - \tau_j)),\quad O_{ij} = \mathrm{sigmoid}(\beta(S_i - \tau_j))

        \mathcal{L}_{IoU} = 1 - \frac{1}{8}\sum_{j=1}^{8}
            \frac{\sum_i \hat O_{ij} O_{ij}}{\sum_i (\hat O_{ij} + O_{ij} - \hat O_{ij} O_{ij})}

    Inputs of any shape (the voxels, per object); computed per leading batch item and averaged when
    ``pred`` has a batch dimension (N, M).
    """
    tau = torch.as_tensor(list(taus), dtype=pred.dtype, device=pred.device)
    p = pred.reshape(pred.shape[0], -1) if pred.dim() > 1 else pred.reshape(1, -1)
    t = target.reshape(p.shape)
    w = None if weights is None else weights.reshape(p.shape)
    o_hat = torch.sigmoid(beta * (p[..., None] - tau))
    o = torch.sigmoid(beta * (t[..., None] - tau))
    inter = o_hat * o
    union = o_hat + o - inter
    if w is not None:
        inter, union = inter * w[..., None], union * w[..., None]
    iou = inter.sum(1) / union.sum(1).clamp_min(1e-12)  # (N, 8)
    return 1.0 - iou.mean()


PerceptualFn = Callable[[torch.Tensor, torch.Tensor], torch.Tensor]


def photometric_loss(pred_rgb: torch.Tensor, target_rgb: torch.Tensor, *, perceptual: PerceptualFn | None = None,
                     lpips_weight: float = 1.0) -> torch.Tensor:
    r"""Photometric loss on rendered patches (LRM, paper §III-B-1), averaged over views.

    .. math::
        \mathcal{L}_p = \frac{1}{V}\sum_v \mathrm{MSE}(\hat I_v, I_v) + \lambda_{lpips}\,\mathrm{LPIPS}(\hat I_v, I_v)

    Images (..., 3, h, w) in [0, 1]. LPIPS is used only when ``perceptual`` is given (its weights must be
    supplied locally, see :func:`load_lpips`); otherwise the term is the MSE alone.
    """
    loss = torch.mean((pred_rgb - target_rgb) ** 2)
    if perceptual is not None:
        flat_p = pred_rgb.reshape(-1, *pred_rgb.shape[-3:])
        flat_t = target_rgb.reshape(-1, *target_rgb.shape[-3:])
        loss = loss + lpips_weight * perceptual(flat_p, flat_t).mean()
    return loss


def untouched_weighted(target: torch.Tensor, weights: torch.Tensor | None, eps: float,
                       untouched_weight: float) -> torch.Tensor | None:
    """``weights`` (ones when None) scaled by ``untouched_weight`` on the object's untouched voxels (0 < S <= eps)."""
    if untouched_weight == 1.0:
        return weights
    base = torch.ones_like(target) if weights is None else weights
    untouched = (target > 0) & (target <= eps)
    return torch.where(untouched, base * untouched_weight, base)


def volumetric_loss(pred: torch.Tensor, target: torch.Tensor, w: LossWeights,
                    weights: torch.Tensor | None = None) -> dict[str, torch.Tensor]:
    r"""L_v = lambda1 L_wMSE + lambda2 L_IoU (paper eq. 8); returns the terms and their sum ``volumetric``.

    The object's untouched voxels count ``w.untouched_weight`` times (see :class:`LossWeights`).
    """
    weights = untouched_weighted(target, weights, w.eps, w.untouched_weight)
    wmse = weighted_mse(pred, target, eps=w.eps, w1=w.w1, w2=w.w2, weights=weights)
    iou = soft_iou_loss(pred, target, taus=w.taus, beta=w.beta, weights=weights)
    return {"wmse": wmse, "soft_iou": iou, "volumetric": w.lambda1 * wmse + w.lambda2 * iou}


def total_loss(photometric: torch.Tensor | None, volumetric: torch.Tensor | None, w: LossWeights,
               kind: torch.Tensor | None = None) -> torch.Tensor:
    r"""L = lambda3 L_p + lambda4 L_v (paper eq. 11) [+ lambda_kind L_kind]; a missing term (None) is left out."""
    if photometric is None and volumetric is None:
        raise ValueError("total_loss: both terms are None")
    out = 0.0
    if photometric is not None:
        out = out + w.lambda3 * photometric
    if volumetric is not None:
        out = out + w.lambda4 * volumetric
    if kind is not None:
        out = out + w.lambda_kind * kind
    return out  # type: ignore[return-value]


def load_lpips(weights_path: str | None, net: str = "vgg") -> PerceptualFn | None:
    """LPIPS built by the ``lpips`` package from a *local* ``.safetensors`` state dict, or None.

    The whole LPIPS state dict (backbone + linear heads) must be in the file: the network is constructed
    with random, non-downloaded parts and then loaded, so nothing is fetched at run time and nothing is
    unpickled. Returns None when no path is given (the photometric loss is then the MSE alone); raises a
    clear error when a path is given but the package or the file is missing.
    """
    if not weights_path:
        return None
    try:
        import lpips  # type: ignore[import-not-found]
    except ImportError as exc:
        raise ImportError("LPIPS requested (lpips_weights set) but the 'lpips' package is not installed") from exc
    from tactile_field_ros.model.weights_io import read_tensor_file

    if not str(weights_path).endswith(".safetensors"):
        raise ValueError(f"lpips_weights: {weights_path} must be a .safetensors state dict")
    model = lpips.LPIPS(net=net, pretrained=False, pnet_rand=True, verbose=False)
    model.load_state_dict(read_tensor_file(weights_path), strict=True)
    model.eval().requires_grad_(False)

    def perceptual(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
        model.to(pred.device)
        return model(pred, target, normalize=True)

    return perceptual
