# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Paper trials (Table II) and the plan-eval command on small synthetic fields."""

from __future__ import annotations

import json

import numpy as np
import pytest

from tactile_field_ros.field_io import save_field
from tactile_field_ros.planning.plan_eval import format_table2
from tactile_field_ros.planning.scenes import occupancy_baseline, synthetic_field
from tactile_field_ros.planning.trials import circle_problems, planning_trials, summarize_trials
from tactile_field_ros.types import ValidationError, VoxelGrid
from tactile_field_ros_nodes.cli import main as cli_main

N = 32


def test_circle_problems_follow_the_paper():
    for kind, z in (("plant", -0.8), ("light", 0.0), ("heavy", 0.0)):
        probs = circle_problems(kind, 5, seed=1)
        assert len(probs) == 5
        for s, g in probs:
            assert np.hypot(s[0], s[1]) == pytest.approx(1.5) and s[2] == z and g[2] == z
            assert np.allclose(g[:2], -s[:2])  # antipodal (see trials module docstring)
    s, g = circle_problems("light", 1, seed=1, pairing="independent")[0]
    assert np.hypot(g[0], g[1]) == pytest.approx(1.5)
    assert circle_problems("light", 3, seed=4)[0][0].tolist() == circle_problems("light", 3, seed=4)[0][0].tolist()
    with pytest.raises(ValidationError, match="kind"):
        circle_problems("tree", 3)


def test_light_object_is_crossed_only_at_high_tau():
    gt = synthetic_field("light", N)
    low = planning_trials(gt, gt, 0.09, "light", 3, time_limit=0.3)
    high = planning_trials(gt, gt, 0.3, "light", 3, time_limit=0.3)
    occ = planning_trials(occupancy_baseline(gt), gt, 0.3, "light", 3, time_limit=0.3)
    s_low, s_high, s_occ = (summarize_trials(r) for r in (low, high, occ))
    assert s_low["suc"] == s_high["suc"] == s_occ["suc"] == 1.0  # planned on the truth: always valid
    assert s_high["len"] == pytest.approx(3.0)  # straight through the light box
    assert s_low["len"] > 3.01 and s_occ["len"] > 3.01  # geometry-only: around it, whatever tau
    assert s_high["gt_integral"] > 0.0 and s_low["gt_integral"] == 0.0


def test_missing_rigid_part_in_prediction_fails_on_ground_truth():
    gt = synthetic_field("plant", N)
    pred = VoxelGrid.unit_cube(np.where(gt.values > 0.6, 0.0, gt.values))  # forgets the pot
    res = planning_trials(pred, gt, 0.3, "plant", 4, time_limit=0.3)
    summ = summarize_trials(res)
    assert summ["n_planned"] == 4 and summ["suc"] < 1.0
    assert all(r.gt_max > 0.3 for r in res if not r.success)


def test_plan_eval_command_writes_table_and_figures(tmp_path, capsys):
    for oid, kind in (("pot1", "plant"), ("box1", "light")):
        gt = synthetic_field(kind, N, seed=2)
        save_field(tmp_path / "fields" / oid / "gt.npz", gt, {"object_id": oid, "kind": kind, "method": "gt"})
        save_field(tmp_path / "fields" / oid / "ours.npz", gt, {"object_id": oid, "kind": kind, "method": "ours"})
        occ = occupancy_baseline(gt, dilate_voxels=1)
        save_field(tmp_path / "fields" / oid / "gt_occupancy.npz", occ, {"object_id": oid, "kind": kind})
    out = tmp_path / "out"
    rc = cli_main(["plan-eval", str(tmp_path / "fields"), "--out", str(out), "--trials", "2", "--time-limit", "0.2"])
    assert rc == 0
    text = capsys.readouterr().out
    assert "ours" in text and "gt_occupancy" in text and "plant τ=0.09" in text
    table = json.loads((out / "table2.json").read_text())
    assert table["kinds"] == ["plant", "light"] and table["methods"] == ["ours", "gt_occupancy"]
    cell = table["cells"]["ours"]["light"]["0.3"]
    assert cell["n_trials"] == 2 and cell["suc"] == 1.0 and cell["len"] == pytest.approx(3.0)
    assert table["cells"]["gt_occupancy"]["light"]["0.3"]["len"] > 3.0
    assert (out / "paths_pot1.png").stat().st_size > 10_000 and (out / "paths_box1.png").is_file()
    assert format_table2(table).count("\n") == 4


def test_plan_eval_refuses_missing_directory(tmp_path, capsys):
    assert cli_main(["plan-eval", str(tmp_path / "nope")]) == 1
    assert "not found" in capsys.readouterr().err
