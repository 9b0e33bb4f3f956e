# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""evaluate: Table I pieces (occupancy baselines, averaging, ratios) and the command on a toy dataset.

The command runs real (micro) checkpoints on a real dataset; its report is checked against the field
files it writes (rescored independently here), against known answers of the ground-truth-occupancy
row, and across worker counts. plan-eval must read the field files it leaves behind.
"""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest

from tactile_field_ros.evaluation import mean_over_taus, metrics_over_taus
from tactile_field_ros.evaluation.qualitative import QualitativeRow, plot_qualitative, project_field
from tactile_field_ros.evaluation.report import (
    SIGMA_ALPHA_HALF_100,
    MetricAccumulator,
    density_occupancy,
    format_table1,
    geometry_occupancy,
    ratios,
)
from tactile_field_ros.field_io import load_field
from tactile_field_ros.model.checkpoint import save_checkpoint
from tactile_field_ros.model.config import get_config
from tactile_field_ros.model.dataset import write_dataset
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.toy_data import MICRO_MODEL, look_at_c2w, toy_object_samples
from tactile_field_ros.types import ValidationError
from tactile_field_ros_nodes.cli import main as cli
from tactile_field_ros_nodes.jobs.evaluate import EvalParams, evaluate

MICRO = MICRO_MODEL
TAUS = (0.005, 0.3, 0.9)


@pytest.fixture(scope="module")
def toy(tmp_path_factory):
    root = tmp_path_factory.mktemp("eval")
    write_dataset(root / "ds", toy_object_samples(6, views=3, image_size=16, grid=(16, 16, 16), test_fraction=0.34),
                  progress=False)
    stems = []
    for seed, name in ((0, "ours"), (1, "base")):
        import torch

        torch.manual_seed(seed)
        model = TactileLRM(get_config(MICRO))
        with torch.no_grad():  # a positive output bias: some density everywhere, so occupancy is non-empty
            list(model.synthesizer.decoder.parameters())[-1][0] += 0.02 * (seed + 1)
        stems.append(save_checkpoint(root / name, model).with_suffix(""))
    return root, stems


def test_occupancy_baselines() -> None:
    field = np.array([0.0, 0.01, 0.2, 0.5], np.float32).reshape(1, 1, 4)
    np.testing.assert_array_equal(density_occupancy(field, 10.0).ravel(), [0, 0, 1, 1])  # sigma = 100 S > 10
    np.testing.assert_array_equal(geometry_occupancy(field).ravel(), [0, 1, 1, 1])
    assert abs(1 - np.exp(-SIGMA_ALPHA_HALF_100 * 0.02) - 0.5) < 1e-12
    with pytest.raises(ValidationError, match="sigma_threshold"):
        density_occupancy(field, 0.0)


def test_accumulator_averages_pairs_then_taus() -> None:
    acc = MetricAccumulator((0.1, 0.5))
    acc.add("ours", {0.1: {"iou": 1.0, "chamfer": 0.0, "f1": 1.0}, 0.5: {"iou": 0.0, "chamfer": 1.0, "f1": 0.0}})
    acc.add("ours", {0.1: {"iou": 0.5, "chamfer": 0.2, "f1": 0.5}, 0.5: {"iou": 0.5, "chamfer": 0.2, "f1": 0.5}})
    acc.add("photometric_only", {0.1: {"iou": 0.2, "chamfer": 0.5, "f1": 0.1},
                                 0.5: {"iou": 0.2, "chamfer": 0.5, "f1": 0.1}}, weight=2)
    s = acc.summary()
    assert s["ours"]["per_tau"][0.1]["iou"] == 0.75 and s["ours"]["mean"]["iou"] == 0.5
    assert s["ours"]["mean"]["chamfer"] == pytest.approx(0.35) and s["photometric_only"]["pairs"] == 2
    r = ratios(s)
    assert r["iou"]["ratio"] == pytest.approx(2.5) and r["iou"]["met"]
    assert r["chamfer"]["ratio"] == pytest.approx(0.7) and r["chamfer"]["met"]
    assert r["f1"]["ratio"] == pytest.approx(5.0) and r["f1"]["met"]
    assert "met" in format_table1(s) and "| ours | 0.5000 |" in format_table1(s)
    with pytest.raises(ValidationError, match="missing taus"):
        acc.add("ours", {0.1: {"iou": 1.0, "chamfer": 0.0, "f1": 1.0}})


def test_projection_puts_a_voxel_where_the_camera_sees_it(tmp_path) -> None:
    field = np.zeros((20, 20, 20), np.float32)
    field[15, 10, 10] = 0.7  # x = +0.55, y ~ 0, z ~ 0
    c2w = look_at_c2w(np.array([0.0, 0.0, 3.0]))  # looking down -z from above
    k = np.array([[32.0, 0, 16], [0, 32, 16], [0, 0, 1]])
    img = project_field(field, c2w, k, 32, 32, scale=1)
    hit = np.argwhere(np.isfinite(img))
    assert hit.size and np.allclose(img[np.isfinite(img)], 0.7)
    pc = np.linalg.inv(c2w) @ np.array([0.55, 0.05, 0.05, 1.0])
    u, v = pc[0] / pc[2] * 32 + 16, pc[1] / pc[2] * 32 + 16
    assert np.abs(hit.mean(0) - [v, u]).max() < 1.5
    rows = [QualitativeRow("a", np.zeros((32, 32, 3), np.uint8), c2w, k, {"gt": field, "ours": field})]
    assert plot_qualitative(rows, tmp_path / "q.png").stat().st_size > 1000


def test_projection_sees_through_a_faint_haze_above_min_value() -> None:
    """A network's softplus field is never 0: a 1e-4 haze over the whole box must not hide its core."""
    field = np.full((20, 20, 20), 1e-4, np.float32)
    field[8:12, 8:12, 8:12] = 0.6
    c2w = look_at_c2w(np.array([0.0, 0.0, 3.0]))
    k = np.array([[32.0, 0, 16], [0, 32, 16], [0, 0, 1]])
    hazy = project_field(field, c2w, k, 32, 32, scale=1)
    assert np.nanmax(hazy) == pytest.approx(1e-4)  # at min_value 0 the box's outer shell is all one sees
    clear = project_field(field, c2w, k, 32, 32, min_value=0.005, scale=1)
    seen = clear[np.isfinite(clear)]
    assert seen.size and np.allclose(seen, 0.6)


