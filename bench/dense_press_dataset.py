# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The shipped dataset's objects with a denser press campaign, built one object at a time to fit the disk.

``scripts/train_tiny.sh`` records 2000 GelSight frames per object (19 GB for 40 objects); the paper's campaigns
are 7000-10000 frames, and 7000 frames make 1.65 GB a recording (66 GB for 40). This script records the same
objects (same designs, seeds, camera views and rendered input views: only the press campaign differs) with
``--frames`` frames each, fuses each recording into its sample at once and deletes the recording, so at most
``--workers`` recordings exist at a time. Fused samples are kept under OUT/samples, one single-object dataset
each (a rerun resumes), and ``assemble_dataset`` writes OUT/dataset as ``build-dataset`` would.
``--like MANIFEST`` keeps exactly the objects of an existing dataset (the split is a function of the object
set, so the held-out objects then match and a baseline trained on that dataset's training images stays a
fair reference).

Usage: python bench/dense_press_dataset.py --out DIR --calibration CAL [--frames 7000] [--workers 2]
       [--like data/dataset/manifest.json] [--objects N --test-objects K]
Then:  tactile-field train CONFIG (dataset: DIR/dataset) and tactile-field evaluate CKPT DIR/dataset ...
"""

from __future__ import annotations

import argparse
import multiprocessing
import time
from pathlib import Path

from tactile_field_ros.model.dataset import ObjectSample, load_object, read_manifest, write_dataset
from tactile_field_ros.synth.capture import CaptureConfig, capture_events, plan_capture
from tactile_field_ros.synth.objects import SynthObject, make_objects
from tactile_field_ros.types import ValidationError
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.jobs.dataset_builder import BuildParams, assemble_dataset, recording_sample


def shipped_objects(count: int = 40) -> list[tuple[int, SynthObject]]:
    """(capture seed, object) in scripts/train_tiny.sh's order: two halves of ``--kind all`` + light-mug-41."""
    half = count // 2
    items = [(i, o) for i, o in enumerate(make_objects(half, "all", 0))]
    items += [(half + i, o) for i, o in enumerate(make_objects(count - half, "all", half))]
    return items + [(41, make_objects(1, "light", 41)[0])]


def _sample_dir(out: Path, name: str) -> Path:
    return out / "samples" / name


def save_sample(path: Path, sample: ObjectSample, field_dtype: str) -> None:
    """One fused object as a one-object dataset (the project's shard format: safetensors + manifest)."""
    write_dataset(path, [sample], field_dtype=field_dtype, progress=False)


def load_sample(path: Path) -> ObjectSample:
    """The inverse of :func:`save_sample`."""
    entry = read_manifest(path)["objects"][0]
    arrays = load_object(path, entry)
    return ObjectSample(object_id=entry["id"], kind=entry["kind"], split="train", images=arrays["images"],
                        c2w=arrays["c2w"], intrinsics=arrays["intrinsics"], field=arrays["field"],
                        metadata=entry["metadata"])


def _one_object(job: tuple[Path, int, int, SynthObject, BuildParams]) -> str:
    """Record, fuse, delete; returns a log line. A capture without fusable contact leaves a .skip file."""
    out, frames, seed, obj, params = job
    dst = _sample_dir(out, obj.name)
    skip = dst.with_name(f"{obj.name}.skip")
    if (dst / "manifest.json").exists() or skip.exists():
        return f"{obj.name}: done before"
    t0 = time.monotonic()
    plan = plan_capture(obj, CaptureConfig(seed=seed, views=40, gelsight_frames=frames, image_width=128,
                                           image_height=96))
    rec = out / "recordings" / f"{obj.name}.mcap"
    record_stream(capture_events(plan), rec, plan.metadata(), overwrite=True)
    t1 = time.monotonic()
    try:
        save_sample(dst, recording_sample(rec, "train", params), params.field_dtype)
        status = "fused"
    except ValidationError as exc:
        skip.write_text(str(exc))
        status = f"skipped ({exc})"
    rec.unlink()
    return f"{obj.name}: recorded {t1 - t0:.0f} s, {status} {time.monotonic() - t1:.0f} s"


def main() -> None:
    """Build OUT/dataset; prints a line per object."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", type=Path, required=True)
    ap.add_argument("--calibration", type=Path, required=True, help="GelSight calibration (calibrate-gelsight)")
    ap.add_argument("--frames", type=int, default=7000, help="GelSight frames per object (default 7000)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--like", type=Path, help="keep exactly this dataset manifest's objects")
    ap.add_argument("--objects", type=int, help="only the first N objects (a smoke run)")
    ap.add_argument("--test-objects", type=int, default=8, help="held-out objects (default 8, the paper's)")
    args = ap.parse_args()
    if args.frames < 1 or args.workers < 1 or (args.objects is not None and args.objects < 1):
        raise SystemExit("--frames, --workers and --objects must be positive")
    objects = shipped_objects()[:args.objects]
    params = BuildParams(calibration=str(args.calibration), views=120, test_objects=args.test_objects)
    (args.out / "samples").mkdir(parents=True, exist_ok=True)
    (args.out / "recordings").mkdir(exist_ok=True)
    jobs = [(args.out, args.frames, seed, obj, params) for seed, obj in objects]
    with multiprocessing.get_context("spawn").Pool(args.workers) as pool:
        for line in pool.imap_unordered(_one_object, jobs):
            print(line, flush=True)
    keep = None if args.like is None else {o["id"] for o in read_manifest(args.like.parent)["objects"]}
    samples, skipped = [], []
    for _, obj in sorted(objects, key=lambda item: f"{item[1].name}.mcap"):  # build-dataset's glob order
        path = _sample_dir(args.out, obj.name)
        if keep is not None and obj.name not in keep:
            skipped.append(f"{obj.name}: not in {args.like}")
        elif (path / "manifest.json").exists():
            samples.append(load_sample(path))
        else:
            skipped.append(f"{obj.name}: {path.with_name(f'{obj.name}.skip').read_text()}")
    extra = {"gelsight_frames": args.frames, "builder_script": "bench/dense_press_dataset.py"}
    manifest = assemble_dataset(samples, args.out / "dataset", params, skipped=skipped, extra=extra)
    print(f"wrote {manifest}: {len(samples)} objects; left out: {skipped}")


if __name__ == "__main__":
    main()
