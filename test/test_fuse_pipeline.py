# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""End to end: a synthetic capture replayed through pressure estimation, pose sync and fusion.

The field's touched voxels must sit on the object and carry each part's true response.

The world only supplies the recording; the estimator sees images and a calibration, fusion sees
contact points and mocap poses, as on hardware. The truth is consulted only to score the result.
"""

from __future__ import annotations

import contextlib
import io

import numpy as np
import pytest

from tactile_field_ros.field_io import load_field
from tactile_field_ros.synth.capture import CaptureConfig, capture_events, plan_capture
from tactile_field_ros.synth.ground_truth import part_tactile_levels
from tactile_field_ros.synth.objects import make_object
from tactile_field_ros_nodes.cli import main as cli
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.jobs.fuse import fuse_recording, save_fused_field

GRID = 32


@pytest.fixture(scope="module")
def fused(tmp_path_factory):
    out = tmp_path_factory.mktemp("fuse")
    obj = make_object("plant", 3)
    plan = plan_capture(obj, CaptureConfig(seed=3, views=2, gelsight_frames=400, image_width=64, image_height=48))
    rec = out / "plant.mcap"
    record_stream(capture_events(plan), rec, plan.metadata())
    cal = out / "cal.safetensors"
    with contextlib.redirect_stdout(io.StringIO()):
        assert cli(["calibrate-gelsight", "--synthetic-ball", str(out / "ball.mcap"), "--out", str(cal),
                    "--presses", "20"]) == 0
    return obj, fuse_recording(rec, calibration=str(cal), grid_size=GRID, progress=False), out


def test_touched_voxels_lie_on_the_surface(fused) -> None:
    obj, result, _ = fused
    grid, tf = result.field.grid, result.field.transform
    values = grid.values.ravel()
    touched = values > result.fusion.params.eps + 1e-6
    assert result.fusion.frames_fused > 150 and touched.sum() > 50
    voxel_m = 2.0 / tf.scale / GRID
    dist = np.abs(obj.sdf(tf.to_metric(grid.centres()[touched]))) / voxel_m
    assert np.percentile(dist, 90) < 1.0  # measured 0.59 voxel


def test_each_part_carries_its_true_response(fused) -> None:
    obj, result, _ = fused
    grid, tf = result.field.grid, result.field.transform
    values = grid.values.ravel()
    touched = values > result.fusion.params.eps + 1e-6
    part = obj.part_index(tf.to_metric(grid.centres()[touched]))
    levels = part_tactile_levels(obj)
    means = {}
    for index in np.unique(part):
        if (part == index).sum() >= 10:
            means[obj.parts[index].role] = values[touched][part == index].mean()
            # measured: pot 0.72 vs 0.66, foliage 0.149 vs 0.131 and 0.158 vs 0.154
            assert abs(means[obj.parts[index].role] - levels[index]) < 0.15, obj.parts[index].name
    assert means["foliage"] < 0.5 * means["pot"]


def test_eq5_cases_and_saved_file(fused) -> None:
    obj, result, out = fused
    grid, tf = result.field.grid, result.field.transform
    values = grid.values.ravel()
    eps = result.fusion.params.eps
    outside = obj.sdf(tf.to_metric(grid.centres())) > np.sqrt(3) * 2.0 / tf.scale / GRID
    assert np.all(values[outside] == 0.0)  # sigma = 0 -> 0
    assert np.any(values == np.float32(eps))  # inside but untouched -> eps
    assert values.max() <= 1.0
    path = save_fused_field(result, out / "field.npz")
    back, meta = load_field(path)
    assert np.array_equal(back.values, grid.values) and meta["kind"] == "plant"
    assert np.allclose(meta["unit_cube_center_m"], tf.center) and path.with_suffix(".png").stat().st_size > 10_000
