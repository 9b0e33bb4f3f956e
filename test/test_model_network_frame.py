# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``network_frame: object``: triplanes in the object frame, the real source pose as the camera feature.

Every view of an object then asks for one and the same field. The loader, training and prediction must
agree on the frame, and checkpoints that predate the option keep OpenLRM's source frame.
"""

from __future__ import annotations

import json

import numpy as np
import pytest
import torch

from tactile_field_ros.model.camera import camera_feature, normalize_intrinsics, object_to_network
from tactile_field_ros.model.checkpoint import load_checkpoint, save_checkpoint
from tactile_field_ros.model.config import get_config
from tactile_field_ros.model.dataset import TactileFieldDataset, load_object, read_manifest, write_dataset
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.predict import SourceCamera, predict_field
from tactile_field_ros.model.toy_data import MICRO_MODEL, look_at_c2w, toy_object_samples
from tactile_field_ros.model.training import train
from tactile_field_ros.model.voxel_sampling import grid_points
from tactile_field_ros.types import ValidationError
from tactile_field_ros_nodes.share import model_weights_dir

MICRO = {**MICRO_MODEL, "network_frame": "object"}


@pytest.fixture(scope="module")
def toy_dir(tmp_path_factory):
    root = tmp_path_factory.mktemp("frame_ds")
    write_dataset(root, toy_object_samples(3, views=4, image_size=16, grid=(12, 10, 8)), progress=False)
    return root


def test_the_frame_is_validated_and_defaults_to_openlrms():
    assert get_config("tiny").network_frame == "source"
    assert all(get_config(s).network_frame == "source" for s in ("small", "base", "large"))
    with pytest.raises(ValidationError, match="network_frame: expected one of"):
        get_config({**MICRO, "network_frame": "world"})
    with pytest.raises(ValidationError, match="network_frame: expected one of"):
        object_to_network(np.eye(4), "camera")
    with pytest.raises(ValidationError, match="NaN"):
        object_to_network(np.full((4, 4), np.nan), "object")


def test_loader_keeps_the_object_frame_and_feeds_the_real_pose(toy_dir):
    ds = TactileFieldDataset(toy_dir, "train", side_views=2, voxel_samples=None, network_frame="object")
    entry = next(o for o in read_manifest(toy_dir)["objects"] if o["split"] == "train")
    arrays = load_object(toy_dir, entry)
    for index in range(4):  # the first object's four source views
        item = ds[index]
        src = int(item["view"])
        np.testing.assert_array_equal(item["object_to_net"].numpy(), np.eye(4, dtype=np.float32))
        np.testing.assert_allclose(item["points"].numpy(), grid_points((12, 10, 8)), atol=1e-6)
        np.testing.assert_allclose(item["view_c2w"][0].numpy(), arrays["c2w"][src], atol=1e-6)
        k = normalize_intrinsics(arrays["intrinsics"][src], 16, 16)
        np.testing.assert_allclose(item["camera"].numpy(), camera_feature(arrays["c2w"][src], k), atol=1e-6)
    # the same voxels and targets whatever the source view: one field per object
    np.testing.assert_array_equal(ds[0]["target"].numpy(), ds[3]["target"].numpy())
    assert not np.allclose(ds[0]["camera"].numpy(), ds[3]["camera"].numpy())


def test_prediction_reads_the_object_grid_directly():
    torch.manual_seed(0)
    model = TactileLRM(MICRO)
    for p in model.synthesizer.parameters():
        torch.nn.init.normal_(p, std=0.3)
    model.eval()
    img = torch.rand(3, 16, 16)
    c2w = look_at_c2w(np.array([1.5, -1.2, 0.9]))
    k = np.array([[14.0, 0, 8], [0, 14.0, 8], [0, 0, 1]])
    cam = SourceCamera(c2w, k, 16, 16)
    feat, t = cam.network_inputs("object")
    np.testing.assert_array_equal(t, np.eye(4))
    np.testing.assert_allclose(feat, camera_feature(c2w, normalize_intrinsics(k, 16, 16)))
    field = predict_field(model, img, cam, grid_shape=(6, 5, 4))
    with torch.no_grad():
        planes = model.forward_planes(img[None], torch.from_numpy(feat)[None])
        want = model.tactile_field(planes, torch.from_numpy(grid_points((6, 5, 4)))[None]).reshape(6, 5, 4)
    np.testing.assert_allclose(field, want.numpy(), rtol=1e-5, atol=1e-7)
    np.testing.assert_array_equal(predict_field(model, img, cam, (6, 5, 4), exact=False), field)
    # the source frame gives another field from the same weights: the frame is not a no-op
    source = TactileLRM({**MICRO, "network_frame": "source"})
    source.load_state_dict(model.state_dict())
    assert not np.allclose(predict_field(source.eval(), img, cam, (6, 5, 4)), field)


def test_training_in_the_object_frame_and_the_checkpoint_keeps_it(toy_dir, tmp_path):
    cfg = {"dataset": str(toy_dir), "out_dir": str(tmp_path / "run"), "model": MICRO, "max_steps": 3,
           "epochs": 1, "batch_size": 1, "patch_size": 8, "voxel_samples": 128, "freeze": [], "progress": False,
           "num_threads": 1, "name": "model"}
    train(cfg)
    model, _ = load_checkpoint(tmp_path / "run" / "model")
    assert model.config.network_frame == "object"
    # a checkpoint written before the option existed loads in OpenLRM's source frame
    stem = save_checkpoint(tmp_path / "old", TactileLRM({**MICRO, "network_frame": "source"})).with_suffix("")
    meta = json.loads(stem.with_suffix(".json").read_text())
    meta["model"].pop("network_frame")
    stem.with_suffix(".json").write_text(json.dumps(meta))
    assert load_checkpoint(stem)[0].config.network_frame == "source"
    for name in ("tiny_tactile", "tiny_photometric_only"):
        assert load_checkpoint(model_weights_dir() / name)[0].config.network_frame == "source"
