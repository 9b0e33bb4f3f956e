# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Paired success of two methods on the same planning trials, and plan-eval's paired report."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from tactile_field_ros.field_io import save_field
from tactile_field_ros.planning.paired import paired_success
from tactile_field_ros.planning.scenes import synthetic_field
from tactile_field_ros.planning.trials import TrialResult
from tactile_field_ros.types import VoxelGrid
from tactile_field_ros_nodes.cli import main as cli_main


def _trials(successes: list[bool], shift: float = 0.0) -> list[TrialResult]:
    return [TrialResult(t, (1.5, float(t) + shift, 0.0), (-1.5, -float(t), 0.0), True, ok, 3.0, 0.0, 0.0, 0.1)
            for t, ok in enumerate(successes)]


def test_only_discordant_trials_count_and_the_p_value_is_mcnemars_exact() -> None:
    method = _trials([True] * 6 + [True, False, False, True])
    reference = _trials([False] * 6 + [True, False, False, True])
    paired = paired_success(method, reference)
    assert (paired.both, paired.only_method, paired.only_reference, paired.neither) == (2, 6, 0, 2)
    assert paired.p_value == pytest.approx(2 * 0.5 ** 6)  # six of six discordant trials went one way
    assert paired_success(reference, method).p_value == pytest.approx(paired.p_value)
    tied = paired_success(_trials([True, False]), _trials([False, True]))
    assert tied.p_value == pytest.approx(1.0) and tied.trials == 2
    assert paired_success(_trials([True]), _trials([True])).p_value == 1.0  # nothing to tell them apart


def test_trials_of_other_problems_are_refused() -> None:
    with pytest.raises(ValueError, match="3 against 2 trials"):
        paired_success(_trials([True] * 3), _trials([True] * 2))
    with pytest.raises(ValueError, match="trial 1"):
        paired_success(_trials([True] * 3), _trials([True] * 3)[:1] + _trials([True] * 3, shift=0.5)[1:])


def test_plan_eval_reports_each_method_paired_with_the_baseline(tmp_path, capsys) -> None:
    gt = synthetic_field("plant", 32, seed=2)
    fields = tmp_path / "fields" / "pot1"
    save_field(fields / "gt.npz", gt, {"object_id": "pot1", "kind": "plant"})
    save_field(fields / "ours.npz", gt, {"object_id": "pot1", "kind": "plant"})  # planned on the truth
    forgets_pot = VoxelGrid.unit_cube(np.where(gt.values > 0.6, 0.0, gt.values))
    save_field(fields / "photometric_only.npz", forgets_pot, {"object_id": "pot1", "kind": "plant"})
    out = tmp_path / "out"
    assert cli_main(["plan-eval", str(tmp_path / "fields"), "--out", str(out), "--trials", "4", "--tau", "0.3",
                     "--time-limit", "0.2", "--no-figures"]) == 0
    table = json.loads((out / "table2.json").read_text())
    paired = table["paired"]["ours"]["plant"]["0.3"]
    ours = table["per_object"]["pot1"]["ours@0.3"]["trial_success"]
    baseline = table["per_object"]["pot1"]["photometric_only@0.3"]["trial_success"]
    assert all(ours) and not all(baseline)  # the truth always plans valid paths; forgetting the pot does not
    assert paired["only_reference"] == 0 and paired["only_method"] == baseline.count(False)
    assert paired["both"] == baseline.count(True) and paired["trials"] == 4
    assert math.isclose(paired["p_value"], min(1.0, 2 * 0.5 ** paired["only_method"]))
    assert set(table["paired"]) == {"ours"}  # the baseline is not paired with itself
    text = capsys.readouterr().out
    assert f"ours vs photometric_only, plant τ=0.3: 4 vs {baseline.count(True)} of 4 paired trials" in text
