# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""jobs.synthetic_dataset: population objects -> samples (cheap route for train, full route for judged splits).

Run small (a few presses, a 32^3 grid) but through the real simulator, estimator, fusion and renderer.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from tactile_field_ros.model.dataset import TactileFieldDataset, load_object, read_manifest
from tactile_field_ros.synth.population import build_member
from tactile_field_ros.synth.rebuild import object_from_metadata
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.jobs.calibrate_gelsight import calibrate_from_recording, record_synthetic_ball_session
from tactile_field_ros_nodes.jobs.synthetic_dataset import (
    ROUTES,
    SyntheticDatasetParams,
    assemble,
    build_samples,
    sample_dir,
)


@pytest.fixture(scope="module")
def calibration(tmp_path_factory: pytest.TempPathFactory) -> str:
    root = tmp_path_factory.mktemp("calibration")
    ball, _ = record_synthetic_ball_session(root / "ball.mcap")
    calibrate_from_recording(ball, root / "gelsight.safetensors")
    return str(root / "gelsight.safetensors")


@pytest.fixture(scope="module")
def built(tmp_path_factory: pytest.TempPathFactory, calibration: str) -> tuple[Path, SyntheticDatasetParams, list]:
    out = tmp_path_factory.mktemp("synthetic")
    params = SyntheticDatasetParams(train=3, validation=1, test=1, calibration=calibration, views=3, image_size=16,
                                    grid_size=32, gelsight_frames=250)
    return out, params, list(build_samples(out, params, progress=False))


def test_every_split_is_built_by_its_route_with_part_labels(built: tuple) -> None:
    out, params, lines = built
    assert len(lines) == 5 and not any("skipped" in line for line in lines), lines
    manifest = read_manifest(assemble(out, out / "dataset", params).parent)
    assert manifest["extra"]["split_counts"] == {"train": 3, "validation": 1, "test": 1}
    assert manifest["views"] == 3 and manifest["grid_shape"] == [32, 32, 32]
    for entry in manifest["objects"]:
        assert entry["metadata"]["truth_route"] == ROUTES[entry["split"]]
        assert entry["metadata"].get("cheap_route_mode") == ("median" if entry["split"] == "train" else None)
        assert entry["id"].startswith(entry["split"] + "-")
        arrays = load_object(out / "dataset", entry)
        labels, field = arrays["part_labels"], arrays["field"]
        assert ((labels >= 0) == (field > 0)).all()  # every voxel with S > 0 has a part, no other does
        assert labels.max() < len(entry["metadata"]["part_names"])
        assert (field > 0.02).any(), f"{entry['id']}: nothing touched"
    assert len(TactileFieldDataset(out / "dataset", "validation", side_views=1)) == 3


def test_labels_name_the_part_that_contains_the_voxel(built: tuple) -> None:
    out, params, _ = built
    entry = next(o for o in read_manifest(assemble(out, out / "dataset", params).parent)["objects"]
                 if o["split"] == "train")
    obj = object_from_metadata(entry["metadata"])
    assert obj.name == entry["id"]
    arrays = load_object(out / "dataset", entry)
    from tactile_field_ros.fusion.grid import UnitCubeTransform, voxel_centres

    meta = entry["metadata"]
    transform = UnitCubeTransform(np.asarray(meta["unit_cube_center_m"]), float(meta["unit_cube_scale_per_m"]))
    inside = arrays["part_labels"].reshape(-1) >= 0
    points = transform.to_metric(voxel_centres((32, 32, 32))[inside])
    distances = obj.part_distances(points)
    chosen = distances[np.arange(len(points)), arrays["part_labels"].reshape(-1)[inside]]
    assert np.allclose(chosen, distances.min(axis=1))


def test_a_rerun_resumes_and_subsets_take_the_first_training_objects(built: tuple) -> None:
    out, params, _ = built
    again = list(build_samples(out, params, progress=False))
    assert all(line.endswith("done before") for line in again), again
    manifest = read_manifest(assemble(out, out / "subset", params, train_objects=2).parent)
    train_ids = [o["id"] for o in manifest["objects"] if o["split"] == "train"]
    assert train_ids == [build_member("train", i).name for i in range(2)]
    with pytest.raises(ValidationError, match="only 3 built"):
        assemble(out, out / "too_many", params, train_objects=4)


def test_samples_an_earlier_population_named_are_counted_as_the_reason_for_too_few(built: tuple,
                                                                                    tmp_path: Path) -> None:
    out, params, _ = built
    import shutil

    copy = tmp_path / "copy"
    shutil.copytree(out / "samples", copy / "samples")
    member = sample_dir(copy, "train", build_member("train", 1).name)
    member.rename(member.with_name("train-heavy-retired_template-1"))  # as if its template had since changed
    with pytest.raises(ValidationError, match=r"only 2 built .*\(1 training samples there are not members"):
        assemble(copy, copy / "dataset", params, train_objects=3)
    with pytest.raises(ValidationError, match=r"only 3 built under \S+$"):  # nothing stray: no hint
        assemble(out, out / "too_many", params, train_objects=4)


def test_an_object_that_cannot_be_fused_is_kept_as_a_reason(built: tuple, tmp_path: Path) -> None:
    out, params, _ = built
    name = build_member("train", 0).name
    sample = sample_dir(out, "train", name)
    copy = tmp_path / "copy"
    import shutil

    shutil.copytree(out / "samples", copy / "samples")
    shutil.rmtree(sample_dir(copy, "train", name))
    sample_dir(copy, "train", name).with_name(f"{name}.skip").write_text("no contact frame could be fused")
    manifest = read_manifest(assemble(copy, copy / "dataset", params).parent)
    assert manifest["extra"]["split_counts"]["train"] == 2
    assert manifest["extra"]["skipped"] == [f"{name}: no contact frame could be fused"]
    assert sample.is_dir()


def test_bad_parameters_are_refused_before_any_work(tmp_path: Path) -> None:
    with pytest.raises(ValidationError, match="calibration"):
        SyntheticDatasetParams(train=1, validation=1, test=0, calibration=str(tmp_path / "missing.safetensors"))
    with pytest.raises(ValidationError, match="train"):
        SyntheticDatasetParams(train=-1, validation=0, test=0)
    with pytest.raises(ValidationError, match="views"):
        SyntheticDatasetParams(train=1, validation=0, test=0, views=1)
    with pytest.raises(ValidationError, match="gelsight_frames"):
        SyntheticDatasetParams(train=1, validation=0, test=0, gelsight_frames=10**9)
    assert json.loads(json.dumps(SyntheticDatasetParams(train=1, validation=0, test=0).__dict__))


def test_rebuilding_from_metadata() -> None:
    for split in ("train", "validation", "test"):
        obj = build_member(split, 4)
        again = object_from_metadata(obj.metadata())
        assert again.name == obj.name and [p.material for p in again.parts] == [p.material for p in obj.parts]
    with pytest.raises(ValidationError, match="seed"):
        object_from_metadata({"kind": "plant", "seed": -3})
    with pytest.raises(ValidationError, match="design"):
        object_from_metadata({"kind": "plant", "seed": 1, "split": "train", "recipe": "template"})
    with pytest.raises(ValueError, match="not one the train split draws"):
        held_out = build_member("test", 0)
        object_from_metadata({**held_out.metadata(), "split": "train"})
