# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""build-dataset: small synthetic captures -> shards + manifest the trainer's loader reads.

Real parts throughout: captures recorded as MCAP by the synth + recorder, fused by the fusion pipeline, loaded
by the model's TactileFieldDataset. Cameras are checked geometrically: the ground-truth object voxels,
projected with each stored pose and intrinsics, must land on the object's pixels of the stored image.
"""

from __future__ import annotations

import contextlib
import io
import json

import numpy as np
import pytest

from tactile_field_ros.model.dataset import TactileFieldDataset, load_object, read_manifest
from tactile_field_ros.synth.capture import CaptureConfig, capture_events, plan_capture
from tactile_field_ros.synth.objects import make_object
from tactile_field_ros.types import ValidationError
from tactile_field_ros_nodes.cli import main as cli
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.jobs.dataset_builder import (
    BuildParams,
    assemble_dataset,
    build_dataset,
    recording_sample,
    resize_views,
    split_by_object,
)

GRID = 16


@pytest.fixture(scope="module")
def captures(tmp_path_factory):
    out = tmp_path_factory.mktemp("captures")
    recs = []
    for i, (kind, design) in enumerate((("heavy", "stone"), ("plant", "cactus"), ("heavy", "books"))):
        plan = plan_capture(make_object(kind, i, design),
                            CaptureConfig(seed=i, views=3, gelsight_frames=300, image_width=64, image_height=48))
        rec = out / f"{plan.obj.name}.mcap"
        record_stream(capture_events(plan), rec, plan.metadata())
        recs.append(rec)
    cal = out / "cal.safetensors"
    with contextlib.redirect_stdout(io.StringIO()):
        assert cli(["calibrate-gelsight", "--synthetic-ball", str(out / "ball.mcap"), "--out", str(cal),
                    "--presses", "20"]) == 0
    return out, recs, cal


def _object_pixels_hit(arrays: dict[str, np.ndarray], view: int, white: bool, shift: float = 0.0) -> float:
    """Fraction of the projected object voxels that land on non-background pixels of the stored image.

    ``shift`` moves the camera sideways (unit-frame units) first: a negative control for the check.
    """
    field = arrays["field"].astype(np.float32)
    idx = np.argwhere(field > 0)
    pts = -1.0 + (idx + 0.5) * 2.0 / np.asarray(field.shape)
    c2w = arrays["c2w"][view].astype(np.float64)
    c2w[:3, 3] += shift * c2w[:3, 0]
    w2c = np.linalg.inv(c2w)
    pc = pts @ w2c[:3, :3].T + w2c[:3, 3]
    k = arrays["intrinsics"][view]
    u = np.round(pc[:, 0] / pc[:, 2] * k[0, 0] + k[0, 2] - 0.5).astype(int)
    v = np.round(pc[:, 1] / pc[:, 2] * k[1, 1] + k[1, 2] - 0.5).astype(int)
    img = arrays["images"][view].transpose(1, 2, 0)
    h, w = img.shape[:2]
    inside = (u >= 0) & (u < w) & (v >= 0) & (v < h)
    if not shift:
        assert inside.mean() > 0.95  # the object is in view
    px = img[v[inside], u[inside]].astype(int)
    on = px.min(axis=1) < 250 if white else np.abs(px - img[0, 0].astype(int)).sum(axis=1) > 30
    return float(on.sum() / len(idx))  # voxels projected off the image count as misses


def test_rendered_views_dataset(captures, tmp_path) -> None:
    _, recs, cal = captures
    params = BuildParams(calibration=str(cal), views=4, image_size=32, grid_size=GRID, test_objects=1, workers=1)
    manifest_path = build_dataset(recs, tmp_path / "ds", params, progress=False)
    manifest = read_manifest(tmp_path / "ds")
    assert manifest_path.name == "manifest.json" and manifest["views"] == 4
    assert manifest["image_size"] == [32, 32] and manifest["grid_shape"] == [GRID] * 3
    assert sorted(o["split"] for o in manifest["objects"]) == ["test", "train", "train"]
    assert {o["kind"] for o in manifest["objects"]} == {"heavy", "plant"}
    assert not list((tmp_path / "ds").glob("*.pkl")) and all(s.endswith(".safetensors") for s in manifest["shards"])
    for entry in manifest["objects"]:
        a = load_object(tmp_path / "ds", entry)
        assert a["images"].shape == (4, 3, 32, 32) and a["images"].dtype == np.uint8
        assert a["field"].max() > 0.05  # fused contacts are in the ground truth
        for view in range(4):
            # coarse 16^3 voxels overhang the silhouette a little: measured 0.84-1.0
            assert _object_pixels_hit(a, view, white=True) > 0.75
            assert _object_pixels_hit(a, view, white=True, shift=2.0) < 0.3
        # off the object the rendered background is white (segmented input)
        assert (a["images"] == 255).all(axis=1).mean() > 0.3
    ds = TactileFieldDataset(tmp_path / "ds", "train", side_views=2, voxel_samples=64)
    item = ds[0]
    assert item["image"].shape == (3, 32, 32) and item["points"].shape == (64, 3)


def test_recording_images_dataset_via_cli(captures, tmp_path) -> None:
    _, recs, cal = captures
    buf = io.StringIO()
    with contextlib.redirect_stdout(buf):
        assert cli(["build-dataset", *map(str, recs[:2]), "--out", str(tmp_path / "ds"), "--calibration", str(cal),
                    "--grid", str(GRID), "--image-size", "32", "--test-objects", "1", "--quiet"]) == 0
    assert "1 train / 1 test" in buf.getvalue()
    manifest = json.loads((tmp_path / "ds" / "manifest.json").read_text())
    assert manifest["extra"]["views_source"] == "recording"
    assert 1 <= manifest["views"] <= 3
    for entry in manifest["objects"]:
        a = load_object(tmp_path / "ds", entry)
        # the sweep images have a table and backdrop; the object still covers the projected voxels
        assert _object_pixels_hit(a, 0, white=False) > 0.6


def test_assembling_one_recording_at_a_time_writes_the_same_dataset(captures, tmp_path) -> None:
    # the path bench/dense_press_dataset.py takes when recordings outgrow the disk: fuse each, then assemble
    _, recs, cal = captures
    params = BuildParams(calibration=str(cal), views=3, image_size=32, grid_size=GRID, test_objects=1)
    build_dataset(recs, tmp_path / "whole", params, progress=False)
    samples = [recording_sample(r, "train", params) for r in recs]
    assemble_dataset(samples, tmp_path / "parts", params, extra={"gelsight_frames": 300})
    whole, parts = read_manifest(tmp_path / "whole"), read_manifest(tmp_path / "parts")
    assert parts["objects"] == whole["objects"] and parts["extra"]["gelsight_frames"] == 300
    assert parts["extra"]["split_counts"] == whole["extra"]["split_counts"] == {"train": 2, "validation": 0, "test": 1}
    for entry in whole["objects"]:
        a, b = load_object(tmp_path / "whole", entry), load_object(tmp_path / "parts", entry)
        assert a.keys() == b.keys() and all(np.array_equal(a[k], b[k]) for k in a)
    with pytest.raises(ValidationError, match="samples: none"):
        assemble_dataset([], tmp_path / "none", params)


def test_split_is_by_object_and_stratified() -> None:
    kinds = {f"{k}-{i}": k for k, n in (("plant", 14), ("light", 14), ("heavy", 12)) for i in range(n)}
    split = split_by_object(kinds, 8, seed=0)
    test = [o for o, s in split.items() if s == "test"]
    assert len(test) == 8 and sorted(kinds[o] for o in test).count("heavy") == 2
    assert split == split_by_object(kinds, 8, seed=0) and split != split_by_object(kinds, 8, seed=1)
    with pytest.raises(ValidationError, match="test_objects"):
        split_by_object({"a": "plant", "b": "plant"}, 2)


def test_resize_scales_intrinsics_per_axis() -> None:
    images = np.zeros((2, 48, 64, 3), np.uint8)
    k = np.tile(np.array([[50.0, 0, 32], [0, 40, 24], [0, 0, 1]]), (2, 1, 1))
    out, k2 = resize_views(images, k, 32)
    assert out.shape == (2, 3, 32, 32)
    np.testing.assert_allclose(k2[0], [[25, 0, 16], [0, 80 / 3, 16], [0, 0, 1]])


def test_bad_input_is_refused(captures, tmp_path) -> None:
    with pytest.raises(ValidationError, match="views"):
        BuildParams(views=1)
    with pytest.raises(ValidationError, match="calibration"):
        BuildParams(calibration=str(tmp_path / "missing.safetensors"))
    with pytest.raises(ValidationError, match="no such file"):
        build_dataset([tmp_path / "nope.mcap"], tmp_path / "ds", BuildParams(grid_size=GRID), progress=False)