def test_evaluate_report_matches_its_field_files(toy, tmp_path) -> None:
    root, (ours, base) = toy
    params = EvalParams(baseline=str(base), views=1, taus=TAUS, workers=1, calibration_views=1)
    report = evaluate(ours, root / "ds", tmp_path / "ev", params, progress=False)
    saved = json.loads((tmp_path / "ev" / "metrics.json").read_text())
    for method in ("ours", "photometric_only", "gt_occupancy"):
        assert set(saved[method]["per_tau"]) == {"0.005", "0.3", "0.9"}
        assert set(saved[method]["mean"]) == {"iou", "chamfer", "f1"}
    # ground-truth geometry: tau below the untouched level is the whole object, tau 0.9 > every cap is empty
    assert saved["gt_occupancy"]["per_tau"]["0.005"]["iou"] == 1.0
    assert saved["gt_occupancy"]["per_tau"]["0.9"]["iou"] == 0.0
    assert saved["gt_occupancy"]["per_tau"]["0.9"]["chamfer"] == 1.0
    assert saved["occupancy"]["sigma_threshold"] in [float(c) for c in saved["occupancy"]["candidates_mean_iou"]]
    objects = report["objects"]
    assert len(objects) == 2 and (tmp_path / "ev" / "qualitative.png").is_file()
    for oid in objects:
        gt, gmeta = load_field(tmp_path / "ev" / "fields" / oid / "gt.npz")
        assert gmeta["kind"] == "heavy"
        for method in ("ours", "photometric_only", "gt_occupancy"):
            pred, _ = load_field(tmp_path / "ev" / "fields" / oid / f"{method}.npz")
            mean = mean_over_taus(metrics_over_taus(pred.values, gt.values, TAUS))
            for key in ("iou", "chamfer", "f1"):
                assert report["per_object"][oid][method][key] == pytest.approx(mean[key], abs=1e-9)
        base_field, _ = load_field(tmp_path / "ev" / "fields" / oid / "photometric_only.npz")
        assert set(np.unique(base_field.values)) <= {0.0, 1.0}


def test_cli_with_two_workers_matches_one_and_feeds_plan_eval(toy, tmp_path) -> None:
    root, (ours, base) = toy
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert cli(["evaluate", str(ours), str(root / "ds"), "--out", str(tmp_path / "ev2"), "--baseline", str(base),
                    "--views", "2", "--taus", *map(str, TAUS), "--workers", "2", "--quiet",
                    "--occupancy-sigma", "3"]) == 0
    assert "| ours |" in buf.getvalue()
    two = json.loads((tmp_path / "ev2" / "metrics.json").read_text())
    one = evaluate(ours, root / "ds", tmp_path / "ev1",
                   EvalParams(baseline=str(base), views=2, taus=TAUS, workers=1, occupancy_sigma=3.0), progress=False)
    for method in ("ours", "photometric_only", "gt_occupancy"):
        assert two[method]["mean"] == pytest.approx(one[method]["mean"])
        assert two[method]["pairs"] == 4
    with contextlib.redirect_stdout(io.StringIO()):
        assert cli(["plan-eval", str(tmp_path / "ev2" / "fields"), "--out", str(tmp_path / "plan"), "--trials", "1",
                    "--time-limit", "0.05", "--no-figures", "--tau", "0.3"]) == 0
    assert (tmp_path / "plan" / "table2.json").is_file()


def test_bad_input_is_refused(toy, tmp_path) -> None:
    root, (ours, _) = toy
    with pytest.raises(ValidationError, match="baseline"):
        evaluate(ours, root / "ds", tmp_path / "x", EvalParams(baseline=str(tmp_path / "nope"), views=1),
                 progress=False)
    with pytest.raises(ValidationError, match="views"):
        EvalParams(views=0)


def test_split_chooses_the_objects_scored(toy, tmp_path) -> None:
    """Recipes are chosen on validation objects with the same command that scores the held-out ones once."""
    import dataclasses

    root, (ours, base) = toy
    samples = toy_object_samples(6, views=3, image_size=16, grid=(16, 16, 16), test_fraction=0.34)
    samples = [dataclasses.replace(s, split="validation") if s.split == "test" else s for s in samples]
    write_dataset(tmp_path / "val_ds", samples, progress=False)
    params = EvalParams(baseline=str(base), views=1, taus=TAUS, workers=1, occupancy_sigma=3.0, field_files=False,
                        split="validation", scene_segmentation="none")
    report = evaluate(ours, tmp_path / "val_ds", tmp_path / "ev", params, progress=False)
    assert report["split"] == "validation"
    assert report["objects"] == [s.object_id for s in samples if s.split == "validation"]
    with pytest.raises(ValidationError, match="no test objects"):
        evaluate(ours, tmp_path / "val_ds", tmp_path / "ev_t", dataclasses.replace(params, split="test"),
                 progress=False)
    with pytest.raises(ValidationError, match="split"):
        EvalParams(split="train")
