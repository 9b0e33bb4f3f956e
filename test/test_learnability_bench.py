# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The learnability benches' recipes stay valid training configs, and rung 1's regions partition the grid."""

from __future__ import annotations

import json
import re
import sys

import numpy as np
import pytest

from tactile_field_ros.evaluation.report import EVAL_TAUS
from tactile_field_ros.model.config import get_config
from tactile_field_ros.model.losses import DEFAULT_TAUS
from tactile_field_ros.model.training import load_train_config


@pytest.fixture(scope="module")
def bench(load_bench):
    return load_bench("learnability")


@pytest.fixture(scope="module")
def scale_bench(load_bench):
    return load_bench("learnability_scale")


def test_every_variant_is_a_valid_config_with_its_one_change(bench, tmp_path):
    base = bench.base_config(tmp_path / "ds", tmp_path / "out", steps=300, every=100)
    table = bench.variants(base)
    configs = {name: load_train_config({**base, **over}) for name, over in table.items()}
    ref = configs["base"]
    assert ref.views == [0] and ref.init is None and ref.freeze == [] and ref.epochs == 300
    assert ref.keep_checkpoints and ref.resume is True and ref.num_threads == 1 and ref.lr_schedule == "steps"
    assert get_config(ref.model).triplane_high_res == 32 and ref.loss_weights().taus == DEFAULT_TAUS
    assert get_config(configs["planes64"].model).triplane_high_res == 64
    assert get_config(configs["planes64"].model).triplane_low_res == get_config(ref.model).triplane_low_res
    assert configs["iou_taus_to_0.9"].loss_weights().taus == EVAL_TAUS
    assert configs["voxels_x4"].voxel_samples == 4 * ref.voxel_samples
    combined = configs["combined"]
    assert (get_config(combined.model).triplane_high_res, combined.loss_weights().taus, combined.voxel_samples) == (
        64, EVAL_TAUS, 4 * ref.voxel_samples)
    c32 = configs["combined_32"]
    assert (c32.model, c32.loss_weights().taus, c32.voxel_samples) == (ref.model, EVAL_TAUS, 4 * ref.voxel_samples)
    # one change each: everything else equals base
    changed = {"planes64": "model", "iou_taus_to_0.9": "loss", "voxels_x4": "voxel_samples", "steps_x2": "epochs"}
    for name, key in changed.items():
        other = vars(configs[name])
        assert [k for k in vars(ref) if vars(ref)[k] != other[k]] == [key]
    assert configs["steps_x2"].epochs == 600
    # the object-frame rows each make one change on combined (object_frame: the frame, then one more each)
    obj = configs["object_frame"]
    assert get_config(obj.model).network_frame == "object" and get_config(combined.model).network_frame == "source"
    assert [k for k in vars(combined) if vars(combined)[k] != vars(obj)[k]] == ["model"]
    assert configs["combined_wmse_x4"].loss_weights().lambda1 == 4 * ref.loss_weights().lambda1
    assert configs["object_frame_wmse_x4"].loss_weights().lambda1 == 4 * ref.loss_weights().lambda1
    assert get_config(configs["object_frame_decoder64"].model).decoder_hidden == 64
    one_more = {"object_frame_wmse_x4": "loss", "object_frame_decoder64": "model"}
    for name, key in one_more.items():
        assert [k for k in vars(obj) if vars(obj)[k] != vars(configs[name])[k]] == [key]
    assert [k for k in vars(combined) if vars(combined)[k] != vars(configs["combined_wmse_x4"])[k]] == ["loss"]


def test_regions_partition_the_grid(bench):
    gt = np.zeros((20, 20, 20), np.float32)
    gt[4:16, 4:16, 4:16] = 0.01  # untouched object
    gt[4:6, 8:12, 8:12] = 0.6  # a press patch on one face
    masks = bench.region_masks(gt)
    total = sum(m.astype(int) for m in masks.values())
    assert np.all(total == 1)
    assert masks["touched"].sum() == 2 * 4 * 4 and masks["outside"].sum() == 20 ** 3 - 12 ** 3
    assert masks["inside"].sum() == 8 ** 3  # two voxels in from every face
    assert not (masks["surface"] & (gt > 0.02)).any()


