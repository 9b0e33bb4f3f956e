# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The training dataset on disk: ``manifest.json`` + ``shard_XXXXX.safetensors`` (no pickles), and its loader.

Per object a shard holds ``<id>/images`` (V, 3, H, W) uint8, ``<id>/cameras`` (V, 16) float32 (OpenLRM's
camera feature of each view, in the *object* frame, un-normalized), ``<id>/c2w`` (V, 4, 4) float32 OpenCV
camera-to-object poses, ``<id>/intrinsics`` (V, 3, 3) float32 pixel intrinsics and ``<id>/field`` (D, H, W)
float16/float32, the ground-truth tactile field in the object's normalized [-1, 1]^3 frame (grid convention
of ``voxel_sampling.grid_points``), and, where the builder knows the object's parts (the synthetic world),
``<id>/part_labels`` (D, H, W) int16: the part each voxel lies in (-1 outside), so evaluation can score
the level read per part (the manifest entry says ``"part_labels": true``). Source-view normalization
(``camera.py``) happens in the loader, because every view serves as a source in turn.
"""

from __future__ import annotations

import json
import os
import re
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import torch
from safetensors import safe_open
from safetensors.numpy import save_file
from torch.utils.data import Dataset
from tqdm import tqdm

from tactile_field_ros.model.camera import camera_feature, normalize_intrinsics, object_to_network
from tactile_field_ros.model.kind_head import kind_index
from tactile_field_ros.model.losses import CONTACT_EPS
from tactile_field_ros.model.voxel_sampling import index_to_points, sample_voxels
from tactile_field_ros.types import ValidationError
from tactile_field_ros.validation import json_object

FORMAT = "tactile_field_ros.dataset"
VERSION = 1
_ID_RE = re.compile(r"^[A-Za-z0-9_.\-]+$")
#: "validation" is where recipes are chosen; "test" (the held-out objects) is scored once per shipped model.
SPLITS = ("train", "validation", "test")


@dataclass
class ObjectSample:
    """One object: its posed views and its ground-truth field (what ``build-dataset`` has to produce)."""

    object_id: str
    kind: str
    split: str
    images: np.ndarray  # (V, 3, H, W) uint8 RGB
    c2w: np.ndarray  # (V, 4, 4) OpenCV camera-to-object, object frame normalized to [-1, 1]^3
    intrinsics: np.ndarray  # (V, 3, 3) pixel intrinsics of the images
    field: np.ndarray  # (D, H, W) ground-truth tactile field S
    metadata: dict[str, Any] = field(default_factory=dict)
    part_labels: np.ndarray | None = None  # (D, H, W) part index of each voxel, -1 outside; None: unknown

    def __post_init__(self) -> None:
        if not isinstance(self.object_id, str) or not _ID_RE.match(self.object_id):
            raise ValidationError(f"object_id: {self.object_id!r} must match {_ID_RE.pattern}")
        if self.split not in SPLITS:
            raise ValidationError(f"{self.object_id}: split must be one of {SPLITS}, got {self.split!r}")
        img = np.asarray(self.images)
        if img.ndim != 4 or img.shape[1] != 3 or img.dtype != np.uint8:
            raise ValidationError(f"{self.object_id}: images must be (V, 3, H, W) uint8, got {img.shape} {img.dtype}")
        v = img.shape[0]
        if v < 1:
            raise ValidationError(f"{self.object_id}: images: need at least one view")
        c2w = np.asarray(self.c2w, dtype=np.float32)
        k = np.asarray(self.intrinsics, dtype=np.float32)
        if c2w.shape != (v, 4, 4):
            raise ValidationError(f"{self.object_id}: c2w must be ({v}, 4, 4), got {c2w.shape}")
        if k.shape != (v, 3, 3):
            raise ValidationError(f"{self.object_id}: intrinsics must be ({v}, 3, 3), got {k.shape}")
        f = np.asarray(self.field)
        if f.ndim != 3 or not np.issubdtype(f.dtype, np.floating):
            raise ValidationError(f"{self.object_id}: field must be a (D, H, W) float array, got {f.shape} {f.dtype}")
        for name, arr in (("c2w", c2w), ("intrinsics", k), ("field", f)):
            if not np.all(np.isfinite(arr)):
                raise ValidationError(f"{self.object_id}: {name} contains NaN or inf")
        if np.linalg.norm(c2w[:, :3, 3], axis=-1).min() < 1e-6:
            raise ValidationError(f"{self.object_id}: c2w: a camera sits at the object origin")
        if self.part_labels is not None:
            labels = np.asarray(self.part_labels)
            if labels.shape != f.shape or not np.issubdtype(labels.dtype, np.integer) or labels.min() < -1 \
                    or labels.max() > np.iinfo(np.int16).max:
                raise ValidationError(f"{self.object_id}: part_labels must be integers >= -1 of the field's shape "
                                      f"{f.shape}, got {labels.shape} {labels.dtype}")
            self.part_labels = labels.astype(np.int16)
        self.images, self.c2w, self.intrinsics, self.field = img, c2w, k, f


def _shard_name(i: int) -> str:
    return f"shard_{i:05d}.safetensors"


def write_dataset(out_dir: str | os.PathLike[str], samples: Iterable[ObjectSample], *, objects_per_shard: int = 8,
                  field_dtype: str = "float16", extra: dict[str, Any] | None = None, progress: bool = True) -> Path:
    """Write samples as shards + ``manifest.json``; returns the manifest path. All objects share V, H, W, grid."""
    if field_dtype not in ("float16", "float32"):
        raise ValidationError(f"field_dtype: must be 'float16' or 'float32', got {field_dtype!r}")
    if objects_per_shard < 1:
        raise ValidationError(f"objects_per_shard: must be >= 1, got {objects_per_shard}")
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    objects: list[dict[str, Any]] = []
    shards: list[str] = []
    pending: dict[str, np.ndarray] = {}
    ref: dict[str, Any] = {}

    def flush() -> None:
        if pending:
            name = _shard_name(len(shards))
            save_file(pending, str(out / name), metadata={"format": FORMAT})
            shards.append(name)
            pending.clear()

    for s in tqdm(samples, desc="dataset", unit="obj", disable=not progress):
        v, _, h, w = s.images.shape
        shape = {"views": v, "image_size": [h, w], "grid_shape": list(s.field.shape)}
        if not ref:
            ref = shape
        elif shape != ref:
            raise ValidationError(f"{s.object_id}: views/image size/grid {shape} differ from the first object's {ref}")
        if any(o["id"] == s.object_id for o in objects):
            raise ValidationError(f"object_id: duplicate {s.object_id!r}")
        k_norm = normalize_intrinsics(s.intrinsics, w, h)
        pending[f"{s.object_id}/images"] = np.ascontiguousarray(s.images)
        pending[f"{s.object_id}/cameras"] = camera_feature(s.c2w, k_norm)
        pending[f"{s.object_id}/c2w"] = np.ascontiguousarray(s.c2w, dtype=np.float32)
        pending[f"{s.object_id}/intrinsics"] = np.ascontiguousarray(s.intrinsics, dtype=np.float32)
        pending[f"{s.object_id}/field"] = np.ascontiguousarray(s.field, dtype=field_dtype)
        entry = {"id": s.object_id, "kind": s.kind, "split": s.split, "shard": _shard_name(len(shards)),
                 "metadata": s.metadata}
        if s.part_labels is not None:
            pending[f"{s.object_id}/part_labels"] = np.ascontiguousarray(s.part_labels, dtype=np.int16)
            entry["part_labels"] = True
        objects.append(entry)
        if len(objects) % objects_per_shard == 0:
            flush()
    flush()
    if not objects:
        raise ValidationError("samples: no objects given")
    manifest = {
        "format": FORMAT, "version": VERSION, **ref, "field_dtype": field_dtype,
        "camera_convention": "c2w: OpenCV camera-to-object (x right, y down, z forward), object frame [-1,1]^3; "
                             "intrinsics: pixels; cameras: OpenLRM 16-d (OpenGL c2w[:3,:4] + fx,fy,cx,cy / W,H), "
                             "object frame, not normalized to the source view",
        "grid_convention": "field[i,j,k] at x_i = -1 + (i + 0.5) * 2 / D, y_j (H), z_k (W)",
        "objects": objects, "shards": shards, "extra": extra or {},
    }
    path = out / "manifest.json"
    path.write_text(json.dumps(manifest, indent=2))
    return path


def read_manifest(root: str | os.PathLike[str]) -> dict[str, Any]:
    """Read and check ``manifest.json``."""
    path = Path(root) / "manifest.json"
    if not path.is_file():
        raise ValidationError(f"dataset {root}: no manifest.json")
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ValidationError(f"{path}: not a text file (byte {exc.start} is not UTF-8)") from exc
    manifest = json_object(text, str(path))
    if manifest.get("format") != FORMAT:
        raise ValidationError(f"{path}: format {manifest.get('format')!r}, expected {FORMAT!r}")
    if manifest.get("version") != VERSION:
        raise ValidationError(f"{path}: version {manifest.get('version')!r}, this code reads {VERSION}")
    for key in ("views", "image_size", "grid_shape", "objects", "shards"):
        if key not in manifest:
            raise ValidationError(f"{path}: missing {key!r}")
    _check_manifest_layout(path, manifest)
    return manifest


def _check_manifest_layout(path: Path, manifest: dict[str, Any]) -> None:
    """The types of the manifest's entries, so a damaged file is one error naming the key, not a TypeError later."""
    def positive_ints(value: Any, n: int | None) -> bool:
        return (isinstance(value, list) and (n is None or len(value) == n) and bool(value)
                and all(isinstance(v, int) and not isinstance(v, bool) and v > 0 for v in value))

    for key, n in (("views", None), ("image_size", 2), ("grid_shape", 3)):
        value = [manifest[key]] if key == "views" else manifest[key]
        if not positive_ints(value, n):
            wanted = "a positive integer" if n is None else f"a list of {n} positive integers"
            raise ValidationError(f"{path}: {key!r} must be {wanted}, got {str(manifest[key])[:80]}")
    shards = manifest["shards"]
    if not isinstance(shards, list) or not all(isinstance(s, str) for s in shards):
        raise ValidationError(f"{path}: 'shards' must be a list of file names")
    objects = manifest["objects"]
    if not isinstance(objects, list):
        raise ValidationError(f"{path}: 'objects' must be a list, got {type(objects).__name__}")
    for i, entry in enumerate(objects):
        if not isinstance(entry, dict):
            raise ValidationError(f"{path}: objects[{i}] must be an object, got {type(entry).__name__}")
        for key in ("id", "split", "shard"):
            if not isinstance(entry.get(key), str):
                raise ValidationError(f"{path}: objects[{i}] needs a string {key!r}, got {str(entry.get(key))[:80]}")
        if entry["split"] not in SPLITS:
            raise ValidationError(f"{path}: objects[{i}] split {entry['split']!r} is not one of {SPLITS}")
        if entry["shard"] not in shards:
            raise ValidationError(f"{path}: objects[{i}] shard {entry['shard']!r} is not in 'shards'")


