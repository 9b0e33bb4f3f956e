# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The learnability ladder, rungs 2 and 3: the training split, then held-out objects against the number trained on.

Rung 2 asks whether the network fits its own training split (every training object, all its views as
sources): the tau-averaged IoU over ``EVAL_TAUS`` on the training objects (goal >= 0.35) and Spearman's
rank correlation between the predicted and the true mean level of every touched part (goal >= 0.8; see
``evaluation.part_levels``). Rung 3 asks the same of objects never trained on, as a function of how many
objects were trained on (a learning curve): the validation objects (training designs, new seeds) and the
test objects (held-out designs and a reserved stiffness band).

Data: the per-object samples of ``jobs.synthetic_dataset`` (``tactile-field build-dataset --population``),
from which one dataset per training-set size is assembled (the first N training objects; validation and
test are the same for every size). One model per size, trained with the same recipe and the same number
of optimizer steps (the best rung-1 recipe: 64^2 triplanes, the soft IoU over the evaluation taus, 4x the
voxel samples), resumable: an interrupted run continues from its last checkpoint, and scores are cached.
Every epoch's weights are also kept (``checkpoints/step_<step>``, 10 MB for tiny): a long run's validation
may peak early, and its stopping step is then chosen on validation afterwards, not rerun.
Each model is scored once on each split; recipes are chosen on validation, never on test.

Scoring views: the source views ``--score-views`` of each object (train: the first ``--train-objects-scored``
objects), predicted as ``tactile-field evaluate`` does (object-frame grid resampled, ``exact=False``).

While a size trains, ``bench/training_progress.py OUT`` scores its last checkpoint on train and validation.