def test_scale_recipe_is_rung_one_combined_with_the_views_asked(scale_bench, bench, tmp_path):
    variant = scale_bench.Variant
    every = load_train_config(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", steps=500))
    one = load_train_config(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500, variant(views=[0, 3])))
    assert every.views is None and one.views == [0, 3]
    assert every.keep_checkpoints  # every epoch's weights: the stopping step is chosen on validation later
    assert every.checkpoint_minutes == scale_bench.CHECKPOINT_MINUTES  # a long epoch is not lost when cut off
    assert [k for k in vars(every) if vars(every)[k] != vars(one)[k]] == ["views"]
    framed = load_train_config(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500,
                                                  variant(network_frame="object", pixel_features=True)))
    assert get_config(every.model).network_frame == "source" and get_config(framed.model).network_frame == "object"
    assert not get_config(every.model).pixel_features and get_config(framed.model).pixel_features
    assert [k for k in vars(every) if vars(every)[k] != vars(framed)[k]] == ["model"]
    seeded = load_train_config(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500, variant(seed=3)))
    assert [k for k in vars(every) if vars(every)[k] != vars(seeded)[k]] == ["seed"] and seeded.seed == 3
    baseline = load_train_config(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500,
                                                    variant(mode="photometric_only")))
    assert [k for k in vars(every) if vars(every)[k] != vars(baseline)[k]] == ["mode"]
    assert every.mode == "tactile" and not variant(mode="photometric_only").scored_here
    # a run on disk is refused for what it was trained with; a run from before the options reads as their defaults
    trained = json.loads(json.dumps(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500, variant(seed=3))))
    assert variant(seed=3).trained_with(trained) == {}
    assert variant(network_frame="object").trained_with(trained) == {"network_frame": ("source", "object"),
                                                                     "seed": (3, 0)}
    del trained["model"]["pixel_features"], trained["model"]["network_frame"]
    assert variant(seed=3).trained_with(trained) == {}
    assert variant(seed=3, pixel_features=True).trained_with(trained) == {"pixel_features": (False, True)}
    assert variant(seed=3, mode="photometric_only").trained_with(trained) == {"mode": ("tactile", "photometric_only")}
    weighted = load_train_config(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500, variant(wmse_weight=2.0)))
    assert [k for k in vars(every) if vars(every)[k] != vars(weighted)[k]] == ["loss"]
    assert weighted.loss_weights().lambda1 == 2.0 and every.loss_weights().lambda1 != 2.0
    assert variant(seed=3, wmse_weight=2.0).trained_with(trained) == {
        "wmse_weight": (every.loss_weights().lambda1, 2.0)}
    assert variant(seed=3, wmse_weight=every.loss_weights().lambda1).trained_with(trained) == {}
    heavier = json.loads(json.dumps(scale_bench.recipe(tmp_path / "ds", tmp_path / "o", 500, variant(wmse_weight=2.0))))
    assert variant().trained_with(heavier) == {"wmse_weight": (2.0, every.loss_weights().lambda1)}
    kinded = load_train_config(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500, variant(kind_head=True)))
    assert [k for k in vars(every) if vars(every)[k] != vars(kinded)[k]] == ["model"]
    assert get_config(kinded.model).kind_head and not get_config(every.model).kind_head
    assert variant(seed=3, kind_head=True).trained_with(trained) == {"kind_head": (False, True)}
    assert "kind head" in variant(kind_head=True).describe() and "kind head" not in variant().describe()
    batched = load_train_config(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500,
                                                   variant(kind_head=True, kind_batch=16)))
    assert batched.kind_batch == 16 and kinded.kind_batch == 0 and every.kind_batch == 0
    assert variant(seed=3, kind_head=True, kind_batch=16).trained_with(trained) == {
        "kind_head": (False, True), "kind_batch": (0, 16)}
    assert "+16 images a step" in variant(kind_head=True, kind_batch=16).describe()
    combined = bench.variants(bench.base_config(tmp_path / "ds", tmp_path / "o", steps=500, every=100))["combined"]
    rung1 = load_train_config({**bench.base_config(tmp_path / "ds", tmp_path / "o", steps=500, every=100),
                               **combined})
    assert get_config(every.model).triplane_high_res == 64 and every.loss_weights().taus == EVAL_TAUS
    assert every.voxel_samples == rung1.voxel_samples and every.max_steps == 500 and every.batch_size == 1


