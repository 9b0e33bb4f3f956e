# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The same code on CUDA (skipped where no GPU is present): training with autocast, prediction vs CPU."""

from __future__ import annotations

import numpy as np
import pytest
import torch

from tactile_field_ros.model.checkpoint import load_checkpoint
from tactile_field_ros.model.dataset import write_dataset
from tactile_field_ros.model.predict import SourceCamera, predict_field
from tactile_field_ros.model.toy_data import MICRO_MODEL, look_at_c2w, toy_object_samples
from tactile_field_ros.model.training import train

pytestmark = pytest.mark.skipif(not torch.cuda.is_available(), reason="needs a CUDA GPU")
MICRO = MICRO_MODEL


@pytest.mark.parametrize("amp", [False, True])
def test_train_on_cuda_and_predict_like_cpu(tmp_path, amp):
    write_dataset(tmp_path / "ds", toy_object_samples(3, views=3, image_size=16, grid=(8, 8, 8)), progress=False)
    path = train({"dataset": str(tmp_path / "ds"), "out_dir": str(tmp_path / "run"), "model": MICRO, "epochs": 1,
                  "batch_size": 2, "patch_size": 8, "voxel_samples": 128, "freeze": [], "device": "cuda",
                  "amp": amp, "progress": False})
    gpu, _ = load_checkpoint(path, device="cuda")
    cpu, _ = load_checkpoint(path, device="cpu")
    img = np.random.default_rng(0).integers(0, 256, (16, 16, 3), dtype=np.uint8)
    cam = SourceCamera(look_at_c2w(np.array([1.2, -1.5, 0.6])), np.array([[14.0, 0, 8], [0, 14.0, 8], [0, 0, 1]]),
                       16, 16)
    for exact in (True, False):
        a = predict_field(gpu, img, cam, (10, 10, 10), exact=exact)
        b = predict_field(cpu, img, cam, (10, 10, 10), exact=exact)
        np.testing.assert_allclose(a, b, rtol=1e-3, atol=1e-4)