Variants of the recipe (``Variant``; each needs its own ``--out``, and a run on disk trained otherwise is refused):
``--train-views``, ``--network-frame``, ``--pixel-features``, ``--seed`` (a second seed tells a change from noise),
``--mode photometric_only`` (the baseline trained on the same data, steps and views: its density is an
occupancy, so the bench trains it and leaves its scoring to ``tactile-field evaluate --baseline``, which
calibrates the occupancy level on training objects as for the shipped pair), ``--init CHECKPOINT`` (start from
a checkpoint instead of from scratch: the paper's order, a photometric-only run fine-tuned with the full loss;
the checkpoint's architecture must be the one asked, since ``train()`` takes the model from it),
``--wmse-weight`` (the wMSE weight lambda1), ``--kind-head`` (the network reads the object's kind, trained on
the dataset's kind labels, and conditions its triplanes on it; its scores then include ``kind_accuracy``),
``--kind-batch N`` (N more images a step for the kind loss: from one image a step it does not learn the kind).

Usage: nice -n 10 python bench/learnability_scale.py --samples data/synthetic [--sizes 30 100 300 1000]
       [--steps 3000] [--network-frame object] [--pixel-features] [--seed 0] [--mode photometric_only]
       [--init runs/.../model_150/model] [--wmse-weight 2.0] [--kind-head] [--kind-batch 16]
       [--out runs/learnability_scale]
"""

from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
from tqdm import tqdm

from tactile_field_ros.evaluation import mean_over_taus, metrics_over_taus
from tactile_field_ros.evaluation.part_levels import PartLevel, level_rank_correlation, touched_part_levels
from tactile_field_ros.evaluation.report import EVAL_TAUS
from tactile_field_ros.model.checkpoint import load_checkpoint, read_checkpoint_meta
from tactile_field_ros.model.config import NETWORK_FRAMES
from tactile_field_ros.model.dataset import load_object, read_manifest
from tactile_field_ros.model.losses import CONTACT_EPS
from tactile_field_ros.model.predict import SourceCamera, predict_field, predict_kind
from tactile_field_ros.model.training import MODES, load_train_config, train
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.jobs.synthetic_dataset import SyntheticDatasetParams, assemble

REPO = Path(__file__).resolve().parents[1]
CONFIGS = REPO / "tactile_field_ros/model/configs"
OURS_CONFIG = CONFIGS / "tiny_tactile.yaml"  # the recipe's loss and sampling (and its default wMSE weight)
GOAL_TRAIN_IOU, GOAL_TRAIN_SPEARMAN, GOAL_HELD_OUT_SPEARMAN = 0.35, 0.8, 0.7
#: Also checkpoint mid-epoch this often: at 240 objects x 24 views one epoch is about half an hour of the 2 cores,
#: so an interrupted run would otherwise lose up to that much.
CHECKPOINT_MINUTES = 10.0

ON_TERMINAL = sys.stderr.isatty()  # bars for a person watching; a log file keeps the one-line records


@dataclass(frozen=True)
class Variant:
    """What a run changes on the shared recipe. A resumed or cached run must have been trained with the same.

    ``views``: the source views of every training object (None: all of them); training on one view per object
    tells whether fitting many objects is hard, or fitting one object from many viewpoints. ``network_frame``:
    the triplanes' frame (``config.NETWORK_FRAMES``). ``pixel_features``: the decoder also reads the source
    image per point (``model/pixel_features.py``). ``seed``: training's seed (init, order, samples).
    ``mode``: the training mode (``training.MODES``): ours' full loss, or the photometric-only baseline's.
    ``init``: the checkpoint training starts from (None: from scratch). ``wmse_weight``: the volumetric loss's
    wMSE weight lambda1 (None: the shipped recipe's); rung 1 fits the touched level only with it raised.
    ``kind_head``: the network also reads the object's kind, supervised, and conditions on it (``kind_head.py``).
    ``kind_batch``: that many more training images a step for its kind loss (``TrainConfig.kind_batch``).
    """

    views: list[int] | None = None
    network_frame: str = "source"
    pixel_features: bool = False
    seed: int = 0
    mode: str = "tactile"
    init: str | None = None
    wmse_weight: float | None = None
    kind_head: bool = False
    kind_batch: int = 0

    @property
    def scored_here(self) -> bool:
        """Whether the bench scores the run: a photometric-only density is read as occupancy elsewhere."""
        return self.mode != "photometric_only"

    def describe(self) -> str:
        """One phrase for the bench's header line."""
        views = "all views" if self.views is None else f"views {self.views}"
        pixels = ", pixel features" if self.pixel_features else ""
        loss = ", photometric loss only" if self.mode == "photometric_only" else ""
        start = "from scratch" if self.init is None else f"from {self.init}"
        wmse = "" if self.wmse_weight is None else f", wMSE weight {self.wmse_weight:g}"
        kind = (f", kind head (+{self.kind_batch} images a step)" if self.kind_batch else ", kind head") \
            if self.kind_head else ""
        return f"{start}, {views}, {self.network_frame} frame{pixels}{kind}{loss}{wmse}, seed {self.seed}"

    def init_mismatch(self) -> str | None:
        """Why ``init`` cannot start this variant (its architecture is another), or None.

        ``train()`` builds the model from the checkpoint and ignores the recipe's model, so a frame or
        pixel-feature choice that differs from the checkpoint's would be silently dropped.
        """
        if self.init is None:
            return None
        model = read_checkpoint_meta(self.init)["model"]
        have = {"network_frame": model.get("network_frame", "source"),
                "pixel_features": bool(model.get("pixel_features", False)),
                "kind_head": bool(model.get("kind_head", False))}
        differs = [f"{k} {v!r}, not {getattr(self, k)!r}" for k, v in have.items() if v != getattr(self, k)]
        return f"--init {self.init}: its model has {', '.join(differs)}" if differs else None

    def trained_with(self, train_config: dict[str, Any]) -> dict[str, tuple[Any, Any]]:
        """Where a run's ``train_config.json`` differs from this variant: {key: (trained, asked)}."""
        model = train_config.get("model") or {}
        trained = {"views": train_config.get("views"), "network_frame": model.get("network_frame", "source"),
                   "pixel_features": bool(model.get("pixel_features", False)),
                   "kind_head": bool(model.get("kind_head", False)), "kind_batch": train_config.get("kind_batch", 0),
                   "seed": train_config.get("seed", 0),
                   "mode": train_config.get("mode", "tactile"), "init": train_config.get("init")}
        differs = {k: (v, getattr(self, k)) for k, v in trained.items() if v != getattr(self, k)}
        asked = recipe_wmse_weight() if self.wmse_weight is None else self.wmse_weight
        lambda1 = (train_config.get("loss") or {}).get("lambda1", asked)
        if lambda1 != asked:
            differs["wmse_weight"] = (lambda1, asked)
        return differs


def recipe_wmse_weight() -> float:
    """The shipped recipe's wMSE weight lambda1: what a run asked without ``--wmse-weight`` trains with."""
    return float(load_train_config(OURS_CONFIG).loss_weights().lambda1)


def recipe(dataset: Path, out_dir: Path, steps: int, variant: Variant | None = None) -> dict[str, Any]:
    """Ours with rung 1's best changes, ``steps`` optimizer steps (cosine over them), from ``variant.init``."""
    variant = variant or Variant()
    ours = load_train_config(OURS_CONFIG)
    scratch = load_train_config(CONFIGS / "tiny_photometric_only.yaml")
    keep = ("mode", "lr", "lr_min", "betas", "loss", "side_views", "patch_size", "render_res_min", "render_res_max",
            "bg_color", "voxel_samples", "object_fraction", "contact_fraction", "amp", "batch_size")
    cfg = {k: getattr(ours, k) for k in keep}
    cfg["mode"] = variant.mode
    cfg.update(model={**(scratch.model if isinstance(scratch.model, dict) else {"preset": scratch.model}),
                      "triplane_upsample": 4, "network_frame": variant.network_frame,
                      "pixel_features": variant.pixel_features, "kind_head": variant.kind_head},
               lr_multipliers=scratch.lr_multipliers, warmup_steps=scratch.warmup_steps, freeze=[],
               init=variant.init)
    cfg["loss"] = {**cfg["loss"], "taus": list(EVAL_TAUS)}
    if variant.wmse_weight is not None:
        cfg["loss"]["lambda1"] = variant.wmse_weight
    cfg["voxel_samples"] = 4 * int(cfg["voxel_samples"])
    cfg["batch_size"] = 1  # rung 1's: one (object, view) sample a step, so a budget in steps is one in samples
    cfg.update(dataset=str(dataset), out_dir=str(out_dir), epochs=10_000, max_steps=steps, lr_schedule="steps",
               views=variant.views, seed=variant.seed, kind_batch=variant.kind_batch, max_minutes=None,
               checkpoint_every=1,
               checkpoint_minutes=CHECKPOINT_MINUTES, keep_checkpoints=True,
               resume=True, device="cpu",
               num_threads=int(os.environ.get("TRAIN_THREADS", "2")), progress=ON_TERMINAL, log_every=20, name="model")
    return cfg


def score_object(model: Any, arrays: dict[str, np.ndarray], views: list[int]) -> tuple[list[dict], list[PartLevel]]:
    """Per-view tau metrics and the object's touched part levels (averaged over the views)."""
    gt = arrays["field"].astype(np.float32)
    h, w = arrays["images"][0].shape[1:]
    per_view, parts = [], {}
    for v in views:
        cam = SourceCamera(arrays["c2w"][v].astype(np.float64), arrays["intrinsics"][v].astype(np.float64), w, h)
        pred = predict_field(model, arrays["images"][v], cam, gt.shape, exact=False)
        per_view.append(mean_over_taus(metrics_over_taus(pred, gt, EVAL_TAUS)))
        if "part_labels" in arrays:
            for p in touched_part_levels(pred, gt, arrays["part_labels"], CONTACT_EPS):
                parts.setdefault(p.part, []).append(p)
    levels = [PartLevel(k, ps[0].true_level, float(np.mean([p.predicted_level for p in ps])), ps[0].voxels)
              for k, ps in sorted(parts.items())]
    return per_view, levels


def read_kind(model: Any, image: np.ndarray) -> str | None:
    """The kind a model with a kind head reads from one view (its most probable), or None without one."""
    probabilities = predict_kind(model, image)
    return None if probabilities is None else max(probabilities, key=probabilities.get)


def score_split(stem: Path, dataset: Path, split: str, views: list[int], limit: int | None) -> dict[str, Any]:
    """Tau-averaged IoU / Chamfer / F1 over (object, view) pairs and the part-level Spearman of a split.

    ``by_view`` keeps each scored view's own means: with ``--train-views`` a training object is scored from a
    view it trained on and from one it did not. A model with a kind head also gets ``kind_accuracy``: the
    share of scored views whose kind it reads right.
    """
    model, meta = load_checkpoint(stem)
    entries = [o for o in read_manifest(dataset)["objects"] if o["split"] == split][:limit]
    if not entries:  # a population built without this split: nothing to score, not a score of nan
        return {"objects": 0, "views": views, "parts": 0, "step": int(meta["train_state"]["step"])}
    rows, levels, by_kind, kinds_right = [], [], {}, 0
    for entry in tqdm(entries, desc=f"score {split}", unit="object", disable=not ON_TERMINAL):
        arrays = load_object(dataset, entry)
        per_view, parts = score_object(model, arrays, views)
        rows += list(zip(views, per_view))
        levels += parts
        by_kind.setdefault(entry["kind"], []).extend(parts)
        if model.kind_head is not None:
            kinds_right += sum(read_kind(model, arrays["images"][v]) == entry["kind"] for v in views)
    metrics = ("iou", "chamfer", "f1")
    mean = {k: float(np.mean([r[k] for _, r in rows])) for k in metrics}
    by_view = {str(v): {k: float(np.mean([r[k] for w, r in rows if w == v])) for k in metrics} for v in views}
    kind = {} if model.kind_head is None else {"kind_accuracy": kinds_right / len(rows)}
    return {**kind, "objects": len(entries), "views": views, **mean, "by_view": by_view, "parts": len(levels),
            "spearman": level_rank_correlation(levels),
            "spearman_by_kind": {k: level_rank_correlation(v) for k, v in sorted(by_kind.items())},
            "step": int(meta["train_state"]["step"])}


def run_size(size: int, samples: Path, params: SyntheticDatasetParams, out: Path, steps: int,
             score_views: list[int], train_scored: int, variant: Variant) -> dict[str, Any]:
    """Assemble (cached), train (resuming), score each split once; the size's record."""
    dataset = out / f"dataset_{size}"
    if not (dataset / "manifest.json").is_file():
        assemble(samples, dataset, params, train_objects=size)
    run = out / f"model_{size}"
    record_path = run / "scores.json"
    record = json.loads(record_path.read_text()) if record_path.is_file() else {}
    cfg = recipe(dataset, run, steps, variant)
    trained = run / "train_config.json"  # what train() ran with: a resumed or cached run must be the one asked
    differs = variant.trained_with(json.loads(trained.read_text())) if trained.is_file() else {}
    if differs:
        said = ", ".join(f"{key} {was!r}, not {asked!r}" for key, (was, asked) in differs.items())
        raise SystemExit(f"{run}: trained with {said}: use another --out")
    record.update(train_views=variant.views, network_frame=variant.network_frame,
                  pixel_features=variant.pixel_features, kind_head=variant.kind_head, seed=variant.seed,
                  mode=variant.mode, init=variant.init)
    last = run / "checkpoints" / "last.json"
    done = json.loads(last.read_text())["train_state"]["step"] if last.is_file() else 0
    if done < steps:
        train(cfg)
        # the checkpoint's clock spans every resume; timing only this call would drop an interrupted run's part
        record["train_seconds"] = json.loads(last.read_text())["train_state"]["elapsed_s"]
        record["load_avg_1min"] = os.getloadavg()[0]
    stem = run / "model"
    record["size"] = size
    if not variant.scored_here:
        record_path.write_text(json.dumps(record, indent=2))
        return record
    for split, limit in (("train", train_scored), ("validation", None), ("test", None)):
        scored = record.get("scores", {}).get(split)
        if scored is None or (split == "train" and "by_view" not in scored):  # records from before by_view
            record.setdefault("scores", {})[split] = score_split(stem, dataset, split, score_views, limit)
            run.mkdir(parents=True, exist_ok=True)
            record_path.write_text(json.dumps(record, indent=2))
    record_path.write_text(json.dumps(record, indent=2))
    return record


Series = tuple[str, str, list[float], list[float], list[float]]  # label, style, x, IoU, Spearman


def plot_iou_and_spearman(series: list[Series], x_label: str, path: Path, log_x: bool = False,
                          references: dict[str, tuple[float, float]] | None = None) -> None:
    """Two panels, tau-averaged IoU and part-level Spearman, with rung 2's goals and the held-out target.

    ``references``: label -> (IoU, Spearman) of a fixed model (e.g. the shipped one on validation), drawn as a
    level line, so a curve is read against what a run must beat.
    """
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import matplotlib.ticker

    fig, axes = plt.subplots(1, 2, figsize=(9, 3.5))
    for label, style, xs, ious, spearmans in series:
        axes[0].plot(xs, ious, style, label=label)
        axes[1].plot(xs, spearmans, style, label=label)
    axes[0].axhline(GOAL_TRAIN_IOU, color="grey", ls=":", label="rung-2 goal (train)")
    axes[1].axhline(GOAL_TRAIN_SPEARMAN, color="grey", ls=":", label="rung-2 goal (train)")
    axes[1].axhline(GOAL_HELD_OUT_SPEARMAN, color="grey", ls="--", label="held-out target")
    for (label, (iou, spearman)), color in zip((references or {}).items(), ("tab:green", "tab:red", "tab:purple")):
        axes[0].axhline(iou, color=color, ls="-.", label=label)
        axes[1].axhline(spearman, color=color, ls="-.", label=label)
    for ax, name in zip(axes, ("tau-averaged IoU", "Spearman, touched part levels")):
        if log_x:  # ticks at the sizes trained, written as numbers (not 3 x 10^1)
            ax.set_xscale("log")
            ax.set_xticks(series[0][2], [str(x) for x in series[0][2]])
            ax.xaxis.set_minor_formatter(matplotlib.ticker.NullFormatter())
        ax.set_xlabel(x_label)
        ax.set_title(name)
        ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def plot(records: list[dict[str, Any]], path: Path) -> None:
    """IoU and part-level Spearman against training objects, per split."""
    sizes = [r["size"] for r in records]
    series = [(split, style, sizes, [r["scores"][split]["iou"] for r in records],
               [r["scores"][split]["spearman"] for r in records])
              for split, style in (("train", "o-"), ("validation", "s-"), ("test", "^-"))
              if all(r["scores"][split]["objects"] for r in records)]
    plot_iou_and_spearman(series, "training objects", path, log_x=True)


def main() -> None:
    """Run every size in turn, print the table, write curve.json and curve.png."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=Path, required=True, help="jobs.synthetic_dataset output (its samples/)")
    ap.add_argument("--sizes", type=int, nargs="+", default=[30, 100, 300, 1000])
    ap.add_argument("--steps", type=int, default=3000, help="optimizer steps per model (same for every size)")
    ap.add_argument("--score-views", type=int, nargs="+", default=[0, 7], help="source views scored per object")
    ap.add_argument("--train-objects-scored", type=int, default=30, help="training objects scored (rung 2)")
    ap.add_argument("--train-views", type=int, nargs="+", default=None,
                    help="source views trained on per object (default: all); use a fresh --out per choice")
    ap.add_argument("--network-frame", choices=NETWORK_FRAMES, default="source",
                    help="the triplanes' frame (default: OpenLRM's source frame); use a fresh --out per choice")
    ap.add_argument("--pixel-features", action="store_true",
                    help="the decoder also reads the source image per point; use a fresh --out per choice")
    ap.add_argument("--seed", type=int, default=0, help="training seed; use a fresh --out per choice")
    ap.add_argument("--mode", choices=MODES, default="tactile",
                    help="ours' full loss, or the photometric-only baseline (trained, then scored by "
                         "tactile-field evaluate --baseline); use a fresh --out per choice")
    ap.add_argument("--init", default=None, metavar="CHECKPOINT",
                    help="start from this checkpoint (e.g. a --mode photometric_only run's model_N/model) "
                         "instead of from scratch; use a fresh --out per choice")
    ap.add_argument("--kind-head", action="store_true",
                    help="the network also reads the object's kind from the image, supervised by the dataset's "
                         "kind labels, and conditions its triplanes on it; use a fresh --out per choice")
    ap.add_argument("--kind-batch", type=int, default=0, metavar="N",
                    help="with --kind-head: N more training images a step for the kind loss (default 0); use a "
                         "fresh --out per choice")
    ap.add_argument("--wmse-weight", type=float, default=None, metavar="LAMBDA1",
                    help="the wMSE weight lambda1 (default: the shipped recipe's); use a fresh --out per choice")
    ap.add_argument("--out", type=Path, default=REPO / "runs/learnability_scale")
    ap.add_argument("--reference", nargs="*", default=[], metavar="CHECKPOINT",
                    help="also score these checkpoints (e.g. the shipped ones) on validation and test, once each")
    args = ap.parse_args()
    if args.steps < 1 or min(args.sizes) < 1:
        raise SystemExit("--steps and --sizes must be positive")
    if args.train_views is not None and min(args.train_views) < 0:
        raise SystemExit("--train-views must be view indices >= 0")
    if not (args.samples / "build_params.json").is_file():
        raise SystemExit(f"--samples {args.samples}: no build_params.json there (give the folder "
                         "tactile-field synth-dataset --out wrote, which holds samples/)")
    build = json.loads((args.samples / "build_params.json").read_text())
    params = SyntheticDatasetParams(**{**build, "calibration": build.get("calibration", "")})
    args.out.mkdir(parents=True, exist_ok=True)
    if args.wmse_weight is not None and not (np.isfinite(args.wmse_weight) and args.wmse_weight > 0):
        raise SystemExit(f"--wmse-weight must be a positive number, got {args.wmse_weight}")
    if args.kind_batch and not args.kind_head:
        raise SystemExit("--kind-batch needs --kind-head (a network that reads the kind)")
    if args.kind_batch < 0:
        raise SystemExit(f"--kind-batch must be >= 0, got {args.kind_batch}")
    variant = Variant(args.train_views, args.network_frame, args.pixel_features, args.seed, args.mode,
                      None if args.init is None else str(Path(args.init).resolve()), args.wmse_weight,
                      args.kind_head, args.kind_batch)
    try:
        mismatch = variant.init_mismatch()
    except ValidationError as exc:  # no checkpoint there, or a damaged one
        raise SystemExit(f"--init: {exc}") from None
    if mismatch:
        raise SystemExit(mismatch)
    print(f"rungs 2-3: tiny (rung 1's combined recipe), {args.steps} steps per size, "
          f"{variant.describe()}, {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f}", flush=True)
    records = []
    for size in sorted(args.sizes):
        try:
            records.append(run_size(size, args.samples, params, args.out, args.steps, args.score_views,
                                    args.train_objects_scored, variant))
        except ValueError as exc:  # fewer training objects built so far than this size asks
            print(f"size {size}: not run ({exc})")
            continue
        r = records[-1]
        print(f"size {size}: trained {r.get('train_seconds', 0):.0f} s", flush=True)
    if not variant.scored_here:
        for r in records:  # its occupancy level is calibrated on training objects there, as for the shipped pair
            dataset, baseline = args.out / f"dataset_{r['size']}", args.out / f"model_{r['size']}" / "model"
            print(f"size {r['size']}: score the pair on validation with: tactile-field evaluate OURS_MODEL "
                  f"{dataset} --baseline {baseline} --split validation --out DIR")
        return
    references = {}
    if args.reference and records:
        dataset = args.out / f"dataset_{records[0]['size']}"  # every size shares its validation and test objects
        cache = args.out / "references.json"
        references = json.loads(cache.read_text()) if cache.is_file() else {}
        for stem in args.reference:
            if stem not in references:
                references[stem] = {split: score_split(Path(stem), dataset, split, args.score_views, None)
                                    for split in ("validation", "test")}
                cache.write_text(json.dumps(references, indent=2))
    print(f"\n{'objects':>8s} {'split':10s} {'n':>4s} {'IoU':>6s} {'Chamfer':>8s} {'F1':>6s} {'Spearman':>9s} "
          f"{'parts':>6s}  by kind")
    for r in records:
        for split in ("train", "validation", "test"):
            s = r["scores"][split]
            if not s["objects"]:
                print(f"{r['size']:8d} {split:10s}    0  (no {split} objects in this population)")
                continue
            kinds = " ".join(f"{k} {v:.2f}" for k, v in s["spearman_by_kind"].items())
            print(f"{r['size']:8d} {split:10s} {s['objects']:4d} {s['iou']:6.3f} {s['chamfer']:8.3f} {s['f1']:6.3f} "
                  f"{s['spearman']:9.3f} {s['parts']:6d}  {kinds}")
            if split == "train":
                for v, m in s["by_view"].items():
                    print(f"{'':8s} {'  view ' + v:10s} {'':4s} {m['iou']:6.3f} {m['chamfer']:8.3f} {m['f1']:6.3f}")
    for stem, scores in references.items():
        for split, sc in scores.items():
            if not sc["objects"]:
                continue
            kinds = " ".join(f"{k} {v:.2f}" for k, v in sc["spearman_by_kind"].items())
            print(f"{Path(stem).name:>8.8s} {split:10s} {sc['objects']:4d} {sc['iou']:6.3f} {sc['chamfer']:8.3f} "
                  f"{sc['f1']:6.3f} {sc['spearman']:9.3f} {sc['parts']:6d}  {kinds}")
    if records:
        top = records[-1]["scores"]
        print(f"\nrung 2 at {records[-1]['size']} objects: train IoU {top['train']['iou']:.3f} "
              f"({'met' if top['train']['iou'] >= GOAL_TRAIN_IOU else 'NOT met'}, goal {GOAL_TRAIN_IOU}); "
              f"train Spearman {top['train']['spearman']:.3f} "
              f"({'met' if top['train']['spearman'] >= GOAL_TRAIN_SPEARMAN else 'NOT met'}, "
              f"goal {GOAL_TRAIN_SPEARMAN})")
        if top["test"]["objects"]:
            print(f"held-out (test) Spearman {top['test']['spearman']:.3f} "
                  f"({'met' if top['test']['spearman'] >= GOAL_HELD_OUT_SPEARMAN else 'NOT met'}, "
                  f"target {GOAL_HELD_OUT_SPEARMAN})")
        else:
            print("held-out (test) Spearman: not scored (no test objects in this population)")
        (args.out / "curve.json").write_text(json.dumps(records, indent=2))
        plot(records, args.out / "curve.png")
        print(f"wrote {args.out / 'curve.json'} and {args.out / 'curve.png'}")


if __name__ == "__main__":
    main()
