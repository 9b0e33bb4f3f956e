# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Dataset shards + manifest: round trip, validation, the source-view normalization of the loader."""

from __future__ import annotations

import json

import numpy as np
import pytest
from safetensors import safe_open

from tactile_field_ros.model.camera import canonical_c2w
from tactile_field_ros.model.dataset import ObjectSample, TactileFieldDataset, read_manifest, write_dataset
from tactile_field_ros.model.toy_data import toy_object_samples
from tactile_field_ros.model.voxel_sampling import grid_points
from tactile_field_ros.types import ValidationError


@pytest.fixture(scope="module")
def toy_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("ds")
    write_dataset(root, toy_object_samples(5, views=4, image_size=16, grid=(12, 10, 8)), objects_per_shard=2,
                  progress=False)
    return root


def test_manifest_and_shards(toy_dir):
    m = read_manifest(toy_dir)
    assert m["views"] == 4 and m["image_size"] == [16, 16] and m["grid_shape"] == [12, 10, 8]
    assert m["shards"] == ["shard_00000.safetensors", "shard_00001.safetensors", "shard_00002.safetensors"]
    assert [o["split"] for o in m["objects"]].count("test") == 1
    with safe_open(str(toy_dir / "shard_00000.safetensors"), framework="np") as f:
        assert f.get_tensor("ball_000/images").dtype == np.uint8
        assert f.get_tensor("ball_000/cameras").shape == (4, 16)
        assert f.get_tensor("ball_000/field").dtype == np.float16
    assert not list(toy_dir.glob("*.pkl")) and not list(toy_dir.glob("*.pt"))


def test_loader_normalizes_to_the_source_view(toy_dir):
    ds = TactileFieldDataset(toy_dir, "train", side_views=2, voxel_samples=None)
    assert len(ds) == 4 * 4
    item = ds[5]
    dist = np.linalg.norm(item["view_c2w"][0, :3, 3].numpy())
    np.testing.assert_allclose(item["view_c2w"][0].numpy(), canonical_c2w(dist), atol=1e-5)
    np.testing.assert_allclose(item["camera"][:12].numpy(), [1, 0, 0, 0, 0, 0, -1, -dist, 0, 1, 0, 0], atol=1e-5)
    # voxel points are the object-frame grid moved by the same rigid transform; values are the stored field
    t = item["object_to_net"].numpy().astype(np.float64)
    pts_obj = (item["points"].numpy() - t[:3, 3]) @ t[:3, :3]
    np.testing.assert_allclose(pts_obj, grid_points((12, 10, 8)), atol=1e-5)
    assert item["target"].shape == (960,) and float(item["weights"].sum()) == 960
    assert item["image"].max() <= 1.0 and item["image"].shape == (3, 16, 16)
    assert ds[5]["view"] == item["view"] and not np.array_equal(ds[5]["view_c2w"], ds[6]["view_c2w"])


def test_sampled_voxels_and_epochs(toy_dir):
    ds = TactileFieldDataset(toy_dir, "test", side_views=3, voxel_samples=64, seed=3)
    a = ds[0]
    assert a["points"].shape == (64, 3) and ds[0]["points"].equal(a["points"])  # deterministic per epoch
    ds.set_epoch(1)
    assert not ds[0]["points"].equal(a["points"])


def test_contact_stratum_draws_touched_voxels(toy_dir):
    plain = TactileFieldDataset(toy_dir, "train", voxel_samples=400, object_fraction=0.5, seed=1)
    strat = TactileFieldDataset(toy_dir, "train", voxel_samples=400, object_fraction=0.25, contact_fraction=0.5,
                                contact_eps=0.02, seed=1)
    a, b = plain[3], strat[3]
    assert (b["target"] > 0.02).float().mean() >= 0.5 > float((a["target"] > 0.02).float().mean())
    # importance weights keep the sums honest: the weighted contact share estimates the true one in both
    truth = float((plain.object_arrays(0)["field"] > 0.02).mean())
    for item in (a, b):
        share = float((item["weights"] * (item["target"] > 0.02)).sum() / item["weights"].sum())
        assert share == pytest.approx(truth, rel=0.5)


