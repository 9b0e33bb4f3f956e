# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Training: a few real steps on the toy scene, checkpoints, resume, freezing, CLI, DDP over 2 gloo processes."""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
import torch
from safetensors.torch import load_file

from tactile_field_ros.model.checkpoint import load_checkpoint
from tactile_field_ros.model.config import get_config
from tactile_field_ros.model.dataset import write_dataset
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.toy_data import MICRO_MODEL, toy_object_samples
from tactile_field_ros.model.training import cosine_lr, load_train_config, train
from tactile_field_ros.types import ValidationError

REPO = Path(__file__).resolve().parents[1]
MICRO = MICRO_MODEL


@pytest.fixture(scope="module")
def toy_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("train_ds")
    write_dataset(root, toy_object_samples(5, views=4, image_size=16, grid=(12, 12, 12)), progress=False)
    return root


def base_cfg(toy_dir, out, **kw):
    cfg = {"dataset": str(toy_dir), "out_dir": str(out), "model": MICRO, "epochs": 1, "batch_size": 2,
           "patch_size": 8, "voxel_samples": 256, "freeze": [], "progress": False, "num_threads": 1}
    cfg.update(kw)
    return cfg


def test_train_writes_checkpoint_log_and_resumes(toy_dir, tmp_path):
    out = tmp_path / "run"
    path = train(base_cfg(toy_dir, out, epochs=2, max_steps=3, name="m"))
    assert path == out / "m.safetensors" and path.is_file() and (out / "m.json").is_file()
    lines = [json.loads(x) for x in (out / "metrics.jsonl").read_text().splitlines()]
    assert [r["step"] for r in lines] == [1, 2, 3]
    assert all(k in lines[0] for k in ("loss", "photometric", "wmse", "soft_iou", "lr"))
    assert lines[0]["lr"] == pytest.approx(5e-3)
    model, meta = load_checkpoint(path)
    assert meta["train_state"]["step"] == 3 and meta["model"]["triplane_dim"] == 8
    # resume from the last checkpoint: continues at step 4 with the optimizer state restored
    train(base_cfg(toy_dir, out, epochs=2, max_steps=5, name="m", resume=True))
    lines = [json.loads(x) for x in (out / "metrics.jsonl").read_text().splitlines()]
    assert [r["step"] for r in lines] == [1, 2, 3, 4, 5]
    assert load_checkpoint(out / "m")[1]["train_state"]["step"] == 5


def test_paper_freezing_trains_only_upsampler_and_decoder(toy_dir, tmp_path):
    first = train(base_cfg(toy_dir, tmp_path / "a", max_steps=1, name="init"))
    init, _ = load_checkpoint(first)
    paper_freeze = ["encoder", "camera_embedder", "pos_embed", "transformer"]
    path = train(base_cfg(toy_dir, tmp_path / "b", max_steps=2, init=str(first), freeze=paper_freeze, name="ft"))
    tuned, _ = load_checkpoint(path)
    before, after = init.state_dict(), tuned.state_dict()
    for key in before:
        same = torch.equal(before[key], after[key])
        if key.startswith(("upsampler.", "synthesizer.")):
            assert not same, key
        else:
            assert same, key


def test_photometric_only_mode_logs_no_field_terms(toy_dir, tmp_path):
    train(base_cfg(toy_dir, tmp_path, mode="photometric_only", max_steps=1))
    rec = json.loads((tmp_path / "metrics.jsonl").read_text().splitlines()[0])
    assert "photometric" in rec and "wmse" not in rec and rec["loss"] == pytest.approx(rec["photometric"])


def test_a_few_dozen_steps_lower_the_volumetric_loss(toy_dir, tmp_path):
    torch.manual_seed(0)
    train(base_cfg(toy_dir, tmp_path, epochs=10, max_steps=40, batch_size=4, voxel_samples=512))
    rec = [json.loads(x) for x in (tmp_path / "metrics.jsonl").read_text().splitlines()]
    def mean(key, rows):
        return sum(r[key] for r in rows) / len(rows)

    assert mean("wmse", rec[-5:]) < 0.5 * mean("wmse", rec[:5])
    assert mean("volumetric", rec[-5:]) < 0.95 * mean("volumetric", rec[:5])


