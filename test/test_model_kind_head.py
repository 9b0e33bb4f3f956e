# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The kind head: read from the CLS token, supervised by the dataset's kind labels, conditioning the transformer."""

from __future__ import annotations

import dataclasses
import json

import numpy as np
import pytest
import torch
import torch.nn.functional as F

from tactile_field_ros.kinds import KINDS
from tactile_field_ros.model.checkpoint import load_checkpoint, save_checkpoint
from tactile_field_ros.model.dataset import TactileFieldDataset, write_dataset
from tactile_field_ros.model.kind_head import UNKNOWN_KIND, kind_index, kind_loss
from tactile_field_ros.model.losses import LossWeights, total_loss
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.predict import predict_kind
from tactile_field_ros.model.toy_data import MICRO_MODEL, toy_object_samples
from tactile_field_ros.model.training import MAX_KIND_BATCH, TrainConfig, train
from tactile_field_ros.types import ValidationError

KIND_MODEL = {**MICRO_MODEL, "kind_head": True}


def coloured_kind_samples(n: int) -> list:
    """Toy balls labelled by their colour's strongest channel (what even a 16 px image shows plainly)."""
    samples = toy_object_samples(n, views=4, image_size=16, grid=(12, 12, 12), test_fraction=0.0)
    out = []
    for s in samples:
        pixels = s.images.transpose(0, 2, 3, 1).reshape(-1, 3).astype(float)
        ball = pixels[pixels.min(-1) < 250]  # the white background left out
        out.append(dataclasses.replace(s, kind=KINDS[int(np.argmax(ball.mean(0)))]))
    return out


def test_kind_index_follows_the_shared_order_and_marks_anything_else_unknown():
    assert [kind_index(k) for k in KINDS] == [0, 1, 2]
    for other in ("Plant", "", None, 3, "mug"):
        assert kind_index(other) == UNKNOWN_KIND


def test_kind_loss_is_cross_entropy_over_the_labelled_samples_only():
    logits = torch.tensor([[2.0, 0.0, -1.0], [0.0, 1.0, 0.0], [5.0, 5.0, 5.0]], requires_grad=True)
    labels = torch.tensor([0, UNKNOWN_KIND, 2])
    expected = F.cross_entropy(logits[[0, 2]], torch.tensor([0, 2]))
    assert float(kind_loss(logits, labels).detach()) == pytest.approx(float(expected.detach()))
    none = kind_loss(logits, torch.full((3,), UNKNOWN_KIND))
    assert float(none.detach()) == 0.0
    none.backward()  # still part of the graph: every parameter gets a (zero) gradient
    assert logits.grad is not None and float(logits.grad.abs().sum()) == 0.0


def test_total_loss_adds_the_kind_term_with_its_weight():
    w = LossWeights(lambda_kind=0.25)
    p, v, k = torch.tensor(0.4), torch.tensor(1.0), torch.tensor(2.0)
    assert float(total_loss(p, v, w, k)) == pytest.approx(w.lambda3 * 0.4 + w.lambda4 * 1.0 + 0.25 * 2.0)
    assert float(total_loss(p, v, w)) == pytest.approx(w.lambda3 * 0.4 + w.lambda4 * 1.0)
    for bad in (-0.1, float("nan"), True):
        with pytest.raises(ValueError, match="lambda_kind"):
            LossWeights(lambda_kind=bad)


def test_the_kind_read_conditions_the_triplanes_once_its_embedding_is_trained():
    torch.manual_seed(0)
    model = TactileLRM(KIND_MODEL).eval()
    image, camera = torch.rand(2, 3, 16, 16), torch.randn(2, 16)
    with torch.no_grad():
        out = model(image, camera)
        assert out["kind_logits"].shape == (2, len(KINDS))
        tokens = model.encode_image(image)
        plant, heavy = torch.tensor([[9.0, 0, 0]] * 2), torch.tensor([[0, 0, 9.0]] * 2)
        # a fresh head's embedding is zero: it leaves the conditioning as it was
        assert torch.equal(model.triplane_tokens(tokens, camera, plant), model.triplane_tokens(tokens, camera, heavy))
        torch.nn.init.normal_(model.kind_head.embed.weight)
        assert not torch.allclose(model.triplane_tokens(tokens, camera, plant),
                                  model.triplane_tokens(tokens, camera, heavy))
        # without logits given, the model conditions on its own reading of the image
        own = model.triplane_tokens(tokens, camera, model.kind_logits(tokens))
        assert torch.equal(model.triplane_tokens(tokens, camera), own)
    assert "kind_logits" not in TactileLRM(MICRO_MODEL)(image, camera)


def test_predict_kind_and_a_checkpoint_round_trip(tmp_path):
    torch.manual_seed(1)
    model = TactileLRM(KIND_MODEL)
    image = (np.random.default_rng(0).random((16, 16, 3)) * 255).astype(np.uint8)
    read = predict_kind(model, image)
    assert list(read) == list(KINDS) and sum(read.values()) == pytest.approx(1.0)
    save_checkpoint(tmp_path / "k", model)
    loaded, meta = load_checkpoint(tmp_path / "k")
    assert meta["model"]["kind_head"] is True
    assert predict_kind(loaded, image) == pytest.approx(read)
    assert predict_kind(TactileLRM(MICRO_MODEL), image) is None


