# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""bench/paired_checkpoints.py: object-by-object wins, their sign test, and the Spearman interval."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest
import torch
from scipy.stats import binomtest

from tactile_field_ros.evaluation.part_levels import PartLevel
from tactile_field_ros.model.checkpoint import save_checkpoint
from tactile_field_ros.model.dataset import write_dataset
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.toy_data import MICRO_MODEL, toy_object_samples

BENCHES = Path(__file__).resolve().parents[1] / "bench"


@pytest.fixture(scope="module")
def paired(load_bench):
    return load_bench("paired_checkpoints")


def _scores(paired, figures: list[dict[str, float]], parts: list[list[tuple[float, float]]] | None = None):
    parts = parts or [[] for _ in figures]
    return [paired.ObjectScores(f"o{i}", f, [PartLevel(f"o{i}/{j}", t, p, 50) for j, (t, p) in enumerate(ps)])
            for i, (f, ps) in enumerate(zip(figures, parts))]


def test_wins_count_the_better_figure_and_chamfer_counts_lower_as_better(paired):
    a = _scores(paired, [{"iou": 0.1, "chamfer": 0.5, "f1": 0.2}] * 5)
    b = _scores(paired, [{"iou": 0.2, "chamfer": 0.4, "f1": 0.2}] * 4 + [{"iou": 0.05, "chamfer": 0.6, "f1": 0.2}])
    iou = paired.compare_metric("iou", a, b)
    chamfer = paired.compare_metric("chamfer", a, b)
    f1 = paired.compare_metric("f1", a, b)
    assert (iou.b_wins, iou.a_wins) == (4, 1) and (chamfer.b_wins, chamfer.a_wins) == (4, 1)
    assert iou.p_value == pytest.approx(binomtest(4, 5, 0.5).pvalue)
    assert iou.mean_b == pytest.approx((4 * 0.2 + 0.05) / 5) and iou.mean_a == pytest.approx(0.1)
    assert (f1.b_wins, f1.a_wins, f1.p_value) == (0, 0, 1.0)  # every object tied: nothing to test
    with pytest.raises(ValueError):  # unpaired lists are a caller's error, not a shorter comparison
        paired.compare_metric("iou", a, b[:3])


def test_spearman_interval_resamples_objects_and_is_seeded(paired):
    rng = np.random.default_rng(1)
    truth = [[(float(t), float(t)) for t in rng.uniform(0, 1, 4)] for _ in range(6)]
    noisy = [[(t, float(rng.uniform(0, 1))) for t, _ in ps] for ps in truth]
    flat = [{"iou": 0.0, "chamfer": 0.0, "f1": 0.0}] * 6
    a, b = _scores(paired, flat, noisy), _scores(paired, flat, truth)
    rho_a, rho_b, low, high = paired.spearman_difference(a, b, 300)
    assert rho_b == pytest.approx(1.0) and rho_a < 0.9  # B ranks every part right
    assert 0 < low <= (rho_b - rho_a) <= high
    assert paired.spearman_difference(a, b, 300) == (rho_a, rho_b, low, high)
    same = paired.spearman_difference(b, b, 50)
    assert same[2] == same[3] == 0.0
    no_parts = paired.spearman_difference(_scores(paired, flat), _scores(paired, flat), 20)
    assert all(np.isnan(v) for v in no_parts)  # nothing to rank is nan, not a zero difference


def _toy(tmp_path: Path) -> tuple[Path, Path, Path]:
    write_dataset(tmp_path / "ds", toy_object_samples(4, views=3, image_size=16, grid=(10, 10, 10)), progress=False)
    torch.manual_seed(0)
    stems = []
    for name in ("a", "b"):
        model = TactileLRM(MICRO_MODEL)
        for p in model.synthesizer.parameters():  # a field with some shape, different for the two
            torch.nn.init.normal_(p, std=0.5)
        stems.append(save_checkpoint(tmp_path / name, model, train_state={"step": 3}).with_suffix(""))
    return tmp_path / "ds", stems[0], stems[1]


def _run(*args) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, str(BENCHES / "paired_checkpoints.py"), *map(str, args)],
                          capture_output=True, text=True, timeout=300)


def test_cli_pairs_the_scale_bench_scores_and_refuses_bad_views(tmp_path, load_bench):
    dataset, a, b = _toy(tmp_path)
    done = _run(a, b, dataset, "--split", "train", "--views", "0", "2", "--json", tmp_path / "p.json")
    assert done.returncode == 0, done.stderr[-2000:]
    record = json.loads((tmp_path / "p.json").read_text())
    objects = record["objects"]
    assert len(objects) == 3 and record["views"] == [0, 2]  # the toy set's training objects, each once
    scale = load_bench("learnability_scale")
    for stem, side in ((a, "a"), (b, "b")):  # each side's means are the scale bench's own for these views
        means = scale.score_split(stem, dataset, "train", [0, 2], None)
        for k in ("iou", "chamfer", "f1"):
            assert np.mean([o[side][k] for o in objects]) == pytest.approx(means[k])
    assert any(o["a"] != o["b"] for o in objects)
    for c in record["paired"]:
        assert c["b_wins"] + c["a_wins"] <= 3 and 0 < c["p_value"] <= 1
    assert "sign test p =" in done.stdout
    bad = _run(a, b, dataset, "--split", "train", "--views", "5")
    assert bad.returncode != 0 and "--views 5:" in bad.stderr and "has 3 views" in bad.stderr
    empty = _run(a, b, dataset, "--split", "validation")
    assert empty.returncode != 0 and "no validation objects to compare on" in empty.stderr
    missing = _run(a, tmp_path / "nowhere", dataset, "--split", "train")
    assert missing.returncode != 0 and "error:" in missing.stderr
