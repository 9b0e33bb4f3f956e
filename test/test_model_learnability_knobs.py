# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The knobs bench/learnability.py needs: finer triplanes per token, source views, kept checkpoints."""

from __future__ import annotations

import json

import pytest
import torch

from tactile_field_ros.model.checkpoint import load_checkpoint, save_checkpoint
from tactile_field_ros.model.config import get_config
from tactile_field_ros.model.dataset import write_dataset
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.toy_data import MICRO_MODEL, toy_object_samples
from tactile_field_ros.model.training import load_train_config, train
from tactile_field_ros.types import ValidationError
from tactile_field_ros_nodes.share import model_weights_dir

MICRO = MICRO_MODEL


@pytest.fixture(scope="module")
def toy_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("knobs_ds")
    write_dataset(root, toy_object_samples(3, views=4, image_size=16, grid=(12, 12, 12)), progress=False)
    return root


def micro_cfg(toy_dir, out, **kw):
    cfg = {"dataset": str(toy_dir), "out_dir": str(out), "model": MICRO, "epochs": 1, "batch_size": 1,
           "patch_size": 8, "voxel_samples": 128, "freeze": [], "progress": False, "num_threads": 1}
    cfg.update(kw)
    return cfg


def test_triplane_upsample_makes_finer_planes_from_the_same_tokens():
    torch.manual_seed(0)
    x2, x4 = TactileLRM(get_config(MICRO)), TactileLRM(get_config({**MICRO, "triplane_upsample": 4}))
    image, camera = torch.rand(2, 3, 16, 16), torch.randn(2, 16)
    assert x2.forward_planes(image, camera).shape == (2, 3, 8, 8, 8)
    planes = x4.forward_planes(image, camera)
    assert planes.shape == (2, 3, 8, 16, 16) and x4.config.triplane_high_res == 16
    assert x4.pos_embed.shape == x2.pos_embed.shape  # the transformer's tokens are unchanged
    # the field reads the finer planes and trains through them
    field = x4.tactile_field(planes, torch.rand(2, 50, 3) * 2 - 1)
    field.sum().backward()
    assert x4.upsampler.weight.grad is not None and x4.upsampler.weight.grad.abs().sum() > 0
    with pytest.raises(ValidationError, match="triplane_upsample"):
        get_config({**MICRO, "triplane_upsample": 0})


def test_a_checkpoint_without_the_upsample_key_loads_with_the_x2_upsampler(tmp_path):
    """Checkpoints written before ``triplane_upsample`` existed keep loading as the x2 networks they were."""
    stem = save_checkpoint(tmp_path / "old", TactileLRM(get_config(MICRO))).with_suffix("")
    meta = json.loads(stem.with_suffix(".json").read_text())
    meta["model"].pop("triplane_upsample", None)
    stem.with_suffix(".json").write_text(json.dumps(meta))
    model, _ = load_checkpoint(stem)
    assert model.config.triplane_upsample == 2 and tuple(model.upsampler.weight.shape[2:]) == (2, 2)


def test_shipped_checkpoints_load_with_the_upsampler_they_name():
    for name in ("tiny_tactile", "tiny_photometric_only"):
        stem = model_weights_dir() / name
        named = json.loads(stem.with_suffix(".json").read_text())["model"].get("triplane_upsample", 2)
        model, _ = load_checkpoint(stem)
        assert model.config.triplane_upsample == named
        assert tuple(model.upsampler.weight.shape[2:]) == (named, named)


def test_views_restrict_the_source_views(toy_dir, tmp_path):
    # 2 training objects x 4 views = 8 items an epoch; views [1] leaves 2 (one per object)
    train(micro_cfg(toy_dir, tmp_path / "all", max_steps=20))
    train(micro_cfg(toy_dir, tmp_path / "one", views=[1], epochs=2))
    steps = [json.loads(x)["step"] for x in (tmp_path / "one" / "metrics.jsonl").read_text().splitlines()]
    assert steps == [1, 2, 3, 4]
    assert len((tmp_path / "all" / "metrics.jsonl").read_text().splitlines()) == 8
    with pytest.raises(ValidationError, match="views: view 4 is not among the dataset's 4"):
        train(micro_cfg(toy_dir, tmp_path / "bad", views=[0, 4]))
    for bad in ([], ["0"], [-1], [True], 3):
        with pytest.raises(ValidationError, match="train config views"):
            load_train_config(micro_cfg(toy_dir, tmp_path / "bad", views=bad))


def test_keep_checkpoints_keeps_each_step_and_resume_still_uses_last(toy_dir, tmp_path):
    # views [0] of 2 training objects: 2 steps an epoch; checkpoint_every counts epochs
    cfg = micro_cfg(toy_dir, tmp_path, views=[0], epochs=6, checkpoint_every=2, keep_checkpoints=True, max_steps=4)
    train(cfg)
    kept = sorted(p.name for p in (tmp_path / "checkpoints").glob("step_*.safetensors"))
    assert kept == ["step_0000004.safetensors"]
    train({**cfg, "max_steps": None, "resume": True})
    kept = sorted(p.name for p in (tmp_path / "checkpoints").glob("step_*.safetensors"))
    assert kept == ["step_0000004.safetensors", "step_0000008.safetensors", "step_0000012.safetensors"]
    first, meta = load_checkpoint(tmp_path / "checkpoints" / "step_0000004")
    last, last_meta = load_checkpoint(tmp_path / "checkpoints" / "step_0000012")
    assert meta["train_state"]["step"] == 4 and last_meta["train_state"]["step"] == 12
    assert not (tmp_path / "checkpoints" / "step_0000004.optim.safetensors").exists()
    assert not torch.equal(first.state_dict()["upsampler.weight"], last.state_dict()["upsampler.weight"])
