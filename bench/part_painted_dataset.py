# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A dataset whose training fields paint every touched part's surface at its level: targets an image can tell.

A field fused from a press campaign (eq. 5) carries a part's level only where the sensor happened to press;
the rest of the part keeps the untouched floor, and where the presses went is not in the image. Trained on
such fields, the best a network can do is a part's level times its press coverage (a blur of random
patches). This script writes a copy of a dataset in which each *training* object's field is replaced by its
*part-painted* field (``bench/press_coverage.py``'s part oracle: every surface voxel of a touched part at
that part's mean touched level, the rest of the object at the untouched floor, outside 0). Validation and
test objects keep their fused fields: they are what the model is judged against.

Part labels come from the dataset (``synth-dataset`` writes them) or, for a dataset built from synthetic
recordings (``build-dataset``: its metadata names kind, seed and design), from the synthetic object itself.
An object with neither is refused (a real capture has no parts to paint).

Usage: python bench/part_painted_dataset.py DATASET OUT
Then:  tactile-field train CONFIG (dataset: OUT) and tactile-field evaluate on a validation split.
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from press_coverage import part_oracle  # noqa: E402  (a sibling bench script, not a package)

from tactile_field_ros.fusion.grid import UnitCubeTransform  # noqa: E402
from tactile_field_ros.model.dataset import ObjectSample, load_object, read_manifest, write_dataset  # noqa: E402
from tactile_field_ros.model.losses import CONTACT_EPS  # noqa: E402
from tactile_field_ros.synth.rebuild import object_from_metadata  # noqa: E402
from tactile_field_ros.types import ValidationError  # noqa: E402
from tactile_field_ros_nodes.jobs.synthetic_dataset import part_label_grid  # noqa: E402


def labels_of(entry: dict[str, Any], arrays: dict[str, np.ndarray], field: np.ndarray) -> np.ndarray:
    """The object's part labels: stored, or computed from the synthetic object its metadata names."""
    if "part_labels" in arrays:
        return arrays["part_labels"]
    meta = entry.get("metadata", {})
    if "unit_cube_center_m" not in meta or "unit_cube_scale_per_m" not in meta:
        raise ValidationError(f"{entry['id']}: no part labels and no unit cube in its metadata to label them in")
    try:
        obj = object_from_metadata(meta)
    except ValidationError as exc:
        raise ValidationError(f"{entry['id']}: no part labels and no synthetic object to label it by ({exc})") from None
    transform = UnitCubeTransform(np.asarray(meta["unit_cube_center_m"], float), float(meta["unit_cube_scale_per_m"]))
    return part_label_grid(obj, transform, field)


def painted_samples(root: Path) -> Any:
    """Every object of the dataset, training fields part-painted, one at a time."""
    for entry in read_manifest(root)["objects"]:
        arrays = load_object(root, entry)
        field = arrays["field"].astype(np.float32)
        labels = labels_of(entry, arrays, field)
        meta = dict(entry.get("metadata", {}))
        if entry["split"] == "train":
            touched = int((field > CONTACT_EPS).sum())
            field = part_oracle(field, labels)
            meta["target"] = "part-painted (bench/part_painted_dataset.py)"
            print(f"{entry['id']}: touched voxels {touched} -> {int((field > CONTACT_EPS).sum())}", flush=True)
        yield ObjectSample(entry["id"], entry["kind"], entry["split"], arrays["images"], arrays["c2w"],
                           arrays["intrinsics"], field, meta, labels)


def main() -> None:
    """Write OUT with the training fields part-painted."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("dataset", type=Path)
    ap.add_argument("out", type=Path)
    args = ap.parse_args()
    if args.out.exists():
        raise SystemExit(f"part_painted_dataset: {args.out} exists; give a new folder")
    dtype = read_manifest(args.dataset).get("field_dtype", "float16")
    # written under a temporary name: an object that cannot be painted leaves no half dataset at OUT
    partial = args.out.with_name(args.out.name + ".partial")
    write_dataset(partial, painted_samples(args.dataset), field_dtype=dtype,
                  extra={"derived_from": str(args.dataset), "train_target": "part-painted"})
    partial.rename(args.out)
    print(f"wrote {args.out / 'manifest.json'}")


if __name__ == "__main__":
    main()
