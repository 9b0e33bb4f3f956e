# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Loss terms against hand-computed values, and the voxel-subset estimator against the full grid."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from tactile_field_ros.model.losses import (
    LossWeights,
    load_lpips,
    photometric_loss,
    soft_iou_loss,
    total_loss,
    volumetric_loss,
    weighted_mse,
)
from tactile_field_ros.model.voxel_sampling import sample_voxels


def test_weighted_mse_by_hand():
    target = torch.tensor([0.0, 0.0, 0.0, 0.5, 0.9])
    pred = torch.tensor([0.1, 0.0, 0.2, 0.4, 0.6])
    contact = ((0.5 - 0.4) ** 2 + (0.9 - 0.6) ** 2) / 2
    rest = (0.1 ** 2 + 0 + 0.2 ** 2) / 3
    assert float(weighted_mse(pred, target, eps=0.01)) == pytest.approx(0.8 * contact + 0.2 * rest, rel=1e-6)
    # no contact voxels at all: only the w2 term
    assert float(weighted_mse(pred[:3], target[:3], eps=0.01)) == pytest.approx(0.2 * rest, rel=1e-6)


def test_untouched_weight_scales_only_the_objects_untouched_voxels():
    # voxels: empty space (0), untouched object (the GT epsilon 0.01), touched (0.5, 0.8)
    target = torch.tensor([0.0, 0.0, 0.01, 0.01, 0.5, 0.8])
    pred = torch.tensor([0.1, 0.0, 0.6, 0.4, 0.5, 0.7])
    paper = volumetric_loss(pred, target, LossWeights())
    masked = volumetric_loss(pred, target, LossWeights(untouched_weight=0.0))
    # at 0 the untouched voxels drop out of both terms: the same as leaving them out of the batch
    keep = torch.tensor([True, True, False, False, True, True])
    dropped = volumetric_loss(pred[keep], target[keep], LossWeights())
    for key in ("wmse", "soft_iou", "volumetric"):
        assert float(masked[key]) == pytest.approx(float(dropped[key]), rel=1e-6)
    assert float(masked["wmse"]) < float(paper["wmse"])
    # a fraction weighs them in proportion, on top of the sampler's importance weights
    w = torch.tensor([2.0, 1.0, 3.0, 1.0, 1.0, 0.5])
    half = volumetric_loss(pred, target, LossWeights(untouched_weight=0.5), weights=w)
    by_hand = volumetric_loss(pred, target, LossWeights(), weights=w * torch.tensor([1, 1, 0.5, 0.5, 1, 1]))
    assert float(half["volumetric"]) == pytest.approx(float(by_hand["volumetric"]), rel=1e-6)
    for bad in (-0.1, 1.5, float("nan"), "0", True):
        with pytest.raises(ValueError, match="untouched_weight must be a number in \\[0, 1\\]"):
            LossWeights(untouched_weight=bad)


def test_soft_iou_limits():
    gt = torch.zeros(2, 1000)
    gt[:, :300] = 0.8
    taus = [0.1, 0.3, 0.5, 0.7]
    assert float(soft_iou_loss(gt, gt, taus=taus, beta=500.0)) == pytest.approx(0.0, abs=1e-3)
    disjoint = torch.zeros(2, 1000)
    disjoint[:, 500:800] = 0.8
    assert float(soft_iou_loss(disjoint, gt, taus=taus, beta=500.0)) == pytest.approx(1.0, abs=1e-3)
    # half overlap at every threshold below 0.8: IoU = 150 / 450
    half = torch.zeros(2, 1000)
    half[:, 150:450] = 0.8
    loss = float(soft_iou_loss(half, gt, taus=[0.1, 0.3, 0.5, 0.7], beta=500.0))
    assert loss == pytest.approx(1 - 150 / 450, abs=1e-3)


def test_soft_iou_is_differentiable():
    pred = torch.full((1, 100), 0.3, requires_grad=True)
    gt = torch.zeros(1, 100)
    gt[:, :50] = 0.6
    soft_iou_loss(pred, gt).backward()
    assert pred.grad is not None and pred.grad[0, :50].mean() < 0 < pred.grad[0, 50:].mean()


