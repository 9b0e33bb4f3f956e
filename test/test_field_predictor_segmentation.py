# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""field_predictor on a live-camera-like scene: it segments the object itself before predicting.

The synthetic camera node renders the object on its table (``synthetic_background: scene``) and publishes
its pose; the predictor (shipped checkpoint, real torch) segments with the object's box, through the local
host with CDR round trips. The field it predicts from the scene must be the one it predicts from the same
view on white (what the camera sends with ``synthetic_background: white``), and far from the one it
predicts from the unsegmented scene. Aligned depth comes from a source stream, as a recorded bag would
give it.
"""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.geometry import Pose
from tactile_field_ros.model.checkpoint import load_checkpoint
from tactile_field_ros.sensors.segmentation import mask_iou
from tactile_field_ros.synth.camera_sweep import evaluation_views
from tactile_field_ros.synth.objects import make_object
from tactile_field_ros.synth.scene_depth import render_scene_frame
from tactile_field_ros.types import ImageFrame, ValidationError
from tactile_field_ros_nodes.camera import CameraNode, CameraParams
from tactile_field_ros_nodes.field_predictor import FieldPredictorNode, PredictorParams
from tactile_field_ros_nodes.local_host import LocalHost

KIND, SEED, W, H = "heavy", 205, 160, 120  # a held-out object (the shipped datasets use seeds 0-41)
DEPTH_TOPIC = "camera/aligned_depth_to_color/image_raw"
PERIOD_NS = 500_000_000  # the camera at 2 Hz


@pytest.fixture(scope="module")
def model():
    from tactile_field_ros_nodes.field_predictor import DEFAULT_CHECKPOINT

    net, _ = load_checkpoint(str(DEFAULT_CHECKPOINT))
    return net.eval()


@pytest.fixture(scope="module")
def scene():
    obj = make_object(KIND, SEED)
    camera = CameraNode(CameraParams(width=W, height=H))
    views = evaluation_views(obj, Pose.identity(), camera.intrinsics, camera.params.synthetic_views)
    return obj, camera.intrinsics, views


def _run(model, background: str, frames: int = 2, depth: list[ImageFrame] | None = None, **predictor):
    obj = make_object(KIND, SEED)
    box = {"object_bbox_min": obj.bbox[0].tolist(), "object_bbox_max": obj.bbox[1].tolist()}
    camera = CameraNode(CameraParams(synthetic_kind=KIND, synthetic_seed=SEED, width=W, height=H, rate_hz=2.0,
                                     max_frames=frames, synthetic_background=background))
    node = FieldPredictorNode(PredictorParams(grid_size=16, **box, **predictor), model=model)
    host = LocalHost([camera, node], strict_cdr=True)
    if depth is not None:
        host.add_source((DEPTH_TOPIC, d.stamp, d) for d in depth)
    with host:
        host.run(until_ns=(frames - 1) * PERIOD_NS + PERIOD_NS // 2)
    return node, host.stats


def _depth_frames(scene, frames: int, encoding: str = "16UC1") -> list[ImageFrame]:
    obj, intr, views = scene
    out = []
    for i in range(frames):
        f = render_scene_frame(obj, intr, views[i], seed=[7, i])
        data = f.depth_mm if encoding == "16UC1" else (f.depth_mm.astype(np.float32) / 1000.0)
        out.append(ImageFrame(i * PERIOD_NS, "camera_color_optical_frame", encoding, data))
    return out


def _silhouette(scene, index: int) -> np.ndarray:
    obj, intr, views = scene
    return render_scene_frame(obj, intr, views[index]).silhouette


def test_grabcut_input_predicts_the_white_background_field(model, scene) -> None:
    white, _ = _run(model, "white")
    segmented, stats = _run(model, "scene", segmentation="grabcut")
    raw, _ = _run(model, "scene")
    # each image comes before its pose (the camera publishes it first): it waits for the pose at its stamp
    assert stats.dropped_total == 0 and segmented.replaced == segmented.dropped_images == 0
    assert segmented.predictions == segmented.segmented == 2 and white.predictions == 2
    iou = mask_iou(segmented.last_mask, _silhouette(scene, 1))
    assert iou >= 0.9, iou
    ref = white.last_field.values
    gap_segmented = np.abs(segmented.last_field.values - ref).mean()
    gap_raw = np.abs(raw.last_field.values - ref).mean()
    print(f"mask IoU {iou:.4f}; field |segmented - white| {gap_segmented:.5f}, |scene - white| {gap_raw:.5f}")
    assert segmented.last_field.frame_id == "object" and gap_segmented < 0.2 * gap_raw


@pytest.mark.parametrize(("mode", "encoding"), [("depth", "16UC1"), ("auto", "32FC1")])
def test_depth_modes_use_the_aligned_depth_stream(model, scene, mode, encoding) -> None:
    node, stats = _run(model, "scene", frames=3, depth=_depth_frames(scene, 3, encoding), segmentation=mode)
    assert node.predictions == node.segmented == 3 and stats.dropped_total == 0
    iou = mask_iou(node.last_mask, _silhouette(scene, 2))
    assert iou >= 0.9, (mode, iou)


def test_depth_mode_without_depth_drops_every_image(model) -> None:
    node, stats = _run(model, "scene", frames=2, segmentation="depth")
    assert node.predictions == 0 and node.dropped_images == 2 and stats.dropped_total == 0


def test_bad_depth_images_are_dropped_and_counted(model, scene) -> None:
    bad = [ImageFrame(i * PERIOD_NS, "camera_color_optical_frame", "mono8", np.zeros((H, W), np.uint8))
           for i in range(2)]
    node, stats = _run(model, "scene", frames=2, depth=bad, segmentation="auto")
    assert stats.dropped[("field_predictor", "/" + DEPTH_TOPIC, "ValidationError")] == 2
    assert node.predictions == node.segmented == 2  # auto falls back to GrabCut
    misaligned = [ImageFrame(i * PERIOD_NS, "f", "16UC1", np.full((H // 2, W // 2), 500, np.uint16))
                  for i in range(2)]
    node, stats = _run(model, "scene", frames=2, depth=misaligned, segmentation="depth")
    assert node.predictions == 0 and node.dropped_images == 2


def test_segmentation_needs_the_object_box(model) -> None:
    with pytest.raises(ValidationError, match="'segmentation'.*object_bbox_min"):
        FieldPredictorNode(PredictorParams(segmentation="grabcut"), model=model)
    with pytest.raises(ValidationError, match="segmentation"):
        FieldPredictorNode(PredictorParams(segmentation="mask_rcnn"), model=model)
    with pytest.raises(ValidationError, match="'object_bbox_min'/'object_bbox_max': ObjectBox: max"):
        FieldPredictorNode(PredictorParams(segmentation="depth", object_bbox_min=[0.0, 0.0, 0.0],
                                           object_bbox_max=[0.1, 0.1, 0.0]), model=model)


def test_white_background_input_is_unchanged_without_segmentation(model) -> None:
    node, stats = _run(model, "white", frames=1)
    assert node.predictions == 1 and node.segmented == 0 and node.last_mask is None and stats.dropped_total == 0