def test_config_file_and_errors(toy_dir, tmp_path):
    cfg_path = tmp_path / "c.yaml"
    cfg_path.write_text(f"dataset: {toy_dir}\nout_dir: out\nmodel: tiny\nepochs: 3\n")
    cfg = load_train_config(cfg_path)
    assert cfg.out_dir == str(tmp_path / "out") and cfg.epochs == 3 and cfg.betas == (0.9, 0.95)
    with pytest.raises(ValidationError, match="unknown keys"):
        load_train_config({"dataset": "x", "out_dir": "y", "epoch": 3})
    with pytest.raises(ValidationError, match="mode"):
        load_train_config({"dataset": "x", "out_dir": "y", "mode": "rgb"})
    with pytest.raises(ValidationError, match=r"train config loss: untouched_weight must be a number in \[0, 1\], "
                                              r"got 2"):
        load_train_config({"dataset": "x", "out_dir": "y", "loss": {"untouched_weight": 2}})
    with pytest.raises(ValidationError, match="freeze"):
        train(base_cfg(toy_dir, tmp_path / "z", freeze=["decoderr"]))
    for shipped in (REPO / "tactile_field_ros/model/configs").glob("*.yaml"):
        load_train_config(shipped)


def test_cosine_schedule_ends_at_lr_min():
    cfg = load_train_config({"dataset": "x", "out_dir": "y"})
    assert cosine_lr(0, 100, cfg) == pytest.approx(5e-3)
    assert cosine_lr(50, 100, cfg) == pytest.approx((5e-3 + 1e-4) / 2)
    assert cosine_lr(100, 100, cfg) == pytest.approx(1e-4)


def test_cli_train_help_and_run(toy_dir, tmp_path):
    env = {**os.environ, "PYTHONPATH": str(REPO)}
    help_out = subprocess.run([sys.executable, "-m", "tactile_field_ros_nodes.cli", "train", "--help"],
                              capture_output=True, text=True, env=env, cwd=REPO)
    assert help_out.returncode == 0 and "CONFIG" in help_out.stdout.upper()
    cfg = tmp_path / "c.json"
    cfg.write_text(json.dumps(base_cfg(toy_dir, tmp_path / "cli", max_steps=1, name="cli")))
    run = subprocess.run([sys.executable, "-m", "tactile_field_ros_nodes.cli", "train", str(cfg), "--no-progress"],
                         capture_output=True, text=True, env=env, cwd=REPO, timeout=300)
    assert run.returncode == 0, run.stderr
    assert run.stdout.strip().endswith("cli.safetensors")
    bad = subprocess.run([sys.executable, "-m", "tactile_field_ros_nodes.cli", "train", str(tmp_path / "missing.yaml")],
                         capture_output=True, text=True, env=env, cwd=REPO)
    assert bad.returncode == 1 and "no such file" in bad.stderr


def test_ddp_two_gloo_processes_end_with_identical_weights(toy_dir, tmp_path):
    cfg = tmp_path / "ddp.json"
    cfg.write_text(json.dumps(base_cfg(toy_dir, tmp_path / "ddp", epochs=2, max_steps=3, batch_size=1,
                                       replica_checkpoints=True)))
    env = {**os.environ, "PYTHONPATH": str(REPO), "OMP_NUM_THREADS": "1"}
    run = subprocess.run([sys.executable, "-m", "torch.distributed.run", "--standalone", "--nproc_per_node", "2",
                          "-m", "tactile_field_ros_nodes.cli", "train", str(cfg), "--no-progress"],
                         capture_output=True, text=True, env=env, cwd=REPO, timeout=300)
    assert run.returncode == 0, run.stderr[-3000:]
    r0 = load_file(str(tmp_path / "ddp" / "replica_0.safetensors"))
    r1 = load_file(str(tmp_path / "ddp" / "replica_1.safetensors"))
    final = load_file(str(tmp_path / "ddp" / "model.safetensors"))
    assert r0.keys() == r1.keys() == final.keys()
    for k in r0:
        assert torch.equal(r0[k], r1[k]), k
    # the replicas trained on different samples (DistributedSampler), so equality needs the gradient
    # all-reduce; and training moved them away from the (seeded) initial weights
    torch.manual_seed(0)
    init = TactileLRM(get_config(MICRO)).state_dict()
    assert all(torch.equal(final[k], r0[k]) for k in r0)
    assert not torch.equal(init["upsampler.weight"], r0["upsampler.weight"])


def test_autocast_bfloat16_on_cpu_trains(toy_dir, tmp_path):
    path = train(base_cfg(toy_dir, tmp_path, max_steps=2, amp=True))
    model, _ = load_checkpoint(path)
    assert all(torch.isfinite(p).all() for p in model.parameters())
    assert all(p.dtype == torch.float32 for p in model.parameters())  # autocast keeps fp32 master weights
