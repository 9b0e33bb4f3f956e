# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Capture recordings -> the training dataset (shards + JSON manifest), split by object.

Each recording goes through the capture fusion (``jobs.fuse.fuse_recording``) for its ground-truth field on the
paper's grid over [-1, 1]^3. Its views are either the recording's own posed images (``views=None``: the
camera sweep, poses from mocap) or ``views`` renders over the sphere of the paper's evaluation protocol
(``synth.camera_sweep.evaluation_views``: the stand-in for the paper's NeRF renders, possible because a
synthetic recording names its object). Images are resized to the network's square input (each axis scaled
on its own, intrinsics scaled likewise, as the predictor node and the demo do), poses expressed in the
field's normalized frame. The split is by object (never by view) and stratified by kind, so held-out
objects are unseen shapes of every kind.
"""

from __future__ import annotations

import dataclasses
import logging
import os
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.model.dataset import SPLITS, ObjectSample, write_dataset
from tactile_field_ros.types import ValidationError

log = logging.getLogger(__name__)

DEFAULT_IMAGE_SIZE = 64  # the tiny model's input
DEFAULT_TEST_OBJECTS = 8  # the paper: 32 train / 8 held out


@dataclass(frozen=True)
class BuildParams:
    """Knobs of one dataset build (validated here, so a bad flag is refused before any work)."""

    calibration: str | None = None  # GelSight calibration file for the classical estimator
    views: int | None = None  # None: the recording's own images; N: N rendered evaluation views per object
    image_size: int = DEFAULT_IMAGE_SIZE
    grid_size: int = 100
    test_objects: int = DEFAULT_TEST_OBJECTS
    seed: int = 0
    workers: int = 1
    field_dtype: str = "float16"
    background: str = "white"  # rendered views: "white" (segmented, as LRM's inputs) or "scene" (table, backdrop)

    def __post_init__(self) -> None:
        if self.background not in ("white", "scene"):
            raise ValidationError(f"background: expected 'white' or 'scene', got {self.background!r}")
        if self.views is not None and (not isinstance(self.views, int) or self.views < 2):
            raise ValidationError(f"views: need an integer >= 2 (source + a side view), got {self.views!r}")
        for name in ("image_size", "grid_size", "workers"):
            v = getattr(self, name)
            if not isinstance(v, int) or v < 1:
                raise ValidationError(f"{name}: must be a positive integer, got {v!r}")
        if not isinstance(self.test_objects, int) or self.test_objects < 0:
            raise ValidationError(f"test_objects: must be an integer >= 0, got {self.test_objects!r}")
        if self.calibration is not None and not Path(self.calibration).is_file():
            raise ValidationError(f"calibration: no such file {self.calibration}")


def split_by_object(kinds: dict[str, str], test_objects: int, seed: int = 0) -> dict[str, str]:
    """Object id -> "train"/"test": ``test_objects`` held out, spread over the kinds in proportion.

    Deterministic for a seed: within each kind the ids are shuffled, then test places go round-robin
    over the kinds (largest first), leaving each kind with more than one object a training object.
    """
    if test_objects >= len(kinds) and kinds:
        raise ValidationError(f"test_objects: {test_objects} leaves no training object among {len(kinds)}")
    rng = np.random.default_rng(seed)
    by_kind: dict[str, list[str]] = {}
    for oid in sorted(kinds):
        by_kind.setdefault(kinds[oid], []).append(oid)
    for ids in by_kind.values():
        rng.shuffle(ids)
    order = sorted(by_kind, key=lambda k: (-len(by_kind[k]), k))
    capacity = {k: max(1, len(by_kind[k]) - 1) for k in order}  # keep a training object of each kind if possible
    test: list[str] = []
    taken = dict.fromkeys(order, 0)
    while len(test) < test_objects and any(taken[k] < capacity[k] for k in order):
        for k in order:
            if len(test) < test_objects and taken[k] < capacity[k]:
                test.append(by_kind[k][taken[k]])
                taken[k] += 1
    return {oid: ("test" if oid in test else "train") for oid in kinds}


def resize_views(images: np.ndarray, intrinsics: np.ndarray, size: int) -> tuple[np.ndarray, np.ndarray]:
    """(V, H, W, 3) images -> (V, 3, size, size) uint8 and intrinsics scaled per axis to match."""
    import cv2

    v, h, w = images.shape[:3]
    out = np.empty((v, 3, size, size), np.uint8)
    for i in range(v):
        img = images[i] if (h, w) == (size, size) else cv2.resize(images[i], (size, size),
                                                                     interpolation=cv2.INTER_AREA)
        out[i] = img.transpose(2, 0, 1)
    k = np.array(intrinsics, dtype=np.float64, copy=True)
    k[:, 0] *= size / w
    k[:, 1] *= size / h
    return out, k


def rendered_views(meta: dict[str, Any], transform: Any, count: int, size: int, seed: int,
                   background: str = "white") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``count`` evaluation-protocol renders of a synthetic recording's object: images, c2w (unit frame), K."""
    from tactile_field_ros.geometry import Pose
    from tactile_field_ros.synth.rebuild import object_from_metadata

    for key in ("kind", "seed", "design", "object_pose_world"):
        if key not in meta:
            raise ValidationError(f"recording metadata: missing {key!r}; --views needs a synthetic recording "
                                  "(real captures: leave --views out to use their own images)")
    place = meta["object_pose_world"]
    object_in_world = Pose(np.asarray(place["position"], float), np.asarray(place["orientation_xyzw"], float))
    return object_views(object_from_metadata(meta), object_in_world, transform, count, size, seed, background)