def test_scale_init_starts_from_a_checkpoint_of_the_architecture_asked(scale_bench, tmp_path):
    from tactile_field_ros.model.checkpoint import save_checkpoint
    from tactile_field_ros.model.network import TactileLRM
    from tactile_field_ros.model.toy_data import MICRO_MODEL

    variant = scale_bench.Variant
    model = TactileLRM(get_config({**MICRO_MODEL, "network_frame": "object"}))
    stem = str(save_checkpoint(tmp_path / "pre", model, train_state={"step": 5}).with_suffix(""))
    scratch = load_train_config(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500,
                                                   variant(network_frame="object")))
    tuned = load_train_config(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500,
                                                 variant(network_frame="object", init=stem)))
    assert scratch.init is None and tuned.init == stem
    assert [k for k in vars(scratch) if vars(scratch)[k] != vars(tuned)[k]] == ["init"]
    assert variant(network_frame="object", init=stem).init_mismatch() is None
    # train() takes the model from the checkpoint, so a frame or pixel choice it lacks would be dropped unsaid
    said = variant(init=stem).init_mismatch()
    assert said is not None and "network_frame 'object', not 'source'" in said
    said = variant(network_frame="object", pixel_features=True, init=stem).init_mismatch()
    assert said is not None and "pixel_features False, not True" in said
    # a run on disk fine-tuned from elsewhere, or trained from scratch, is not the one asked
    trained = json.loads(json.dumps(scale_bench.recipe(tmp_path / "ds", tmp_path / "out", 500,
                                                       variant(network_frame="object"))))
    assert variant(network_frame="object", init=stem).trained_with(trained) == {"init": (None, stem)}
    assert "from scratch" in variant().describe() and f"from {stem}" in variant(init=stem).describe()


def test_scale_scores_keep_each_views_own_means(scale_bench, tmp_path):
    import torch

    from tactile_field_ros.model.checkpoint import save_checkpoint
    from tactile_field_ros.model.dataset import write_dataset
    from tactile_field_ros.model.network import TactileLRM
    from tactile_field_ros.model.toy_data import MICRO_MODEL, toy_object_samples

    write_dataset(tmp_path / "ds", toy_object_samples(3, views=3, image_size=16, grid=(10, 10, 10)), progress=False)
    torch.manual_seed(0)
    model = TactileLRM(MICRO_MODEL)
    for p in model.synthesizer.parameters():  # a field that differs from view to view
        torch.nn.init.normal_(p, std=0.5)
    stem = save_checkpoint(tmp_path / "m", model, train_state={"step": 7}).with_suffix("")
    both = scale_bench.score_split(stem, tmp_path / "ds", "train", [0, 2], None)
    assert set(both["by_view"]) == {"0", "2"} and both["step"] == 7
    assert both["by_view"]["0"] != both["by_view"]["2"]  # two views, two readings: the means are per view
    for v in (0, 2):
        alone = scale_bench.score_split(stem, tmp_path / "ds", "train", [v], None)
        assert alone["by_view"][str(v)] == pytest.approx({k: alone[k] for k in ("iou", "chamfer", "f1")})
        assert both["by_view"][str(v)] == pytest.approx(alone["by_view"][str(v)])
    for k in ("iou", "chamfer", "f1"):
        assert both[k] == pytest.approx((both["by_view"]["0"][k] + both["by_view"]["2"][k]) / 2)
    splits = {o["split"] for o in json.loads((tmp_path / "ds" / "manifest.json").read_text())["objects"]}
    assert "validation" not in splits  # a split the dataset lacks is counted empty, not scored as nan
    assert scale_bench.score_split(stem, tmp_path / "ds", "validation", [0], None) == {
        "objects": 0, "views": [0], "parts": 0, "step": 7}
    assert "kind_accuracy" not in both  # only a model that reads the kind is scored on it
    kinded = TactileLRM({**MICRO_MODEL, "kind_head": True})
    with torch.no_grad():  # a head that reads every image as heavy, the toy balls' kind
        kinded.kind_head.classifier.weight.zero_()
        kinded.kind_head.classifier.bias.copy_(torch.tensor([0.0, 0.0, 5.0]))
    stem = save_checkpoint(tmp_path / "k", kinded, train_state={"step": 9}).with_suffix("")
    assert scale_bench.score_split(stem, tmp_path / "ds", "train", [0, 2], None)["kind_accuracy"] == 1.0
    with torch.no_grad():
        kinded.kind_head.classifier.bias.copy_(torch.tensor([5.0, 0.0, 0.0]))  # every image a plant
    stem = save_checkpoint(tmp_path / "k", kinded, train_state={"step": 9}).with_suffix("")
    assert scale_bench.score_split(stem, tmp_path / "ds", "train", [0, 2], None)["kind_accuracy"] == 0.0


