# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Training knobs added for CPU budgets: the wall-clock cosine and per-parameter learning-rate factors."""

from __future__ import annotations

import json

import pytest

from tactile_field_ros.model.checkpoint import load_checkpoint
from tactile_field_ros.model.dataset import write_dataset
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.toy_data import MICRO_MODEL, toy_object_samples
from tactile_field_ros.model.training import cosine_lr, load_train_config, make_optimizer, train
from tactile_field_ros.types import ValidationError

MICRO = MICRO_MODEL


def test_time_schedule_completes_the_cosine(tmp_path) -> None:
    cfg = load_train_config({"dataset": str(tmp_path), "out_dir": str(tmp_path), "lr": 1e-3, "lr_min": 1e-5,
                             "max_minutes": 10.0, "lr_schedule": "time"})
    assert cosine_lr(50, 10**6, cfg, elapsed_s=0.0) == pytest.approx(1e-3)
    assert cosine_lr(50, 10**6, cfg, elapsed_s=300.0) == pytest.approx(0.5 * (1e-3 + 1e-5))
    assert cosine_lr(50, 10**6, cfg, elapsed_s=900.0) == pytest.approx(1e-5)
    with pytest.raises(ValidationError, match="max_minutes"):
        load_train_config({"dataset": "d", "out_dir": "o", "lr_schedule": "time"})


def test_lr_multipliers_scale_only_the_named_parameters(tmp_path) -> None:
    from tactile_field_ros.model.config import get_config

    model = TactileLRM(get_config(MICRO))
    cfg = load_train_config({"dataset": "d", "out_dir": "o", "lr": 1e-3, "freeze": [],
                             "lr_multipliers": {"pos_embed": 10.0}})
    opt = make_optimizer(model, cfg)
    by_id = {id(p): g for g in opt.param_groups for p in g["params"]}
    assert by_id[id(model.pos_embed)]["lr"] == pytest.approx(1e-2)
    assert by_id[id(model.encoder.model.pos_embed)]["lr"] == pytest.approx(1e-3)  # a prefix, not a substring
    assert sum(len(g["params"]) for g in opt.param_groups) == len(list(model.parameters()))
    with pytest.raises(ValidationError, match="lr_multipliers"):
        make_optimizer(model, load_train_config({"dataset": "d", "out_dir": "o", "lr_multipliers": {"nope": 2}}))


def test_training_applies_factors_and_resumes(tmp_path) -> None:
    write_dataset(tmp_path / "ds", toy_object_samples(3, views=3, image_size=16, grid=(8, 8, 8)), progress=False)
    cfg = {"dataset": str(tmp_path / "ds"), "out_dir": str(tmp_path / "run"), "model": MICRO, "epochs": 2,
           "batch_size": 2, "patch_size": 8, "voxel_samples": 64, "freeze": [], "progress": False, "num_threads": 1,
           "lr": 1e-3, "lr_min": 1e-3, "lr_multipliers": {"pos_embed": 10.0}, "max_steps": 2, "name": "m"}
    path = train(cfg)
    rows = [json.loads(x) for x in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    assert [r["step"] for r in rows] == [1, 2] and rows[0]["lr"] == pytest.approx(1e-3)
    assert load_checkpoint(path)[0].pos_embed.requires_grad
    train({**cfg, "max_steps": 3, "resume": True})  # the optimizer state of the factor groups loads back
    rows = [json.loads(x) for x in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    assert rows[-1]["step"] == 3



def test_checkpoints_by_wall_clock_within_an_epoch_and_resume_keeps_the_clock(tmp_path) -> None:
    """A long epoch still leaves a recent checkpoint, and a resumed time-scheduled run continues its budget."""
    write_dataset(tmp_path / "ds", toy_object_samples(3, views=3, image_size=16, grid=(8, 8, 8)), progress=False)
    cfg = {"dataset": str(tmp_path / "ds"), "out_dir": str(tmp_path / "run"), "model": MICRO, "epochs": 1,
           "batch_size": 1, "patch_size": 8, "voxel_samples": 64, "freeze": [], "progress": False, "num_threads": 1,
           "lr": 1e-3, "lr_min": 1e-5, "lr_schedule": "time", "max_minutes": 10.0, "max_steps": 3,
           "checkpoint_minutes": 1e-9, "keep_checkpoints": True, "name": "m"}
    train(cfg)
    ckpts = sorted(p.name for p in (tmp_path / "run" / "checkpoints").glob("step_*.json"))
    assert ckpts == ["step_0000001.json", "step_0000002.json", "step_0000003.json"]  # mid-epoch: the epoch has 6 steps
    first = json.loads((tmp_path / "run" / "checkpoints" / "last.json").read_text())["train_state"]
    assert first["step"] == 3 and first["elapsed_s"] > 0
    train({**cfg, "max_steps": 4, "resume": True, "checkpoint_minutes": None})
    rows = [json.loads(x) for x in (tmp_path / "run" / "metrics.jsonl").read_text().splitlines()]
    assert rows[-1]["step"] == 4 and rows[-1]["time_s"] > first["elapsed_s"]
    with pytest.raises(ValidationError, match="checkpoint_minutes"):
        load_train_config({"dataset": "d", "out_dir": "o", "checkpoint_minutes": 0})
    last = tmp_path / "run" / "checkpoints" / "last.json"
    meta = json.loads(last.read_text())
    meta["train_state"]["elapsed_s"] = "soon"
    last.write_text(json.dumps(meta))
    with pytest.raises(ValidationError, match="elapsed_s must be a finite number"):
        train({**cfg, "max_steps": 5, "resume": True})