def load_object(root: str | os.PathLike[str], entry: dict[str, Any]) -> dict[str, np.ndarray]:
    """All arrays of one manifest object entry (``part_labels`` too when the entry has them)."""
    shard = Path(root) / entry["shard"]
    if not shard.is_file():
        raise ValidationError(f"dataset {root}: shard {entry['shard']} of object {entry['id']} is missing")
    out = {}
    names = ("images", "cameras", "c2w", "intrinsics", "field") + (("part_labels",) if entry.get("part_labels") else ())
    with safe_open(str(shard), framework="np") as f:
        for name in names:
            key = f"{entry['id']}/{name}"
            if key not in f.keys():
                raise ValidationError(f"{shard}: missing tensor {key}")
            out[name] = f.get_tensor(key)
    labels = out.get("part_labels")
    if labels is not None and (labels.shape != out["field"].shape or not np.issubdtype(labels.dtype, np.integer)):
        raise ValidationError(f"{shard}: {entry['id']}/part_labels is {labels.shape} {labels.dtype}, expected "
                              f"integers of the field's shape {out['field'].shape}")
    return out


class TactileFieldDataset(Dataset):
    """Training/evaluation samples: item = (object, source view); returns torch tensors in the network frame.

    Keys of an item: ``image`` (3, H, W) float [0, 1] source image; ``camera`` (16,) normalized source camera;
    ``object_to_net`` (4, 4); ``view_images`` (1 + side_views, 3, H, W) the source and side views;
    ``view_c2w`` (1 + side_views, 4, 4) their poses in the network frame; ``view_intrinsics`` normalized;
    ``points`` (n, 3) voxel centres in the network frame, ``target`` (n,) ground-truth S there and ``weights``
    (n,) importance weights (all voxels with weight 1 when ``voxel_samples`` is None); ``kind`` the object's
    class index in ``kinds.KINDS`` (``kind_head.UNKNOWN_KIND`` when its manifest kind is not one of them).
    """

    def __init__(self, root: str | os.PathLike[str], split: str | None = "train", *, side_views: int = 2,
                 voxel_samples: int | None = 4096, object_fraction: float = 0.5, seed: int = 0,
                 views: list[int] | None = None, contact_fraction: float = 0.0,
                 contact_eps: float = CONTACT_EPS, network_frame: str = "source") -> None:
        self.root = Path(root)
        self.network_frame = network_frame
        self.manifest = read_manifest(self.root)
        if split is not None and split not in SPLITS:
            raise ValidationError(f"split: must be one of {SPLITS} or None, got {split!r}")
        self.objects = [o for o in self.manifest["objects"] if split is None or o["split"] == split]
        if not self.objects:
            raise ValidationError(f"dataset {root}: no objects in split {split!r}")
        self.n_views = int(self.manifest["views"])
        if side_views < 0 or side_views > self.n_views - 1:
            raise ValidationError(f"side_views: {side_views} needs at least {side_views + 1} views, dataset has "
                                  f"{self.n_views}")
        self.views = list(range(self.n_views)) if views is None else list(views)
        self.side_views = side_views
        self.voxel_samples = voxel_samples
        self.object_fraction = object_fraction
        self.contact_fraction = contact_fraction
        self.contact_eps = contact_eps
        self.seed = seed
        self.epoch = 0
        self.grid_shape = tuple(int(x) for x in self.manifest["grid_shape"])
        self.height, self.width = (int(x) for x in self.manifest["image_size"])
        self._cache: dict[str, dict[str, np.ndarray]] = {}

    def set_epoch(self, epoch: int) -> None:
        """Change the random draws (side views, voxels) per epoch, deterministically."""
        self.epoch = int(epoch)

    def __len__(self) -> int:
        return len(self.objects) * len(self.views)

    def object_arrays(self, obj_index: int) -> dict[str, np.ndarray]:
        """Cached arrays of one object (+ the flat indices of its S > 0 and S > contact_eps voxels)."""
        entry = self.objects[obj_index]
        if entry["id"] not in self._cache:
            arrays = load_object(self.root, entry)
            flat = arrays["field"].reshape(-1)
            arrays["object_index"] = np.flatnonzero(flat > 0)
            arrays["contact_index"] = np.flatnonzero(flat > self.contact_eps)
            self._cache[entry["id"]] = arrays
        return self._cache[entry["id"]]

    def source_image(self, index: int) -> tuple[torch.Tensor, int]:
        """Item ``index``'s source image (3, H, W) float in [0, 1] and its object's kind class, nothing else.

        What the kind loss reads of extra samples (``TrainConfig.kind_batch``): no voxels, views or poses.
        """
        obj_index, view_slot = divmod(index, len(self.views))
        image = self.object_arrays(obj_index)["images"][self.views[view_slot]].astype(np.float32) / 255.0
        return torch.from_numpy(image), kind_index(self.objects[obj_index].get("kind"))

    def __getitem__(self, index: int) -> dict[str, torch.Tensor]:
        obj_index, view_slot = divmod(index, len(self.views))
        src = self.views[view_slot]
        a = self.object_arrays(obj_index)
        rng = np.random.default_rng([self.seed, self.epoch, index])
        others = np.array([v for v in range(self.n_views) if v != src])
        side = rng.choice(others, size=self.side_views, replace=False) if self.side_views else np.zeros(0, int)
        chosen = np.concatenate([[src], side]).astype(int)
        k_norm = normalize_intrinsics(a["intrinsics"][chosen], self.width, self.height)
        t = object_to_network(a["c2w"][src].astype(np.float64), self.network_frame)
        c2w_net = t[None] @ a["c2w"][chosen].astype(np.float64)
        camera = camera_feature(c2w_net[0], k_norm[0])
        field = a["field"].reshape(-1)
        total = field.size
        if self.voxel_samples is None:
            idx = np.arange(total)
            weights = np.ones(total, np.float32)
        else:
            idx, weights = sample_voxels(a["object_index"], total, self.voxel_samples, rng, self.object_fraction,
                                         a["contact_index"], self.contact_fraction)
        pts = index_to_points(idx, self.grid_shape).astype(np.float64)
        pts_net = pts @ t[:3, :3].T + t[:3, 3]
        images = a["images"][chosen].astype(np.float32) / 255.0
        return {
            "image": torch.from_numpy(images[0]),
            "camera": torch.from_numpy(camera),
            "object_to_net": torch.from_numpy(t.astype(np.float32)),
            "view_images": torch.from_numpy(images),
            "view_c2w": torch.from_numpy(c2w_net.astype(np.float32)),
            "view_intrinsics": torch.from_numpy(k_norm.astype(np.float32)),
            "points": torch.from_numpy(pts_net.astype(np.float32)),
            "target": torch.from_numpy(field[idx].astype(np.float32)),
            "weights": torch.from_numpy(weights),
            "object_index": torch.tensor(obj_index),
            "kind": torch.tensor(kind_index(self.objects[obj_index].get("kind"))),
            "view": torch.tensor(src),
        }
