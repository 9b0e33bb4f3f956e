# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A dataset straight from the synthetic world at scale: population objects -> posed views + ground truth.

Thirty-odd captured objects cannot teach per-part stiffness from one image, and a full capture costs
~45 s and 1.6 GB an object (mostly GelSight images). So objects come from the train / validation /
test populations of :mod:`tactile_field_ros.synth.population` (held-out designs and a reserved
stiffness band in test), and the ground truth of training objects comes from the cheap route
(:func:`jobs.cheap_truth.cheap_truth_field`: the plan's true pressures through the measured
estimator error model, fused by the same node). Validation and test objects always take the full
route (record the capture, then ``fuse_recording``: rendered tactile images through the classical
estimator), since they are what recipes and shipped models are judged on. Views are renders over the
evaluation sphere (as ``build-dataset --views`` makes them) and every sample carries its part labels.

Each object is written as a one-object dataset under ``OUT/samples/<split>/<name>`` the moment it is
done (a ``.skip`` file says why an object could not be used), so an interrupted build resumes where it
stopped; :func:`assemble` then writes ``OUT/dataset`` from the samples present, optionally only the
first N training objects (the learning curve's subsets).
"""

from __future__ import annotations

import json
import tempfile
import time
from collections.abc import Iterator
from dataclasses import asdict, dataclass
from pathlib import Path
from typing import Any

import numpy as np

from tactile_field_ros.model.dataset import SPLITS, ObjectSample, load_object, read_manifest, write_dataset
from tactile_field_ros.synth.capture import CaptureConfig
from tactile_field_ros.validation import ValidationError

#: The ground-truth route of each split: judged splits always take the full route.
ROUTES = {"train": "cheap", "validation": "full", "test": "full"}
#: The builder's order: what recipes and models are judged on first, so a partial build is already usable.
BUILD_ORDER = ("validation", "test", "train")
#: The cheap route takes the error model's conditional medians rather than seeded draws: measured against
#: the full route on 12 objects (bench/cheap_ground_truth.py), medians agree better on every figure
#: (IoU at tau 0.05/0.1/0.3: 0.878/0.887/0.887 vs 0.848/0.832/0.813; touched-level MAE 0.055 vs 0.083),
#: and the full route is what the judged splits are scored against.
CHEAP_ROUTE_MODE = "median"
#: Camera views of the recorded capture itself; the dataset's views are rendered separately.
CAPTURE_VIEWS, CAPTURE_IMAGE = 2, (64, 48)


@dataclass(frozen=True)
class SyntheticDatasetParams:
    """Sizes of one build (validated before any object is built)."""

    train: int = 1000
    validation: int = 24
    test: int = 24
    calibration: str = ""  # GelSight calibration for the full route (tactile-field calibrate-gelsight)
    views: int = 24
    image_size: int = 64
    grid_size: int = 100
    # The paper's campaign size (CaptureConfig's default): at 2000 frames a fused field touches 11 % of a
    # validation object's surface and caps an image-only predictor at IoU 0.26; at 7000, 27 % and 0.37
    # (bench/press_coverage.py), and the cheap route still meets its agreement goals (bench/cheap_ground_truth.py).
    gelsight_frames: int = CaptureConfig.gelsight_frames
    population_seed: int = 0
    workers: int = 1
    background: str = "white"
    field_dtype: str = "float16"

    def __post_init__(self) -> None:
        for name in ("train", "validation", "test"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or not 0 <= value <= 1_000_000:
                raise ValidationError(f"{name}: expected an integer in [0, 1000000], got {value!r}")
        for name, low, high in (("views", 2, 1000), ("image_size", 8, 1024), ("grid_size", 8, 256),
                                ("gelsight_frames", 25, 100_000), ("workers", 1, 64)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
                raise ValidationError(f"{name}: expected an integer in [{low}, {high}], got {value!r}")
        if self.background not in ("white", "scene"):
            raise ValidationError(f"background: expected 'white' or 'scene', got {self.background!r}")
        if (self.validation or self.test) and not Path(self.calibration).is_file():
            raise ValidationError(f"calibration: the full route (validation, test) needs a GelSight calibration "
                                  f"file; no such file {self.calibration!r}")

    def count(self, split: str) -> int:
        """Objects of ``split`` in this build."""
        return int(getattr(self, split))


def sample_dir(out: Path, split: str, name: str) -> Path:
    """Where object ``name`` of ``split`` is kept as a one-object dataset."""
    return out / "samples" / split / name


def _capture_config(params: SyntheticDatasetParams, obj: Any) -> CaptureConfig:
    return CaptureConfig(seed=int(obj.seed), views=CAPTURE_VIEWS, gelsight_frames=params.gelsight_frames,
                         image_width=CAPTURE_IMAGE[0], image_height=CAPTURE_IMAGE[1])


def _full_route_field(plan: Any, params: SyntheticDatasetParams, work: Path) -> tuple[Any, int]:
    """Record the capture, fuse it as ``fuse-recording`` does, delete the recording: (field, frames fused)."""
    from tactile_field_ros.synth.capture import capture_events
    from tactile_field_ros_nodes.jobs.capture import record_stream
    from tactile_field_ros_nodes.jobs.fuse import fuse_recording

    work.mkdir(parents=True, exist_ok=True)
    with tempfile.TemporaryDirectory(dir=work) as tmp:
        rec = Path(tmp) / f"{plan.obj.name}.mcap"
        record_stream(capture_events(plan), rec, plan.metadata(), overwrite=True)
        fused = fuse_recording(rec, calibration=params.calibration, grid_size=params.grid_size, progress=False)
    return fused.field, int(fused.fusion.frames_fused)


def _cheap_route_field(plan: Any, params: SyntheticDatasetParams) -> tuple[Any, int]:
    from tactile_field_ros_nodes.jobs.cheap_truth import cheap_truth_field

    result = cheap_truth_field(plan, seed=None if CHEAP_ROUTE_MODE == "median" else int(plan.obj.seed),
                               grid_size=params.grid_size)
    return result.field, int(result.fusion.frames_fused)


def part_label_grid(obj: Any, transform: Any, field: np.ndarray) -> np.ndarray:
    """The part each voxel with S > 0 lies in (the nearest part's index), -1 elsewhere; int16."""
    from tactile_field_ros.fusion.grid import voxel_centres

    labels = np.full(field.shape, -1, np.int16)
    inside = field.reshape(-1) > 0
    if inside.any():
        points = transform.to_metric(voxel_centres(field.shape)[inside])
        labels.reshape(-1)[inside] = obj.part_index(points).astype(np.int16)
    return labels


def build_object(split: str, index: int, params: SyntheticDatasetParams, work: Path) -> ObjectSample:
    """Object ``index`` of ``split``: plan its capture, fuse its ground truth by the split's route, render views."""
    from tactile_field_ros.synth.capture import plan_capture
    from tactile_field_ros.synth.population import build_member
    from tactile_field_ros_nodes.jobs.dataset_builder import object_views

    t0 = time.monotonic()
    obj = build_member(split, index, params.population_seed)
    plan = plan_capture(obj, _capture_config(params, obj))
    t_plan = time.monotonic()
    route = ROUTES[split]
    truth, frames = (_full_route_field(plan, params, work) if route == "full" else _cheap_route_field(plan, params))
    t_truth = time.monotonic()
    field = truth.grid.values.astype(np.float32)
    images, c2w, k = object_views(obj, plan.object_home, truth.transform, params.views, params.image_size,
                                  params.population_seed, params.background)
    labels = part_label_grid(obj, truth.transform, field)
    meta = plan.metadata()
    info = {"population_index": index, "truth_route": route, "frames_fused": frames,
            **({"cheap_route_mode": CHEAP_ROUTE_MODE} if route == "cheap" else {}),
            "views_source": f"rendered (evaluation_views, {params.background} background)",
            **{key: meta[key] for key in ("kind", "seed", "design", "split", "recipe", "object_pose_world")
               if key in meta},
            "part_names": [p.name for p in obj.parts], **truth.transform.as_metadata(),
            "seconds": {"plan": round(t_plan - t0, 2), "truth": round(t_truth - t_plan, 2),
                        "views": round(time.monotonic() - t_truth, 2)}}
    return ObjectSample(object_id=obj.name, kind=obj.kind, split=split, images=images, c2w=c2w, intrinsics=k,
                        field=field, metadata=info, part_labels=labels)


def _build_one(state: dict[str, Any], job: tuple[str, int]) -> str:
    """Build and keep one object unless it is there already; a log line."""
    from tactile_field_ros.synth.population import member_recipe

    split, index = job
    out: Path = state["out"]
    params: SyntheticDatasetParams = state["params"]
    name = member_recipe(split, index, params.population_seed).name
    dst = sample_dir(out, split, name)
    skip = dst.with_name(f"{name}.skip")
    if (dst / "manifest.json").is_file() or skip.is_file():
        return f"{split} {index} {name}: done before"
    t0 = time.monotonic()
    try:
        sample = build_object(split, index, params, out / "work")
    except ValidationError as exc:  # e.g. a capture whose presses never touch: the object cannot be used
        skip.parent.mkdir(parents=True, exist_ok=True)
        skip.write_text(str(exc))
        return f"{split} {index} {name}: skipped ({exc})"
    partial = dst.with_name(f"{name}.partial")
    write_dataset(partial, [sample], field_dtype=params.field_dtype, progress=False)
    partial.rename(dst)
    return f"{split} {index} {name}: {sample.metadata['truth_route']} route, {time.monotonic() - t0:.1f} s"


def jobs(params: SyntheticDatasetParams) -> list[tuple[str, int]]:
    """(split, index) of every object of the build, in :data:`BUILD_ORDER`."""
    return [(split, i) for split in BUILD_ORDER for i in range(params.count(split))]


def build_samples(out: str | Path, params: SyntheticDatasetParams, *, progress: bool = True) -> Iterator[str]:
    """Build every missing sample under ``out`` (resumable); yields a log line per object."""
    from tqdm import tqdm

    from tactile_field_ros.synth.parallel import ordered_map
    from tactile_field_ros_nodes.jobs.outputs import check_output_dir

    out = check_output_dir(out)
    out.mkdir(parents=True, exist_ok=True)
    (out / "build_params.json").write_text(json.dumps(asdict(params), indent=2))
    todo = jobs(params)
    state = {"out": out, "params": params}
    yield from tqdm(ordered_map(_build_one, todo, state, params.workers), total=len(todo), desc="objects",
                    unit="obj", disable=not progress)


def _load_sample(path: Path) -> ObjectSample:
    entry = read_manifest(path)["objects"][0]
    arrays = load_object(path, entry)
    return ObjectSample(entry["id"], entry["kind"], entry["split"], arrays["images"], arrays["c2w"],
                        arrays["intrinsics"], arrays["field"], entry["metadata"], arrays.get("part_labels"))


def _strangers_hint(out: Path, params: SyntheticDatasetParams) -> str:
    """Why fewer are built than are on disk: samples named by an earlier population are not its members.

    Sample names come from the population's templates, so a population that gained or reordered templates
    names other objects at the same indices; the old samples stay on disk but are never chosen.
    """
    from tactile_field_ros.synth.population import member_recipe

    members = {member_recipe(split, index, params.population_seed).name for split, index in jobs(params)
               if split == "train"}
    on_disk = [p.parent.name for p in (out / "samples" / "train").glob("*/manifest.json")]
    strangers = sum(name not in members for name in on_disk)
    if not strangers:
        return ""
    return (f" ({strangers} training samples there are not members of today's population, most likely built "
            "before its templates changed; rerunning `tactile-field synth-dataset` on it builds the missing members)")


def assemble(out: str | Path, dataset: str | Path, params: SyntheticDatasetParams,
             train_objects: int | None = None) -> Path:
    """Write ``dataset`` from the samples under ``out``; returns the manifest path.

    Every validation and test object built, and the first ``train_objects`` training objects (all built
    ones when None).
    Samples are read one at a time while the shards are written, so a thousand-object dataset never
    sits in memory whole.
    """
    from tactile_field_ros.synth.population import member_recipe

    out = Path(out)
    chosen: list[Path] = []
    skipped: list[str] = []
    counts = dict.fromkeys(SPLITS, 0)
    for split, index in jobs(params):
        if split == "train" and train_objects is not None and counts["train"] >= train_objects:
            break
        name = member_recipe(split, index, params.population_seed).name
        path = sample_dir(out, split, name)
        if (path / "manifest.json").is_file():
            chosen.append(path)
            counts[split] += 1
        elif path.with_name(f"{name}.skip").is_file():
            skipped.append(f"{name}: {path.with_name(f'{name}.skip').read_text()}")
    if train_objects is not None and counts["train"] < train_objects:
        raise ValidationError(f"train_objects: {train_objects} asked, only {counts['train']} built under {out}"
                              f"{_strangers_hint(out, params)}")
    if not chosen:
        raise ValidationError(f"{out}: no samples built yet")
    from tactile_field_ros.synth.population import describe_population

    info = {"builder": "tactile_field_ros_nodes.jobs.synthetic_dataset", "params": asdict(params), "routes": ROUTES,
            "cheap_route_mode": CHEAP_ROUTE_MODE,
            "split_counts": counts, "skipped": skipped, "population": describe_population()}
    return write_dataset(dataset, (_load_sample(p) for p in chosen), field_dtype=params.field_dtype, extra=info,
                         progress=False)


__all__ = ["BUILD_ORDER", "ROUTES", "SyntheticDatasetParams", "assemble", "build_object", "build_samples", "jobs",
           "part_label_grid", "sample_dir"]
