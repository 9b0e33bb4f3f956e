# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What a checkpoint's image encoder carries of a part's level and an object's kind: a nearest-neighbour probe.

``bench/part_level_ceiling.py`` shows how far readers of what an image shows get (colour, a part's place in
the silhouette, the kind); ``bench/part_levels.py`` shows how far the network's field gets. This probe sits
between the two: it reads the network's own encoder features and asks whether the information is there.

* Per touched part: the ViT patch tokens, bilinearly upsampled to the image as ``pixel_features`` does, are
  averaged over the part's pixels in the source views; the level is read as the mean level of the nearest
  training parts (standardized features), told the kind or not, and scored by Spearman on held-out parts.
* Per object: the kind is read from the CLS token by the nearest training objects' majority; accuracy on
  held-out objects.

If the probe ranks held-out parts well where the field does not, the decoder or the training is what loses
it; if the probe fails too, the encoder never had it. Nothing is trained but the neighbours' table.

Usage: python bench/encoder_probe.py CHECKPOINT DATASET [DATASET ...] [--views 0 7] [--neighbours 5]
"""

from __future__ import annotations

import argparse
import sys
from collections import Counter
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F

sys.path.insert(0, str(Path(__file__).resolve().parent))
from part_level_ceiling import (  # noqa: E402  (a sibling bench script, not a package)
    HELD_OUT,
    NeighbourTable,
    part_maps,
    population_object,
    population_seed,
    rho,
)

from tactile_field_ros.evaluation.part_levels import touched_part_levels  # noqa: E402
from tactile_field_ros.model.checkpoint import checkpoint_stem, load_checkpoint  # noqa: E402
from tactile_field_ros.model.dataset import load_object, read_manifest  # noqa: E402
from tactile_field_ros.model.losses import CONTACT_EPS  # noqa: E402
from tactile_field_ros.synth.objects import KINDS  # noqa: E402


@dataclass(frozen=True)
class ProbedPart:
    """One touched part: its true level and the encoder's mean patch feature over its pixels (None: unseen)."""

    split: str
    object_id: str
    kind: str
    level: float
    feature: np.ndarray | None


@dataclass(frozen=True)
class ProbedObject:
    """One object: its kind and the encoder's CLS token, averaged over the source views."""

    split: str
    kind: str
    cls: np.ndarray