def test_validation_errors(tmp_path):
    good = toy_object_samples(1, views=2, image_size=8, grid=(4, 4, 4))[0]
    with pytest.raises(ValidationError, match="images"):
        ObjectSample("a", "plant", "train", good.images.astype(np.float32), good.c2w, good.intrinsics, good.field)
    with pytest.raises(ValidationError, match="split"):
        ObjectSample("a", "plant", "val", good.images, good.c2w, good.intrinsics, good.field)
    with pytest.raises(ValidationError, match="object_id"):
        ObjectSample("a/b", "plant", "train", good.images, good.c2w, good.intrinsics, good.field)
    bad = good.field.copy()
    bad[0, 0, 0] = np.nan
    with pytest.raises(ValidationError, match="field"):
        ObjectSample("a", "plant", "train", good.images, good.c2w, good.intrinsics, bad)
    write_dataset(tmp_path, [good], progress=False)
    manifest = json.loads((tmp_path / "manifest.json").read_text())
    manifest["version"] = 99
    (tmp_path / "manifest.json").write_text(json.dumps(manifest))
    with pytest.raises(ValidationError, match="version"):
        read_manifest(tmp_path)
    with pytest.raises(ValidationError, match="side_views"):
        manifest["version"] = 1
        (tmp_path / "manifest.json").write_text(json.dumps(manifest))
        TactileFieldDataset(tmp_path, "train", side_views=2)


def test_loader_cameras_reproduce_the_images_silhouettes(tmp_path):
    # render the known ball through our renderer with the loader's network-frame cameras (source + side
    # views) and compare with the silhouettes of the independently rendered images
    import torch

    from tactile_field_ros.model.camera import pixel_rays
    from tactile_field_ros.model.renderer import render_rays

    samples = toy_object_samples(1, views=5, image_size=24, grid=(8, 8, 8), seed=4, test_fraction=0.0)
    write_dataset(tmp_path, samples, progress=False)
    radius = samples[0].metadata["radius"]
    item = TactileFieldDataset(tmp_path, "train", side_views=4, voxel_samples=8)[2]

    def ball(p):
        inside = p.norm(dim=-1) < radius
        return torch.where(inside, torch.full(inside.shape, 500.0), torch.zeros(inside.shape)), \
            torch.zeros(*inside.shape, 3)

    for j in range(5):
        o, d = pixel_rays(item["view_c2w"][j][None], item["view_intrinsics"][j][None], 24, 0, 0, 24)
        out = render_rays(ball, o, d, 64, torch.ones(1, 3), deterministic=True)
        rendered = out["opacity"].reshape(24, 24) > 0.5
        seen = item["view_images"][j].min(0).values < 0.99
        inter, union = (rendered & seen).sum().item(), (rendered | seen).sum().item()
        assert union > 20 and inter / union > 0.9, (j, inter, union)


def test_part_labels_and_the_validation_split_round_trip(tmp_path):
    import dataclasses

    from tactile_field_ros.model.dataset import load_object

    a, b = toy_object_samples(2, views=2, image_size=8, grid=(4, 4, 4))
    labels = np.where(a.field > 0, 1, -1).astype(np.int64)
    samples = [dataclasses.replace(a, split="validation", part_labels=labels), dataclasses.replace(b, split="test")]
    write_dataset(tmp_path, samples, progress=False)
    manifest = read_manifest(tmp_path)
    first, second = manifest["objects"]
    assert first["part_labels"] is True and "part_labels" not in second
    got = load_object(tmp_path, first)["part_labels"]
    assert got.dtype == np.int16 and np.array_equal(got, labels)
    assert "part_labels" not in load_object(tmp_path, second)
    assert len(TactileFieldDataset(tmp_path, "validation", side_views=1)) == 2  # one object x two views
    with pytest.raises(ValidationError, match="part_labels"):
        dataclasses.replace(a, part_labels=labels[:, :, :2])
    with pytest.raises(ValidationError, match="part_labels"):
        dataclasses.replace(a, part_labels=labels - 5)
