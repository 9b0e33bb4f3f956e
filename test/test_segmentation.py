# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Object segmentation of scene-background camera frames, scored against the renderer's own silhouettes.

Held-out objects (seeds no shipped dataset used) of every kind, seen from several views of the evaluation
sphere on their table, at a live camera's 4:3 aspect. The renderer's silhouette is the truth; the
segmenters see only the colour image, the aligned depth image, the object's box and the camera pose.
"""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.geometry import Pose
from tactile_field_ros.sensors.segmentation import (
    ObjectBox,
    box_prior,
    depth_grabcut_mask,
    depth_in_metres,
    depth_mask,
    grabcut_mask,
    mask_iou,
    project_points,
    whiten,
)
from tactile_field_ros.synth.camera_sweep import evaluation_views
from tactile_field_ros.synth.objects import make_object
from tactile_field_ros.synth.render import d435_intrinsics
from tactile_field_ros.synth.scene_depth import render_scene_frame
from tactile_field_ros.types import ValidationError

KINDS = ("plant", "light", "heavy")
HELD_OUT_SEEDS = (211, 212)  # the shipped datasets use seeds 0-41
VIEWS = (8, 47, 96)  # low, middle and high on the evaluation sphere's 120 views
IOU_TARGET = 0.9


@pytest.fixture(scope="module")
def frames():
    intr = d435_intrinsics(320, 240)
    out = []
    for kind in KINDS:
        for seed in HELD_OUT_SEEDS:
            obj = make_object(kind, seed)
            views = evaluation_views(obj, Pose.identity(), intr, 120)
            for v in VIEWS:
                out.append((kind, ObjectBox(*obj.bbox), render_scene_frame(obj, intr, views[v], seed=[seed, v])))
    return out


def _ious(frames, segment) -> dict[str, list[float]]:
    by_kind: dict[str, list[float]] = {k: [] for k in KINDS}
    for kind, box, f in frames:
        mask = segment(box, f)
        assert mask is not None and mask.shape == f.silhouette.shape
        by_kind[kind].append(mask_iou(mask, f.silhouette))
    return by_kind


def _report(name: str, by_kind: dict[str, list[float]]) -> np.ndarray:
    ious = np.concatenate([np.asarray(v) for v in by_kind.values()])
    print(f"{name}: mean IoU {ious.mean():.4f}, min {ious.min():.4f} over {ious.size} frames; "
          + ", ".join(f"{k} {np.mean(v):.4f}" for k, v in by_kind.items()))
    return ious


def test_grabcut_with_the_projected_box_meets_the_iou_target(frames) -> None:
    by_kind = _ious(frames, lambda box, f: grabcut_mask(f.rgb, box, f.camera_in_object, f.k))
    ious = _report("grabcut", by_kind)
    assert ious.mean() >= IOU_TARGET
    for kind, values in by_kind.items():
        assert np.mean(values) >= IOU_TARGET, kind


def test_depth_seeded_grabcut_meets_the_target_on_every_frame(frames) -> None:
    by_kind = _ious(frames, lambda box, f: depth_grabcut_mask(f.rgb, f.depth_mm, box, f.camera_in_object, f.k))
    assert _report("depth+grabcut", by_kind).min() >= IOU_TARGET


def test_depth_alone_meets_the_target_on_average(frames) -> None:
    by_kind = _ious(frames, lambda box, f: depth_mask(f.depth_mm, box, f.camera_in_object, f.k))
    assert _report("depth", by_kind).mean() >= IOU_TARGET


def test_depth_seeded_grabcut_holds_on_blurred_images(frames) -> None:
    """A lens and demosaicing blur edges that the sphere-traced renders draw crisp; depth keeps the mask."""
    import cv2

    by_kind = _ious(frames, lambda box, f: depth_grabcut_mask(cv2.GaussianBlur(f.rgb, (0, 0), 1.0), f.depth_mm, box,
                                                              f.camera_in_object, f.k))
    assert _report("depth+grabcut, blur 1 px", by_kind).mean() >= IOU_TARGET


def test_the_box_prior_holds_the_object_but_is_not_the_answer(frames) -> None:
    """The prior must contain the object (else GrabCut cannot find it), and alone scores far below the target."""
    ious = []
    for _, box, f in frames:
        prior = box_prior(box, f.camera_in_object, f.k, f.rgb.shape[1], f.rgb.shape[0])
        assert prior is not None and not np.any(f.silhouette & ~prior)
        ious.append(mask_iou(prior, f.silhouette))
    assert np.mean(ious) < 0.75


def test_whiten_paints_the_background_white_and_keeps_the_object() -> None:
    rgb = np.arange(4 * 5 * 3, dtype=np.uint8).reshape(4, 5, 3)
    mask = np.zeros((4, 5), bool)
    mask[1:3, 2:4] = True
    out = whiten(rgb, mask)
    np.testing.assert_array_equal(out[mask], rgb[mask])
    assert np.all(out[~mask] == 255) and rgb[0, 0, 0] == 0  # the input is not changed
    with pytest.raises(ValidationError, match="mask: shape"):
        whiten(rgb, mask[:3])


def test_projection_follows_the_pinhole_convention() -> None:
    k = np.array([[500.0, 0, 100.0], [0, 400.0, 80.0], [0, 0, 1]])
    camera = np.eye(4)
    camera[:3, 3] = [0.0, 0.0, -2.0]  # camera 2 m behind the origin, looking along +z
    uv, z = project_points(np.array([[0.0, 0.0, 0.0], [2.0, -1.0, 0.0]]), camera, k)
    np.testing.assert_allclose(uv, [[100.0, 80.0], [600.0, -120.0]])
    np.testing.assert_allclose(z, [2.0, 2.0])


def test_bad_inputs_are_refused_by_name() -> None:
    k = np.array([[500.0, 0, 32.0], [0, 500.0, 24.0], [0, 0, 1]])
    with pytest.raises(ValidationError, match="ObjectBox"):
        ObjectBox(np.zeros(3), np.array([0.1, 0.0, 0.1]))
    with pytest.raises(ValidationError, match="depth: expected uint16"):
        depth_in_metres(np.zeros((4, 4), np.int32))
    with pytest.raises(ValidationError, match="rgb: expected"):
        grabcut_mask(np.zeros((4, 4), np.uint8), ObjectBox(-np.ones(3), np.ones(3)), np.eye(4), k)
    with pytest.raises(ValidationError, match="camera_in_object"):
        grabcut_mask(np.zeros((48, 64, 3), np.uint8), ObjectBox(-np.ones(3), np.ones(3)), np.full((4, 4), np.nan), k)
    behind = np.eye(4)
    behind[:3, 3] = [0.0, 0.0, 5.0]  # the box lies behind the camera: no prior, no mask
    assert grabcut_mask(np.zeros((48, 64, 3), np.uint8), ObjectBox(-np.ones(3), np.ones(3)), behind, k) is None
    metres = depth_in_metres(np.array([[0, 1500]], np.uint16))
    assert np.isnan(metres[0, 0]) and metres[0, 1] == pytest.approx(1.5)
