# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""evaluate's scene-background rows: held-out synthetic objects re-rendered on their table, segmented, predicted.

A small dataset of synthetic objects (white-background views at the shipped network's input size, a
geometry field from each object's SDF) is evaluated with the shipped checkpoint. The scene inputs must be
the stored views again once segmented (which also checks that the unit-cube poses were put back in metres
correctly), the report must carry the scene table beside Table I, and datasets without synthetic objects
must say why they have no scene rows.
"""

from __future__ import annotations

import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from tactile_field_ros.evaluation.report import format_scene_table
from tactile_field_ros.fusion import unit_cube_transform, voxel_centres
from tactile_field_ros.geometry import Pose
from tactile_field_ros.model.dataset import ObjectSample, read_manifest, write_dataset
from tactile_field_ros.synth.camera_sweep import evaluation_views
from tactile_field_ros.synth.objects import make_object
from tactile_field_ros.synth.render import d435_intrinsics, render_view
from tactile_field_ros.types import ValidationError
from tactile_field_ros_nodes.field_predictor import DEFAULT_CHECKPOINT
from tactile_field_ros_nodes.jobs.evaluate import EvalParams, evaluate, scene_inputs, synthetic_object

SIZE, GRID, VIEWS = 64, 16, 2
OBJECTS = (("plant", 221), ("light", 222), ("heavy", 223), ("heavy", 224))  # held out: not in the shipped data


def _sample(kind: str, seed: int, split: str) -> ObjectSample:
    obj = make_object(kind, seed)
    transform = unit_cube_transform(*obj.bbox)
    inside = obj.sdf(transform.to_metric(voxel_centres((GRID,) * 3))) < 0
    field = np.where(inside, 0.3, 0.0).astype(np.float32).reshape((GRID,) * 3)
    intr = d435_intrinsics(SIZE, SIZE)
    # placed as a capture places it: off the world origin, turned about z (the lighting moves with it)
    place = Pose(np.array([0.45, 0.1, 0.0]), Rotation.from_euler("z", 0.7 * seed).as_quat())
    images, c2w = [], []
    for i, cam in enumerate(evaluation_views(obj, place, intr, 12)[2:2 + 5 * VIEWS:5]):
        res = render_view(obj, intr, cam, place, rng=np.random.default_rng([seed, i]))
        rgb = res.rgb.copy()
        rgb[~res.silhouette] = 255
        images.append(rgb.transpose(2, 0, 1))
        m = (place.inverse() @ cam).as_matrix()
        m[:3, 3] = transform.to_unit(m[:3, 3][None])[0]
        c2w.append(m)
    meta = {"kind": kind, "seed": seed, "design": obj.design, **transform.as_metadata(),
            "object_pose_world": {"position": place.position.tolist(), "orientation_xyzw": place.orientation.tolist()}}
    return ObjectSample(f"{kind}-{seed}", kind, split, np.stack(images), np.stack(c2w),
                        np.repeat(intr.k[None], VIEWS, axis=0), field, meta)


@pytest.fixture(scope="module")
def dataset(tmp_path_factory):
    root = tmp_path_factory.mktemp("scene_eval") / "ds"
    samples = [_sample(kind, seed, "train" if i == 0 else "test") for i, (kind, seed) in enumerate(OBJECTS)]
    write_dataset(root, samples, progress=False)
    return root


def test_segmented_scene_inputs_are_the_white_views_again(dataset) -> None:
    manifest = read_manifest(dataset)
    from tactile_field_ros.model.dataset import load_object

    for entry in manifest["objects"]:
        arrays = load_object(dataset, entry)
        obj = synthetic_object(entry["metadata"])
        for v in range(VIEWS):
            segmented, raw, iou = scene_inputs(obj, entry["metadata"], arrays["c2w"][v], arrays["intrinsics"][v],
                                               (SIZE, SIZE), (320, 240), "grabcut", [0, v])
            white = arrays["images"][v].astype(float)
            gap, raw_gap = np.abs(segmented - white).mean(), np.abs(raw - white).mean()
            assert iou >= 0.9 and gap < 0.1 * raw_gap, (entry["id"], v, iou, gap, raw_gap)


def test_report_puts_scene_rows_beside_white_background(dataset, tmp_path) -> None:
    report = evaluate(DEFAULT_CHECKPOINT, dataset, tmp_path / "out",
                      EvalParams(baseline=None, views=VIEWS, workers=1, qualitative_rows=0, field_files=False,
                                 scene_size=(160, 120)), progress=False)
    scene = report["scene_inputs"]
    print(scene["table"], scene["mask_iou"], sep="\n")
    pairs = (len(OBJECTS) - 1) * VIEWS
    assert scene["objects"] == len(OBJECTS) - 1 and scene["mask_iou"]["frames"] == pairs
    assert scene["mask_iou"]["mean"] >= 0.9
    assert report["ours_scene"]["pairs"] == report["ours_scene_raw"]["pairs"] == report["ours"]["pairs"] == pairs
    white, segmented = report["ours"]["mean"], report["ours_scene"]["mean"]
    assert abs(segmented["iou"] - white["iou"]) < 0.05 and abs(segmented["f1"] - white["f1"]) < 0.05
    assert "scene, segmented" in scene["table"] and scene["table"] == format_scene_table(
        {m: {**report[m], "pairs": report[m]["pairs"]} for m in ("ours", "ours_scene", "ours_scene_raw")})


def test_scene_rows_are_skipped_with_the_reason(dataset, tmp_path) -> None:
    report = evaluate(DEFAULT_CHECKPOINT, dataset, tmp_path / "none",
                      EvalParams(baseline=None, views=1, workers=1, objects=1, qualitative_rows=0, field_files=False,
                                 scene_segmentation="none"), progress=False)
    assert report["scene_inputs"] == {"skipped": "scene_segmentation: none"} and "ours_scene" not in report
    with pytest.raises(ValidationError, match="scene_segmentation"):
        EvalParams(scene_segmentation="mask_rcnn")
    with pytest.raises(ValidationError, match="scene_size"):
        EvalParams(scene_size=(8, 6))
    assert synthetic_object({"kind": "heavy"}) is None


def test_command_prints_the_scene_table(dataset, tmp_path, capsys) -> None:
    from tactile_field_ros_nodes.cli import main as cli

    assert cli(["evaluate", str(DEFAULT_CHECKPOINT), str(dataset), "--out", str(tmp_path / "cli"), "--baseline",
                "none", "--views", "1", "--objects", "1", "--workers", "1", "--quiet"]) == 0
    out = capsys.readouterr().out
    assert "ours from scene-background inputs (grabcut; mask IoU mean" in out and "| scene, segmented |" in out