@pytest.mark.parametrize("contact_fraction", [0.0, 0.3])
def test_importance_weighted_voxel_subset_estimates_full_grid_losses(contact_fraction):
    rng = np.random.default_rng(0)
    shape = (30, 30, 30)
    gt = np.zeros(shape, np.float32)
    gt[10:16, 10:18, 8:14] = 0.01  # object
    gt[10:12, 10:18, 8:14] = 0.7  # contact
    pred = np.clip(gt + rng.normal(0, 0.05, shape), 0, None).astype(np.float32)
    full = volumetric_loss(torch.from_numpy(pred.reshape(1, -1)), torch.from_numpy(gt.reshape(1, -1)),
                           LossWeights(eps=0.005))
    obj = np.flatnonzero(gt.reshape(-1) > 0)
    contact = np.flatnonzero(gt.reshape(-1) > 0.005)
    estimates = {"wmse": [], "soft_iou": []}
    for _ in range(40):
        idx, w = sample_voxels(obj, gt.size, 4000, rng, object_fraction=0.5 - contact_fraction / 2,
                               contact_index=contact, contact_fraction=contact_fraction)
        if contact_fraction:  # the contact stratum is drawn as asked (plus what the others hit)
            assert np.isin(idx, contact).mean() >= contact_fraction
        p_sub = torch.from_numpy(pred.reshape(-1)[idx][None])
        g_sub = torch.from_numpy(gt.reshape(-1)[idx][None])
        est = volumetric_loss(p_sub, g_sub, LossWeights(eps=0.005), torch.from_numpy(w[None]))
        for k in estimates:
            estimates[k].append(float(est[k]))
    for k in estimates:
        assert np.mean(estimates[k]) == pytest.approx(float(full[k]), rel=0.05), k


def test_photometric_and_total_loss():
    a, b = torch.zeros(2, 3, 4, 4), torch.full((2, 3, 4, 4), 0.5)
    assert float(photometric_loss(a, b)) == pytest.approx(0.25)
    calls = []

    def fake_perceptual(x, y):
        calls.append(x.shape)
        return torch.ones(x.shape[0])

    assert float(photometric_loss(a, b, perceptual=fake_perceptual, lpips_weight=2.0)) == pytest.approx(2.25)
    assert calls == [torch.Size([2, 3, 4, 4])]
    w = LossWeights()
    assert float(total_loss(torch.tensor(2.0), torch.tensor(4.0), w)) == pytest.approx(0.25 * 2 + 0.5 * 4)
    assert load_lpips(None) is None
    with pytest.raises((ImportError, FileNotFoundError, ValueError)):
        load_lpips("/nonexistent/lpips_vgg.safetensors")


def test_voxel_sampling_refuses_bad_fractions_and_tolerates_empty_strata():
    rng = np.random.default_rng(1)
    obj = np.arange(10, 20)
    with pytest.raises(ValueError, match="> 1"):
        sample_voxels(obj, 100, 50, rng, object_fraction=0.8, contact_index=obj[:3], contact_fraction=0.5)
    with pytest.raises(ValueError, match=r"\[0, 1\]"):
        sample_voxels(obj, 100, 50, rng, object_fraction=-0.1)
    # no contact voxels: their share goes to the uniform stratum, weights still estimate the grid size
    idx, w = sample_voxels(obj, 100, 20000, rng, object_fraction=0.5, contact_index=np.zeros(0, np.int64),
                           contact_fraction=0.3)
    assert idx.shape == (20000,) and np.isin(idx, obj).mean() == pytest.approx(0.5 + 0.5 * 0.1, abs=0.02)
    assert float(w.sum()) / len(w) == pytest.approx(1.0, rel=0.05)


def test_voxel_sampling_draws_exactly_n_when_two_strata_round_up():
    # n = 3 with two halves: each rounds to 2, which must not ask for -1 uniform draws
    rng = np.random.default_rng(2)
    obj, contact = np.arange(10, 20), np.arange(10, 12)
    idx, w = sample_voxels(obj, 100, 3, rng, object_fraction=0.5, contact_index=contact, contact_fraction=0.5)
    assert idx.shape == w.shape == (3,) and np.isin(idx, obj).all()
