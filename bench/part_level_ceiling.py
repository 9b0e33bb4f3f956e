# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""How well a reader of what an image shows could rank held-out parts by level: the part-level ceiling.

The part-level target (Spearman between predicted and true mean level per touched part, on held-out
objects) asks an image to tell a part's level. In the synthetic population a part's level depends on
what an image shows (the object's kind, each part's material and its shape) and on what it does not:
each material's stiffness is redrawn log-uniformly within a factor of ``STIFFNESS_JITTER`` of its class
(test objects partly inside a reserved band), a free-standing object's mass and friction (its force cap)
are redrawn, the colours are jittered, and the press campaign decides which voxels carry a level at all.

This bench fits *oracle readers* on the training objects' true part levels and scores their Spearman on
the validation and test parts, as ``bench/part_levels.py`` scores a network:

* ``kind``: the kind's mean level (reads only plant / light / heavy);
* ``material``: the mean level of the part's (kind, material name). The name is the material of a hand-made
  design (ceramic, leaf, soil) and the part's role in a composed template (lid, cap, leg), whose stiffness
  class is itself drawn from a set; so this reader knows kind, material and role, and nothing hidden;
* ``material+stiffness``: the nearest training parts of the same kind in (log stiffness, log force cap):
  also knows the hidden draws; what is then left is geometry and press coverage;