def object_views(obj: Any, object_in_world: Any, transform: Any, count: int, size: int, seed: int,
                 background: str = "white") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``count`` evaluation-protocol renders of a synthetic object: images, c2w (field's unit frame), K.

    ``background="white"`` paints every pixel off the object white: the segmented input LRM-family models
    take (OpenLRM removes the background first) and what their white-background photometric loss expects.
    """
    from tactile_field_ros.synth.camera_sweep import evaluation_views
    from tactile_field_ros.synth.render import d435_intrinsics, render_view

    intr = d435_intrinsics(size, size)
    images, poses = [], []
    for i, cam in enumerate(evaluation_views(obj, object_in_world, intr, count)):
        res = render_view(obj, intr, cam, object_in_world, rng=np.random.default_rng([seed, int(obj.seed), i]))
        rgb = np.array(res.rgb, dtype=np.uint8, copy=True)
        if background == "white":
            rgb[~res.silhouette.astype(bool)] = 255
        c2w = (object_in_world.inverse() @ cam).as_matrix()
        c2w[:3, 3] = transform.to_unit(c2w[:3, 3][None])[0]
        images.append(rgb.transpose(2, 0, 1))
        poses.append(c2w)
    return (np.ascontiguousarray(np.stack(images), dtype=np.uint8), np.stack(poses),
            np.repeat(intr.k[None].astype(np.float64), count, axis=0))


def recording_sample(recording: str | os.PathLike[str], split: str, params: BuildParams) -> ObjectSample:
    """One recording -> its ObjectSample (fused ground truth + posed views at the network's size)."""
    from tactile_field_ros_nodes.jobs.fuse import fuse_recording, recording_metadata
    from tactile_field_ros_nodes.jobs.views import posed_views

    recording = Path(recording)
    meta = recording_metadata(recording)
    fused = fuse_recording(recording, calibration=params.calibration, grid_size=params.grid_size, progress=False)
    gt = fused.field
    if params.views is None:
        pv = posed_views(recording, clock_offset_ns=int(meta.get("mocap", {}).get("clock_offset_ns", 0)),
                         transform=gt.transform)
        images, k = resize_views(pv.images, pv.intrinsics, params.image_size)
        c2w = pv.c2w
        source = "recording"
    else:
        images, c2w, k = rendered_views(meta, gt.transform, params.views, params.image_size, params.seed,
                                         params.background)
        source = f"rendered (evaluation_views, {params.background} background)"
    object_id = str(meta.get("name") or recording.stem)
    info = {"recording": recording.name, "views_source": source, "frames_fused": int(fused.fusion.frames_fused),
            **{key: meta[key] for key in ("kind", "seed", "design", "object_pose_world") if key in meta},
            **gt.transform.as_metadata()}
    return ObjectSample(object_id=object_id, kind=str(meta.get("kind", "unknown")), split=split, images=images,
                        c2w=c2w, intrinsics=k, field=gt.grid.values.astype(np.float32), metadata=info)


def _build_one(state: dict[str, Any], path: str) -> ObjectSample | str:
    """A sample, or the reason this recording cannot be used (a capture without any fused contact)."""
    try:
        return recording_sample(path, "train", state["params"])
    except ValidationError as exc:
        return f"{Path(path).name}: {exc}"


def _common_views(samples: list[ObjectSample]) -> list[ObjectSample]:
    """Recordings may drop a few views (untrusted poses): keep the same, evenly spread count for all."""
    n = min(s.images.shape[0] for s in samples)
    out = []
    for s in samples:
        keep = np.round(np.linspace(0, s.images.shape[0] - 1, n)).astype(int)
        out.append(ObjectSample(s.object_id, s.kind, s.split, s.images[keep], s.c2w[keep], s.intrinsics[keep],
                                s.field, s.metadata))
    return out


def build_dataset(recordings: list[str | os.PathLike[str]], out_dir: str | os.PathLike[str],
                  params: BuildParams | None = None, *, progress: bool = True) -> Path:
    """Fuse + pose every recording, split by object, write shards + manifest; returns the manifest path."""
    from tqdm import tqdm

    from tactile_field_ros.synth.parallel import ordered_map
    from tactile_field_ros_nodes.jobs.fuse import recording_metadata

    params = params or BuildParams()
    paths = [Path(r) for r in recordings]
    if not paths:
        raise ValidationError("recordings: none given")
    for p in paths:
        if not p.is_file():
            raise ValidationError(f"recordings: no such file {p}")
    names = set()
    for p in paths:
        oid = str(recording_metadata(p).get("name") or p.stem)
        if oid in names:
            raise ValidationError(f"recordings: object {oid!r} appears twice ({p})")
        names.add(oid)
    results = list(tqdm(ordered_map(_build_one, [str(p) for p in paths], {"params": params}, params.workers),
                        total=len(paths), desc="build-dataset", unit="rec", disable=not progress))
    skipped = [r for r in results if isinstance(r, str)]
    for reason in skipped:
        log.warning("skipped %s", reason)
    samples = [r for r in results if not isinstance(r, str)]
    if not samples:
        raise ValidationError("recordings: none could be fused: " + "; ".join(skipped))
    return assemble_dataset(samples, out_dir, params, skipped=skipped)


def assemble_dataset(samples: list[ObjectSample], out_dir: str | os.PathLike[str], params: BuildParams,
                     *, skipped: list[str] | None = None, extra: dict[str, Any] | None = None) -> Path:
    """Split fused samples by object, give them a common view count, write shards + manifest.

    The second half of :func:`build_dataset`, public so a builder that fuses one recording at a time (and
    deletes it, when recordings outgrow the disk: bench/dense_press_dataset.py) writes the same dataset.
    """
    if not samples:
        raise ValidationError("samples: none given")
    skipped = list(skipped or [])
    splits = split_by_object({s.object_id: s.kind for s in samples}, params.test_objects, params.seed)
    samples = [dataclasses.replace(s, split=splits[s.object_id]) for s in samples]
    samples = _common_views(samples)
    info = {"builder": __name__, "views_source": samples[0].metadata["views_source"],
            "params": {k: getattr(params, k) for k in ("views", "image_size", "grid_size", "test_objects", "seed",
                                                       "background")},
            "split_counts": {s: sum(1 for v in splits.values() if v == s) for s in SPLITS},
            "skipped": skipped, **(extra or {})}
    return write_dataset(out_dir, samples, field_dtype=params.field_dtype, extra=info, progress=False)