@torch.no_grad()
def pixel_tokens(model: torch.nn.Module, images: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CLS (V, E) and per-pixel patch features (V, E, H, W) of uint8 images (V, 3, H, W)."""
    x = torch.from_numpy(images).float() / 255.0
    tokens = model.encode_image(x)
    n, g2, e = tokens.shape[0], tokens.shape[1] - 1, tokens.shape[2]
    g = round(g2 ** 0.5)
    grid = tokens[:, 1:].transpose(1, 2).reshape(n, e, g, g)
    maps = F.interpolate(grid, size=images.shape[-2:], mode="bilinear", align_corners=False)
    return tokens[:, 0].numpy(), maps.numpy()


def probe_dataset(model: torch.nn.Module, root: Path, views: list[int]) -> tuple[list[ProbedPart],
                                                                                 list[ProbedObject]]:
    """Every touched part and every object of a population dataset, with the encoder's features."""
    seed = population_seed(root)
    parts, objects = [], []
    for entry in read_manifest(root)["objects"]:
        obj = population_object(entry)
        if obj is None:
            continue
        arrays = load_object(root, entry)
        maps = part_maps(obj, entry, arrays, views, seed)
        cls, feats = pixel_tokens(model, arrays["images"][views])
        objects.append(ProbedObject(entry["split"], obj.kind, cls.mean(axis=0)))
        field = arrays["field"].astype(np.float32)
        for p in touched_part_levels(field, field, arrays["part_labels"], CONTACT_EPS):
            under = [f[:, m == p.part] for f, m in zip(feats, maps) if (m == p.part).any()]
            feature = np.concatenate(under, axis=1).mean(axis=1) if under else None
            parts.append(ProbedPart(entry["split"], entry["id"], obj.kind, p.true_level, feature))
    return parts, objects


def nearest_levels(train: list[ProbedPart], held: list[ProbedPart], neighbours: int, same_kind: bool) -> np.ndarray:
    """Each held-out part's level read as its nearest seen training parts' mean.

    A part no view shows gets its kind's training mean (``same_kind``) or the training mean, as
    ``part_level_ceiling.py``'s readers do.
    """
    seen = [t for t in train if t.feature is not None]
    table = NeighbourTable(np.stack([t.feature for t in seen]), np.array([t.level for t in seen]),
                           [t.kind for t in seen], neighbours)
    overall = float(np.mean([t.level for t in train]))
    kind_mean = {k: float(np.mean([t.level for t in train if t.kind == k])) for k in {t.kind for t in train}}
    out = []
    for r in held:
        level = table.level(r.feature, r.kind if same_kind else None) if r.feature is not None else None
        out.append(level if level is not None else kind_mean.get(r.kind, overall) if same_kind else overall)
    return np.array(out)


def kind_accuracy(train: list[ProbedObject], held: list[ProbedObject], neighbours: int) -> float:
    """Share of held-out objects whose kind is the majority of their nearest training objects' (CLS)."""
    feats = np.stack([t.cls for t in train])
    mu, sd = feats.mean(axis=0), feats.std(axis=0) + 1e-6
    z = (feats - mu) / sd
    hits = 0
    for r in held:
        d = np.linalg.norm(z - (r.cls - mu) / sd, axis=1)
        votes = Counter(train[i].kind for i in np.argsort(d)[:neighbours])
        hits += votes.most_common(1)[0][0] == r.kind
    return hits / len(held)


def main() -> None:
    """Probe the checkpoint's encoder on the datasets' training parts and score the held-out ones."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint", help="checkpoint stem or .safetensors")
    ap.add_argument("datasets", type=Path, nargs="+", help="synth-dataset outputs (their dataset/ folders)")
    ap.add_argument("--views", type=int, nargs="+", default=[0, 7], help="source views (bench/part_levels.py's)")
    ap.add_argument("--neighbours", type=int, default=5, help="training parts or objects a reading averages")
    args = ap.parse_args()
    if args.neighbours < 1:
        raise SystemExit(f"encoder_probe: --neighbours must be >= 1, got {args.neighbours}")
    model, _ = load_checkpoint(checkpoint_stem(args.checkpoint))
    model.eval()
    parts, objects = [], []
    for root in args.datasets:
        p, o = probe_dataset(model, root, args.views)
        parts += p
        objects += o
    train = [r for r in parts if r.split == "train"]
    train_objects = [o for o in objects if o.split == "train"]
    if not train or not any(t.feature is not None for t in train):
        raise SystemExit("encoder_probe: no seen training parts in the datasets given")
    print(f"{args.checkpoint}: {len(train)} training parts from {len(train_objects)} objects")
    print(f"{'split':<11} {'parts':>5} {'Spearman, any kind':>19} {'told the kind':>14}   by kind (any kind)"
          f"      {'objects':>7} {'kind accuracy':>14}")
    for split in HELD_OUT:
        held = [r for r in parts if r.split == split]
        held_objects = [o for o in objects if o.split == split]
        if not held:
            continue
        true = np.array([r.level for r in held])
        free = nearest_levels(train, held, args.neighbours, same_kind=False)
        told = nearest_levels(train, held, args.neighbours, same_kind=True)
        by_kind = " ".join(f"{k} {rho(true[m], free[m]):5.2f}" for k in KINDS
                           for m in [np.array([r.kind == k for r in held])])
        print(f"{split:<11} {len(held):>5} {rho(true, free):19.2f} {rho(true, told):14.2f}   {by_kind}"
              f" {len(held_objects):>7} {kind_accuracy(train_objects, held_objects, args.neighbours):14.2f}")


if __name__ == "__main__":
    main()