def test_progress_scores_each_checkpoint_step_once_and_reads_past_a_cut_off_line(tmp_path, monkeypatch, capsys,
                                                                                  load_bench):
    import dataclasses

    import torch

    from tactile_field_ros.model.checkpoint import save_checkpoint
    from tactile_field_ros.model.dataset import write_dataset
    from tactile_field_ros.model.network import TactileLRM
    from tactile_field_ros.model.toy_data import MICRO_MODEL, toy_object_samples

    progress = load_bench("training_progress")
    run = tmp_path / "run"
    samples = [dataclasses.replace(s, split="validation") if s.split == "test" else s
               for s in toy_object_samples(4, views=3, image_size=16, grid=(10, 10, 10))]
    write_dataset(run / "dataset_3", samples, progress=False)
    torch.manual_seed(0)
    model = TactileLRM(MICRO_MODEL)
    last = run / "model_3" / "checkpoints" / "last"
    save_checkpoint(last, model, train_state={"step": 40})
    argv = ["training_progress.py", str(run), "--size", "3", "--train-objects", "2", "--score-views", "0", "2"]
    monkeypatch.setattr(sys, "argv", argv)
    progress.main()
    log = run / "model_3" / "progress.jsonl"
    (first,) = progress.read_progress(log)
    assert first["step"] == 40 and first["train"]["objects"] == 2 and first["validation"]["objects"] == 1
    scale = load_bench("learnability_scale")
    alone = scale.score_split(last, run / "dataset_3", "validation", [0, 2], None)
    assert first["validation"]["iou"] == pytest.approx(alone["iou"], abs=1e-4)  # a finished run's scoring
    progress.main()  # the same step again: printed from the record, not scored or appended twice
    assert len(log.read_text().splitlines()) == 1
    with log.open("a") as f:
        f.write('{"step": 8')  # a writer killed mid-line
    save_checkpoint(last, model, train_state={"step": 80})
    progress.main()
    assert [r["step"] for r in progress.read_progress(log)] == [40, 80]
    assert "not a JSON record" in capsys.readouterr().err and (run / "model_3" / "progress.png").is_file()
    save_checkpoint(last.with_name("step_0000060"), model, train_state={"step": 60})  # a kept epoch
    progress.main()  # without --kept only last is looked at
    assert [r["step"] for r in progress.read_progress(log)] == [40, 80]
    save_checkpoint(last.with_name("step_0000070"), model, train_state={"step": 70})  # a kept 10-minute one
    monkeypatch.setattr(sys, "argv", [*argv, "--kept", "--steps", "60"])
    progress.main()  # only the kept step asked
    assert sorted(r["step"] for r in progress.read_progress(log)) == [40, 60, 80]
    for bad, said in ((["--kept", "--steps", "65"], "no kept checkpoint at steps [65]"),
                      (["--steps", "60"], "give --kept too")):
        monkeypatch.setattr(sys, "argv", [*argv, *bad])
        with pytest.raises(SystemExit, match=re.escape(said)):
            progress.main()
    monkeypatch.setattr(sys, "argv", [*argv, "--kept"])
    progress.main()
    assert sorted(r["step"] for r in progress.read_progress(log)) == [40, 60, 70, 80]
    reference = tmp_path / "shipped"
    torch.manual_seed(1)
    save_checkpoint(reference, TactileLRM(MICRO_MODEL), train_state={"step": 7})
    capsys.readouterr()
    monkeypatch.setattr(sys, "argv", [*argv, "--reference", str(reference)])
    progress.main()
    cache = json.loads((run / "model_3" / "progress_references.json").read_text())
    scored = scale.score_split(reference, run / "dataset_3", "validation", [0, 2], None)
    assert cache[str(reference)]["iou"] == pytest.approx(scored["iou"], abs=1e-4)
    assert f"{cache[str(reference)]['iou']:.3f}" in capsys.readouterr().out.splitlines()[-2]
    monkeypatch.setattr(sys, "argv", [*argv, "--reference", str(tmp_path / "missing")])
    with pytest.raises(SystemExit, match="--reference: .*missing"):
        progress.main()
    monkeypatch.setattr(sys, "argv", [argv[0], str(tmp_path / "elsewhere")])
    with pytest.raises(SystemExit, match="no checkpoints/last.json yet"):
        progress.main()


def test_neighbour_table_reads_the_nearest_parts_of_the_kind_asked(load_bench):
    ceiling = load_bench("part_level_ceiling")
    feats = np.array([[0.0, 0.0], [0.1, 0.0], [5.0, 5.0], [5.1, 5.0]])
    table = ceiling.NeighbourTable(feats, np.array([0.1, 0.3, 0.8, 0.9]), ["plant", "plant", "heavy", "light"], 2)
    assert table.level(np.array([0.05, 0.0]), None) == pytest.approx(0.2)  # the two nearest, any kind
    assert table.level(np.array([0.05, 0.0]), "heavy") == pytest.approx(0.8)  # told the kind: only heavy parts
    assert table.level(np.array([0.0, 0.0]), "bottle") is None  # no training part of that kind