* ``appearance``: the nearest training parts of the same kind in what the source views show of the part:
  the mean and spread of its pixels' colour in the dataset's own images (``--views``, as
  ``bench/part_levels.py`` averages a network's views), so colour jitter and shading are in it. A part no
  view shows gets its kind's mean. ``appearance, any kind`` is not told the kind: the colours alone decide,
  as they must for a network. ``appearance+place`` also compares where the part sits in the object's
  silhouette (its share of it and its height in it: a cap is small and on top), a crude stand-in for the
  role that a shape shows; ``appearance+place, any`` again without the kind. These are what such readers
  reach from this many training parts; ``--train-objects`` draws the curve over fewer of them.
  ``appearance+place, read`` (with ``--read-kinds``) pools by the kind an image classifier read from the
  object's views (``bench/kind_from_image.py``) instead of the true one: a reader of the pixels alone.

No reader sees press locations, so none is a strict bound on a network, which can also read a part's
shape; ``material`` is the ceiling of a network that identifies materials and kinds without error and
reads nothing else. Nothing is trained; the ground truth is the dataset's fused fields and part labels.

The part a pixel shows comes from rendering the object again from the dataset's cameras
(``object_views``' own renders, checked pixel for pixel against the stored images).

Usage: python bench/part_level_ceiling.py DATASET [DATASET ...] [--neighbours 5] [--views 0 7]
       [--train-objects 10 20 40 --draws 5 --plot curve.png]
"""

from __future__ import annotations

import argparse
import json
import sys
from collections import defaultdict
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from learnability_scale import GOAL_HELD_OUT_SPEARMAN  # noqa: E402  (a sibling bench script, not a package)

from tactile_field_ros.evaluation.part_levels import PartLevel, level_rank_correlation, touched_part_levels  # noqa: E402
from tactile_field_ros.geometry import Pose  # noqa: E402
from tactile_field_ros.model.dataset import load_object, read_manifest  # noqa: E402
from tactile_field_ros.model.losses import CONTACT_EPS  # noqa: E402
from tactile_field_ros.synth.camera_sweep import evaluation_views  # noqa: E402
from tactile_field_ros.synth.objects import SynthObject  # noqa: E402
from tactile_field_ros.synth.rebuild import object_from_metadata  # noqa: E402
from tactile_field_ros.synth.render import d435_intrinsics, render_view  # noqa: E402

HELD_OUT = ("validation", "test")
#: Fewest pixels of a part, over the views read, for its colour statistics to count as seen.
MIN_PART_PIXELS = 4


@dataclass(frozen=True)
class PartRow:
    """One touched part: what an image could show of it, what it could not, and its true level."""

    split: str
    object_id: str
    kind: str
    material: str
    log_stiffness: float
    log_force_cap: float  # mounted plants: the press force is never capped (a large constant)
    level: float
    appearance: tuple[float, ...] | None  # colour mean and spread (RGB, 0-1) over its pixels; None: not seen
    place: tuple[float, float] | None  # log share of the silhouette, height in it (part_pixels); None: not seen


def population_object(entry: dict) -> SynthObject | None:
    """The population object a dataset entry was built from; None for a captured or hand-made object."""
    meta = entry.get("metadata", {})
    if not entry.get("part_labels") or "recipe" not in meta:
        return None
    return object_from_metadata(meta)


def population_seed(root: Path) -> int:
    """The population seed a synth-dataset was built with (its views' noise is seeded by it)."""
    seed = read_manifest(root).get("extra", {}).get("params", {}).get("population_seed")
    if seed is None:
        raise SystemExit(f"part_level_ceiling: {root} does not say its population seed (not a synth-dataset)")
    return int(seed)


def part_maps(obj: SynthObject, entry: dict, arrays: dict, views: list[int], seed: int) -> list[np.ndarray]:
    """The part index under every pixel (H, W) of each of ``views`` of the dataset's images; -1 off the object.

    The object is rendered again from the dataset's cameras with ``object_views``' seeds, and the render must
    equal the stored image, or the labels would be of another picture (a dataset built by other code, or a
    changed renderer).
    """
    if any(not 0 <= v < arrays["images"].shape[0] for v in views):
        raise SystemExit(f"part_level_ceiling: --views {views}: {entry['id']} has {arrays['images'].shape[0]} views")
    pose_w = entry["metadata"]["object_pose_world"]
    home = Pose(np.asarray(pose_w["position"]), np.asarray(pose_w["orientation_xyzw"]))
    size = int(arrays["images"].shape[-1])
    intr = d435_intrinsics(size, size)
    cams = evaluation_views(obj, home, intr, int(arrays["images"].shape[0]))
    maps = []
    for v in views:
        res = render_view(obj, intr, cams[v], home, rng=np.random.default_rng([seed, int(obj.seed), v]))
        on = res.silhouette.astype(bool)
        if not np.array_equal(res.rgb[on], arrays["images"][v].transpose(1, 2, 0)[on]):
            raise SystemExit(f"part_level_ceiling: {entry['id']} view {v}: the render differs from the stored "
                             "image, so its part labels would not be this image's")
        maps.append(np.where(on, res.part, -1))
    return maps


def part_pixels(arrays: dict, views: list[int], maps: list[np.ndarray]
                ) -> tuple[dict[int, np.ndarray], dict[int, tuple[float, float]]]:
    """The dataset-image pixels (P, 3), 0-1, that each part shows in ``views``, and its place in them.

    The place is where the part sits in the object's silhouette, averaged over the views that show it: the
    log of its share of the silhouette's pixels, and its centroid's height in the silhouette's bounding box
    (0 top, 1 bottom): a cap is small and on top, a base large and low. Both dicts are keyed by part index.
    """
    pixels: dict[int, list[np.ndarray]] = defaultdict(list)
    places: dict[int, list[tuple[float, float]]] = defaultdict(list)
    for v, part in zip(views, maps):
        stored = arrays["images"][v].transpose(1, 2, 0)
        on = part >= 0
        if not on.any():
            continue
        rows = np.flatnonzero(on.any(axis=1))
        top, height = rows[0], max(rows[-1] - rows[0], 1)
        for index in np.unique(part[on]):
            mine = part == index
            pixels[int(index)].append(stored[mine].astype(np.float64) / 255.0)
            places[int(index)].append((float(np.log(mine.sum() / on.sum())),
                                       float((np.nonzero(mine)[0].mean() - top) / height)))
    return ({k: np.concatenate(v) for k, v in pixels.items()},
            {k: tuple(float(x) for x in np.mean(v, axis=0)) for k, v in places.items()})


def colour_statistics(pixels: np.ndarray | None) -> tuple[float, ...] | None:
    """Mean and standard deviation of a part's pixel colours (6 values); None with too few pixels."""
    if pixels is None or len(pixels) < MIN_PART_PIXELS:
        return None
    return tuple(float(x) for x in np.concatenate([pixels.mean(axis=0), pixels.std(axis=0)]))


def part_rows(root: Path, views: list[int]) -> list[PartRow]:
    """Every touched part of every object of a population dataset (its metadata names the recipe)."""
    rows = []
    seed = population_seed(root)
    for entry in read_manifest(root)["objects"]:
        obj = population_object(entry)
        if obj is None:
            continue  # a captured or hand-made object: no population recipe to rebuild its materials from
        arrays = load_object(root, entry)
        pixels, places = part_pixels(arrays, views, part_maps(obj, entry, arrays, views, seed))
        field = arrays["field"].astype(np.float32)
        cap = 1e3 if obj.mounted else float(obj.force_cap_n)
        for p in touched_part_levels(field, field, arrays["part_labels"], CONTACT_EPS):
            part = obj.parts[p.part]
            colour = colour_statistics(pixels.get(p.part))
            rows.append(PartRow(entry["split"], entry["id"], obj.kind, part.material.name,
                                float(np.log(part.material.stiffness)), float(np.log(cap)), p.true_level,
                                colour, places.get(p.part) if colour is not None else None))
    return rows


def kind_reader(train: list[PartRow]) -> dict[str, float]:
    """Mean training level per kind."""
    by: dict[str, list[float]] = defaultdict(list)
    for r in train:
        by[r.kind].append(r.level)
    return {k: float(np.mean(v)) for k, v in by.items()}


def predict_material(train: list[PartRow], rows: list[PartRow]) -> np.ndarray:
    """Mean training level of the part's (kind, material); the kind's mean for a material never trained on."""
    by: dict[tuple[str, str], list[float]] = defaultdict(list)
    for r in train:
        by[(r.kind, r.material)].append(r.level)
    kinds = kind_reader(train)
    return np.array([np.mean(by[(r.kind, r.material)]) if (r.kind, r.material) in by else kinds[r.kind]
                     for r in rows])


def predict_hidden(train: list[PartRow], rows: list[PartRow], neighbours: int) -> np.ndarray:
    """Mean level of the ``neighbours`` nearest training parts of the same kind in (log stiffness, log cap)."""
    out = []
    for r in rows:
        pool = [t for t in train if t.kind == r.kind]
        d = np.array([np.hypot(t.log_stiffness - r.log_stiffness, t.log_force_cap - r.log_force_cap) for t in pool])
        nearest = np.argsort(d)[:neighbours]
        out.append(float(np.mean([pool[i].level for i in nearest])))
    return np.array(out)


class NeighbourTable:
    """Training parts' features and levels: a held-out part's level as the mean of its nearest ones.

    Each feature is scaled by its spread over the training parts, so colours, shares and token channels
    count alike. ``kind`` restricts the neighbours to parts of that kind (a reader told the kind).
    """

    def __init__(self, features: np.ndarray, levels: np.ndarray, kinds: list[str], neighbours: int) -> None:
        self.scale = features.std(axis=0) + 1e-6
        self.z = features / self.scale
        self.levels, self.kinds, self.neighbours = levels, np.asarray(kinds), neighbours

    def level(self, feature: np.ndarray, kind: str | None) -> float | None:
        """Mean level of the nearest training parts (of ``kind`` when given); None when there are none."""
        pool = np.flatnonzero(self.kinds == kind) if kind is not None else np.arange(len(self.levels))
        if len(pool) == 0:
            return None
        d = np.linalg.norm(self.z[pool] - feature / self.scale, axis=1)
        return float(self.levels[pool[np.argsort(d)[:self.neighbours]]].mean())


def predict_appearance(train: list[PartRow], rows: list[PartRow], neighbours: int, same_kind: bool,
                       with_place: bool = False, kind_read: dict[str, str] | None = None) -> np.ndarray:
    """Mean level of the ``neighbours`` nearest seen training parts by colour statistics.

    ``same_kind``: only parts of the part's own kind are neighbours (the reader is told the kind, as the
    other readers are); otherwise the colours alone decide, as they must for a network. ``with_place`` also
    compares where the parts sit in their silhouettes (size and height), a stand-in for the role a shape
    shows. ``kind_read`` (object id -> kind) replaces a held-out part's true kind by the kind a classifier
    read from its object's views. A part no view shows gets its kind's mean (``same_kind``) or the training
    mean.
    """
    def features(r: PartRow) -> np.ndarray:
        return np.asarray(r.appearance + (r.place if with_place else ()))  # type: ignore[operator]

    seen = [t for t in train if t.appearance is not None]
    table = NeighbourTable(np.array([features(t) for t in seen]), np.array([t.level for t in seen]),
                           [t.kind for t in seen], neighbours)
    kinds = kind_reader(train)
    overall = float(np.mean([t.level for t in train]))
    out = []
    for r in rows:
        kind = kind_read[r.object_id] if kind_read is not None else r.kind
        level = table.level(features(r), kind if same_kind else None) if r.appearance is not None else None
        out.append(level if level is not None else kinds[kind] if same_kind else overall)
    return np.array(out)


def rho(true: np.ndarray, pred: np.ndarray) -> float:
    """Spearman's rho as ``bench/part_levels.py`` scores a network (NaN with fewer than 3 parts or no spread)."""
    return level_rank_correlation([PartLevel(i, float(t), float(p), 0) for i, (t, p) in enumerate(zip(true, pred))])


def reader_predictions(train: list[PartRow], held: list[PartRow], neighbours: int,
                       kind_read: dict[str, str] | None = None) -> dict[str, np.ndarray]:
    """Each reader's predicted level of every held-out part, fitted on ``train``.

    With ``kind_read`` (object id -> kind read from the images) also ``appearance+place, read``.
    """
    kinds = kind_reader(train)
    read = ({"appearance+place, read": predict_appearance(train, held, neighbours, same_kind=True, with_place=True,
                                                          kind_read=kind_read)} if kind_read is not None else {})
    return {"kind": np.array([kinds[r.kind] for r in held]), "material": predict_material(train, held),
            "material+stiffness": predict_hidden(train, held, neighbours),
            "appearance": predict_appearance(train, held, neighbours, same_kind=True),
            "appearance, any kind": predict_appearance(train, held, neighbours, same_kind=False),
            "appearance+place": predict_appearance(train, held, neighbours, same_kind=True, with_place=True),
            "appearance+place, any": predict_appearance(train, held, neighbours, same_kind=False, with_place=True),
            **read}


def held_out_splits(rows: list[PartRow]) -> Iterator[tuple[str, list[PartRow], np.ndarray]]:
    """(split, its parts, their true levels) for each held-out split that has parts."""
    for split in HELD_OUT:
        held = [r for r in rows if r.split == split]
        if held:
            yield split, held, np.array([r.level for r in held])


def print_scores(train: list[PartRow], rows: list[PartRow], neighbours: int,
                 kind_read: dict[str, str] | None = None) -> None:
    """Every reader's Spearman on each held-out split, overall and by kind."""
    kinds = kind_reader(train)
    print(f"{len(train)} training parts from {len({r.object_id for r in train})} objects, "
          f"{sum(r.appearance is not None for r in train)} of them seen")
    print(f"{'split':<11} {'parts':>5}  {'reader':<22} {'all':>6}  " + "  ".join(f"{k:>6}" for k in sorted(kinds)))
    for split, held, true in held_out_splits(rows):
        for name, pred in reader_predictions(train, held, neighbours, kind_read).items():
            by_kind = []
            for k in sorted(kinds):
                m = np.array([r.kind == k for r in held])
                by_kind.append(f"{rho(true[m], pred[m]):6.2f}")
            print(f"{split:<11} {len(held):>5}  {name:<22} {rho(true, pred):6.2f}  " + "  ".join(by_kind))
    seen = sum(r.appearance is not None for r in rows if r.split in HELD_OUT)
    print(f"held-out parts seen in the views: {seen} of {sum(r.split in HELD_OUT for r in rows)}")


def learning_curve(train: list[PartRow], rows: list[PartRow], sizes: list[int], draws: int, neighbours: int,
                   seed: int) -> dict[tuple[int, str, str], list[float]]:
    """Spearman of every reader over ``draws`` random subsets of ``n`` training objects, for each ``n``.

    A subset must hold every kind the held-out parts have (the readers fall back on the kind's mean); one
    that does not is drawn again, up to a bound, so a size too small for that yields fewer draws.
    Keys are (n, split, reader).
    """
    rng = np.random.default_rng(seed)
    objects = list(dict.fromkeys(r.object_id for r in train))
    need = {r.kind for r in rows}
    out: dict[tuple[int, str, str], list[float]] = defaultdict(list)
    for n in sizes:
        for _ in range(draws):
            for _attempt in range(100):
                chosen = set(rng.choice(objects, size=n, replace=False)) if n < len(objects) else set(objects)
                subset = [r for r in train if r.object_id in chosen]
                if need <= {r.kind for r in subset}:
                    break
            else:
                continue
            for split, held, true in held_out_splits(rows):
                for name, pred in reader_predictions(subset, held, neighbours).items():
                    out[(n, split, name)].append(rho(true, pred))
            if n >= len(objects):
                break  # every object: one draw is all there is
    return out


def print_curve(curve: dict[tuple[int, str, str], list[float]]) -> None:
    """The curve as rows: size, split, reader, mean Spearman over the draws and their range."""
    print(f"{'objects':>7} {'split':<11} {'reader':<22} {'draws':>5} {'mean':>6} {'min':>6} {'max':>6}")
    readers = list(dict.fromkeys(name for _, _, name in curve))

    def order(key: tuple[int, str, str]) -> tuple[int, int, int]:
        return key[0], HELD_OUT.index(key[1]), readers.index(key[2])

    for (n, split, name), values in sorted(curve.items(), key=lambda kv: order(kv[0])):
        v = np.array(values)
        print(f"{n:>7} {split:<11} {name:<22} {len(v):>5} {np.nanmean(v):6.2f} {np.nanmin(v):6.2f} "
              f"{np.nanmax(v):6.2f}")


def plot_curve(curve: dict[tuple[int, str, str], list[float]], path: Path) -> None:
    """Spearman against training objects, one panel per held-out split, the draws' range shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    splits = sorted({s for _, s, _ in curve}, key=HELD_OUT.index)
    readers = list(dict.fromkeys(name for _, _, name in curve))
    fig, axes = plt.subplots(1, len(splits), figsize=(5.5 * len(splits), 4), squeeze=False, sharey=True)
    for ax, split in zip(axes[0], splits):
        for name in readers:
            sizes = sorted(n for n, s, r in curve if s == split and r == name)
            v = [np.array(curve[(n, split, name)]) for n in sizes]
            line, = ax.plot(sizes, [np.nanmean(x) for x in v], marker="o", label=name)
            ax.fill_between(sizes, [np.nanmin(x) for x in v], [np.nanmax(x) for x in v], color=line.get_color(),
                            alpha=0.15)
        ax.axhline(GOAL_HELD_OUT_SPEARMAN, color="k", linestyle="--", linewidth=1,
                   label=f"target {GOAL_HELD_OUT_SPEARMAN}")
        ax.set_xscale("log")
        ax.minorticks_off()
        ax.set_xticks(sorted({n for n, _, _ in curve}), labels=[str(n) for n in sorted({n for n, _, _ in curve})])
        ax.set_xlabel("training objects")
        ax.set_title(f"{split} parts")
        ax.grid(alpha=0.3)
    axes[0][0].set_ylabel("Spearman, part level")
    axes[0][-1].legend(fontsize=8, loc="lower right")
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


def main() -> None:
    """Fit the readers on the training parts and print their held-out Spearman, overall and by kind."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("datasets", type=Path, nargs="+", help="synth-dataset outputs (their dataset/ folders)")
    ap.add_argument("--neighbours", type=int, default=5, help="training parts averaged by the nearest-part readers")
    ap.add_argument("--views", type=int, nargs="+", default=[0, 7],
                    help="source views the appearance reader looks at (bench/part_levels.py's default)")
    ap.add_argument("--train-objects", type=int, nargs="*", default=[],
                    help="also fit on random subsets of N training objects, for each N (a curve over data)")
    ap.add_argument("--draws", type=int, default=5, help="random subsets per size of --train-objects")
    ap.add_argument("--seed", type=int, default=0, help="seed of the subsets' draws")
    ap.add_argument("--plot", type=Path, default=None, help="write the curve as a PNG here")
    ap.add_argument("--read-kinds", type=Path, default=None,
                    help="held-out objects' kinds as an image classifier read them (bench/kind_from_image.py "
                         "--kinds-out): adds the reader 'appearance+place, read' to the full table")
    args = ap.parse_args()
    if args.neighbours < 1:
        raise SystemExit(f"part_level_ceiling: --neighbours must be >= 1, got {args.neighbours}")
    if any(n < 1 for n in args.train_objects) or args.draws < 1:
        raise SystemExit(f"part_level_ceiling: --train-objects and --draws must be >= 1, got "
                         f"{args.train_objects} and {args.draws}")
    rows = [r for d in args.datasets for r in part_rows(d, args.views)]
    train = [r for r in rows if r.split == "train"]
    if not train:
        raise SystemExit("part_level_ceiling: no training objects with part labels in the datasets given")
    untrained = sorted({r.kind for r in rows} - set(kind_reader(train)))
    if untrained:
        raise SystemExit(f"part_level_ceiling: no training parts of kind {', '.join(untrained)} to read them by")
    kind_read = None
    if args.read_kinds is not None:
        try:
            kind_read = json.loads(args.read_kinds.read_text())["kinds"]
        except (OSError, ValueError, KeyError, TypeError) as exc:
            raise SystemExit(f"part_level_ceiling: --read-kinds {args.read_kinds}: not a kind_from_image.py "
                             f"--kinds-out file ({type(exc).__name__}: {exc})") from None
        if not isinstance(kind_read, dict) or not set(kind_read.values()) <= set(kind_reader(train)):
            raise SystemExit(f"part_level_ceiling: --read-kinds {args.read_kinds}: kinds must be an object of "
                             f"object id -> one of {sorted(kind_reader(train))}")
        unread = sorted({r.object_id for r in rows if r.split in HELD_OUT} - set(kind_read))
        if unread:
            raise SystemExit(f"part_level_ceiling: {args.read_kinds} has no kind for {len(unread)} held-out "
                             f"objects ({', '.join(unread[:3])}...)")
        held_kinds = {(r.object_id, r.kind) for r in rows if r.split in HELD_OUT}
        wrong = sum(kind_read[o] != k for o, k in held_kinds)
        print(f"kinds read from the images: {wrong} of {len(held_kinds)} held-out objects wrong")
    print_scores(train, rows, args.neighbours, kind_read)
    if args.train_objects:
        total = len({r.object_id for r in train})
        sizes = sorted({min(n, total) for n in args.train_objects})
        curve = learning_curve(train, rows, sizes, args.draws, args.neighbours, args.seed)
        print_curve(curve)
        if args.plot is not None:
            plot_curve(curve, args.plot)


if __name__ == "__main__":
    main()
