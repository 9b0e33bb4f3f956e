# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Does a checkpoint tell touched voxels from untouched ones, and read their level? One line per object.

For every object of a dataset (training and held-out), predicts the field from ``--views`` input views (the
mean over views, as evaluation averages its metrics over them) and prints the ground truth's mean level on its
touched voxels (S > the wMSE's contact threshold) beside the prediction's mean there, on the untouched surface
(object voxels within 2 voxels of its boundary, not touched), inside the object and outside it. A network that
localizes the press patches predicts more on the touched voxels than on the untouched surface; one that reads
stiffness tracks the ground-truth level across objects (the correlation is printed per split).
Usage: python bench/contact_levels.py CHECKPOINT [--dataset data/dataset] [--views 0 40] [--split all]
"""

from __future__ import annotations

import argparse

import numpy as np
import torch
from scipy.ndimage import binary_erosion

from tactile_field_ros.model.checkpoint import load_checkpoint
from tactile_field_ros.model.dataset import load_object, read_manifest
from tactile_field_ros.model.losses import CONTACT_EPS
from tactile_field_ros.model.predict import SourceCamera, predict_field


def mean_field(model: torch.nn.Module, arrays: dict[str, np.ndarray], views: list[int], shape: tuple[int, ...]
               ) -> np.ndarray:
    """The mean of the fields predicted from each of ``views`` (object frame, network-grid resampling)."""
    fields = []
    for v in views:
        h, w = arrays["images"][v].shape[1:]
        cam = SourceCamera(arrays["c2w"][v].astype(np.float64), arrays["intrinsics"][v].astype(np.float64), w, h)
        fields.append(predict_field(model, arrays["images"][v], cam, shape, exact=False))
    return np.mean(fields, axis=0)


def main() -> None:
    """Print the table."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint")
    ap.add_argument("--dataset", default="data/dataset")
    ap.add_argument("--views", type=int, nargs="+", default=[0, 40])
    ap.add_argument("--split", choices=["all", "train", "test"], default="all")
    args = ap.parse_args()
    model, _ = load_checkpoint(args.checkpoint)
    manifest = read_manifest(args.dataset)
    print(f"{'object':24s} {'split':5s} | gt touched | pred: touched  untouched surface  inside  outside")
    rows: dict[str, list[tuple[float, ...]]] = {"train": [], "test": []}
    for entry in manifest["objects"]:
        if args.split != "all" and entry["split"] != args.split:
            continue
        arrays = load_object(args.dataset, entry)
        gt = arrays["field"].astype(np.float32)
        pred = mean_field(model, arrays, args.views, gt.shape)
        obj, touched = gt > 0, gt > CONTACT_EPS
        inside = binary_erosion(obj, iterations=2)
        surface = obj & ~inside & ~touched
        row = tuple(float(pred[m].mean()) if m.any() else float("nan") for m in (touched, surface, inside & ~touched,
                                                                                   ~obj))
        rows[entry["split"]].append((float(gt[touched].mean()), *row))
        print(f"{entry['id']:24s} {entry['split']:5s} | {gt[touched].mean():10.2f} | {row[0]:13.2f} {row[1]:17.2f} "
              f"{row[2]:7.2f} {row[3]:8.3f}")
    for split, r in rows.items():
        if len(r) > 1:
            a = np.asarray(r)
            gap = np.nanmean(a[:, 1] - a[:, 2])
            print(f"{split}: {len(r)} objects; pred on touched - on untouched surface {gap:+.3f}; "
                  f"corr(gt level, pred on touched) {np.corrcoef(a[:, 0], a[:, 1])[0, 1]:.2f}; "
                  f"mean gt level {a[:, 0].mean():.2f}, pred {a[:, 1].mean():.2f}")


if __name__ == "__main__":
    main()
