# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""bench/kind_from_image.py --save-network: the trained encoder and classifier become a network's kind head."""

from __future__ import annotations

import dataclasses
import subprocess
import sys
from pathlib import Path

import numpy as np
import torch

from tactile_field_ros.kinds import KINDS
from tactile_field_ros.model.checkpoint import load_checkpoint, save_checkpoint
from tactile_field_ros.model.dataset import write_dataset
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.toy_data import MICRO_MODEL, toy_object_samples

BENCH = Path(__file__).resolve().parents[1] / "bench" / "kind_from_image.py"


def _run(*args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(BENCH), *args], capture_output=True, text=True, timeout=300)


def test_save_network_carries_the_trained_encoder_and_classifier(tmp_path):
    samples = toy_object_samples(6, views=4, image_size=16, grid=(8, 8, 8), test_fraction=0.34)
    samples = [dataclasses.replace(s, kind=KINDS[i % len(KINDS)]) for i, s in enumerate(samples)]
    write_dataset(tmp_path / "ds", samples, progress=False)
    torch.manual_seed(123)  # not the bench's seed: a fresh init there differs from these weights
    source = TactileLRM({**MICRO_MODEL, "kind_head": True})
    save_checkpoint(tmp_path / "arch", source, train_state={"step": 3})
    done = _run(str(tmp_path / "arch"), str(tmp_path / "ds"), "--epochs", "2", "--batch", "4", "--from-scratch",
                "--save-network", str(tmp_path / "pre"))
    assert done.returncode == 0, done.stderr[-2000:]
    assert "epoch 2: loss" in done.stdout and f"wrote {tmp_path / 'pre.safetensors'}" in done.stdout
    network, meta = load_checkpoint(tmp_path / "pre")
    assert meta["model"] == source.config.to_dict() and meta["train_state"]["step"] == 0
    assert meta["train_state"]["kind_pretraining"]["epochs"] == 2
    trained = {k: v for k, v in network.state_dict().items()}
    fresh = source.state_dict()
    # the encoder and the classifier were trained, and the other parts start fresh, not from the source's weights
    for prefix in ("encoder.", "kind_head.classifier."):
        keys = [k for k in trained if k.startswith(prefix)]
        assert keys and any(not torch.equal(trained[k], fresh[k]) for k in keys), prefix
    assert not torch.equal(trained["synthesizer.decoder.net.0.weight"], fresh["synthesizer.decoder.net.0.weight"])
    images = torch.from_numpy(np.stack([s.images[0] for s in samples])).float() / 255.0
    with torch.no_grad():
        logits = network.kind_logits(network.encode_image(images))
    assert logits.shape == (len(samples), len(KINDS))


def test_save_network_needs_a_kind_head(tmp_path):
    write_dataset(tmp_path / "ds", toy_object_samples(3, views=2, image_size=16, grid=(8, 8, 8)), progress=False)
    save_checkpoint(tmp_path / "plain", TactileLRM(MICRO_MODEL), train_state={"step": 1})
    done = _run(str(tmp_path / "plain"), str(tmp_path / "ds"), "--epochs", "1", "--save-network", str(tmp_path / "x"))
    assert done.returncode != 0 and "has no kind head" in done.stderr
    assert not (tmp_path / "x.safetensors").exists()


def test_steps_and_eval_every_cut_a_run_short_and_a_kind_head_is_the_start(tmp_path):
    samples = toy_object_samples(4, views=3, image_size=16, grid=(8, 8, 8), test_fraction=0.25)
    samples = [dataclasses.replace(s, kind=KINDS[i % len(KINDS)]) for i, s in enumerate(samples)]
    write_dataset(tmp_path / "ds", samples, progress=False)
    save_checkpoint(tmp_path / "kinded", TactileLRM({**MICRO_MODEL, "kind_head": True}), train_state={"step": 2})
    done = _run(str(tmp_path / "kinded"), str(tmp_path / "ds"), "--batch", "1", "--steps", "5", "--eval-every", "2")
    assert done.returncode == 0, done.stderr[-2000:]
    lines = [line.split(":")[0] for line in done.stdout.splitlines() if ": loss" in line]
    assert lines == ["step 2", "step 4", "epoch 1 (stopped at step 5)"]
    assert "the head starts from" in done.stdout
    bad = _run(str(tmp_path / "kinded"), str(tmp_path / "ds"), "--steps", "0")
    assert bad.returncode != 0 and "--steps and --eval-every must be >= 1" in bad.stderr