def test_dataset_items_carry_the_kind_class(tmp_path):
    samples = coloured_kind_samples(4)
    samples[-1] = dataclasses.replace(samples[-1], kind="mug")  # a capture's own label: trains no kind
    write_dataset(tmp_path, samples, progress=False)
    data = TactileFieldDataset(tmp_path, "train", side_views=1, voxel_samples=64)
    got = [int(data[i * len(data.views)]["kind"]) for i in range(4)]
    assert got == [kind_index(s.kind) for s in samples[:3]] + [UNKNOWN_KIND]


def test_training_teaches_the_head_the_kinds_and_logs_its_loss(tmp_path):
    write_dataset(tmp_path / "ds", coloured_kind_samples(9), progress=False)
    torch.manual_seed(0)
    cfg = {"dataset": str(tmp_path / "ds"), "out_dir": str(tmp_path / "run"), "model": KIND_MODEL, "epochs": 20,
           "max_steps": 150, "batch_size": 4, "lr": 3e-4, "patch_size": 8, "voxel_samples": 256, "freeze": [],
           "progress": False, "num_threads": 1, "loss": {"lambda_kind": 2.0}}
    train(cfg)
    rec = [json.loads(x) for x in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    assert all("kind" in r for r in rec)
    first, last = np.mean([r["kind"] for r in rec[:5]]), np.mean([r["kind"] for r in rec[-5:]])
    assert first > 0.9 and last < 0.6 * first, (first, last)
    # the trained head reads the kinds of its training images better than chance (1/3)
    model, _ = load_checkpoint(tmp_path / "run" / "model")
    data = TactileFieldDataset(tmp_path / "ds", "train", side_views=0, voxel_samples=8)
    right = [max(predict_kind(model, data[i]["image"]).items(), key=lambda kv: kv[1])[0] == KINDS[int(data[i]["kind"])]
             for i in range(len(data))]
    assert np.mean(right) > 0.6, np.mean(right)


def test_extra_kind_images_are_read_by_the_encoder_and_head_alone(tmp_path):
    torch.manual_seed(2)
    model = TactileLRM(KIND_MODEL).eval()
    image, camera, extra = torch.rand(1, 3, 16, 16), torch.randn(1, 16), torch.rand(5, 3, 16, 16)
    with torch.no_grad():
        out = model(image, camera, kind_images=extra)
        assert torch.allclose(out["extra_kind_logits"], model.kind_logits(model.encode_image(extra)))
        assert torch.allclose(out["kind_logits"], model(image, camera)["kind_logits"])
    with pytest.raises(ValueError, match="without a kind head"):
        TactileLRM(MICRO_MODEL)(image, camera, kind_images=extra)
    write_dataset(tmp_path, coloured_kind_samples(3), progress=False)
    data = TactileFieldDataset(tmp_path, "train", side_views=1, voxel_samples=16)
    for i in (0, 5, len(data) - 1):
        image_i, kind_i = data.source_image(i)
        assert torch.equal(image_i, data[i]["image"]) and kind_i == int(data[i]["kind"])


@pytest.mark.parametrize("bad", [-1, True, 1.5, MAX_KIND_BATCH + 1])
def test_kind_batch_is_refused_outside_its_range(tmp_path, bad):
    with pytest.raises(ValidationError, match="kind_batch"):
        TrainConfig(dataset=str(tmp_path), out_dir=str(tmp_path), kind_batch=bad)


def test_kind_batch_without_a_kind_head_is_refused_before_a_run_folder_is_written(tmp_path):
    write_dataset(tmp_path / "ds", coloured_kind_samples(3), progress=False)
    with pytest.raises(ValidationError, match="kind_batch: 4 images a step .* no kind head"):
        train({"dataset": str(tmp_path / "ds"), "out_dir": str(tmp_path / "run"), "model": MICRO_MODEL,
               "max_steps": 1, "progress": False, "num_threads": 1, "kind_batch": 4})
    assert not (tmp_path / "run").exists()


def test_more_kind_images_a_step_teach_the_kind_that_one_image_a_step_does_not(tmp_path):
    write_dataset(tmp_path / "ds", coloured_kind_samples(9), progress=False)
    data = TactileFieldDataset(tmp_path / "ds", "train", side_views=0, voxel_samples=8)
    accuracy = {}
    for extra in (0, 16):
        torch.manual_seed(0)
        out = tmp_path / f"extra_{extra}"
        train({"dataset": str(tmp_path / "ds"), "out_dir": str(out), "model": KIND_MODEL, "epochs": 50,
               "max_steps": 150, "batch_size": 1, "lr": 3e-4, "patch_size": 8, "voxel_samples": 256, "freeze": [],
               "progress": False, "num_threads": 1, "kind_batch": extra})
        model, meta = load_checkpoint(out / "model")
        assert meta["extra"]["train_config"]["kind_batch"] == extra
        read = [max(predict_kind(model, data[i]["image"]).items(), key=lambda kv: kv[1])[0] for i in range(len(data))]
        accuracy[extra] = np.mean([r == KINDS[int(data[i]["kind"])] for i, r in enumerate(read)])
    assert accuracy[16] > 0.8 and accuracy[16] > accuracy[0] + 0.2, accuracy
