# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Whether the network's image encoder can learn to tell the kind (plant, light, heavy) of a held-out design.

``bench/part_level_ceiling.py`` finds that a reader of colour and place ranks held-out parts at 0.76 when it is
told the object's kind and at 0.41 when it is not, and ``bench/encoder_probe.py`` that the shipped encoders'
CLS tokens tell held-out kinds at about chance. Before building a kind head into the network, this asks
whether the encoder could learn it at all from the training split: the checkpoint's ViT (or the same
architecture from scratch, ``--from-scratch``) gets a linear head on its CLS token and is trained with
cross-entropy on every view of every training object; after each epoch it prints the accuracy over every view
of the validation and test objects, and the share of objects whose views' majority is right.

Nothing here is shipped; the encoder is a copy. Training is on CPU unless ``--device`` says otherwise.

``--kinds-out`` writes each held-out object's kind as read from its source views 0 and 7, for
``bench/part_level_ceiling.py --read-kinds``: a reader of the pixels alone, kind included.

``--steps N`` stops after N optimizer steps and ``--eval-every K`` prints the held-out accuracy every K steps as
well as every epoch: with ``--batch 1``, the training recipe's batch, this measures whether one image a step
teaches (or, from a checkpoint with a kind head, whose head is then the start, keeps) the kind.

``--save-network STEM`` writes a whole network of the checkpoint's architecture (which must have a kind head,
``kind_head: true``) whose encoder and kind classifier are the ones trained here and whose other parts are
freshly initialized (``--from-scratch``) or the checkpoint's: a start for ``learnability_scale.py --init``, so
the field is trained on an encoder that already tells the kinds. Trained at batch 1 with the field losses,
an encoder from scratch does not learn them (weights/EVALUATION.md, "A kind head in the network").

Usage: python bench/kind_from_image.py CHECKPOINT DATASET [DATASET ...] [--epochs 8] [--from-scratch]
       [--kinds-out kinds.json] [--save-network runs/kind_pretrained]
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn
from tqdm import tqdm

sys.path.insert(0, str(Path(__file__).resolve().parent))
from part_level_ceiling import HELD_OUT  # noqa: E402  (a sibling bench script, not a package)

from tactile_field_ros.kinds import KINDS  # noqa: E402
from tactile_field_ros.model.checkpoint import checkpoint_stem, load_checkpoint, save_checkpoint  # noqa: E402
from tactile_field_ros.model.dataset import load_object, read_manifest  # noqa: E402
from tactile_field_ros.model.device import resolve_device  # noqa: E402
from tactile_field_ros.model.network import TactileLRM  # noqa: E402


class KindClassifier(nn.Module):
    """The network's image encoder with a linear head on its CLS token (the network's kind head where it has one)."""

    def __init__(self, encoder: nn.Module, head: nn.Linear) -> None:
        super().__init__()
        self.encoder = encoder
        self.head = head

    def forward(self, images: torch.Tensor) -> torch.Tensor:  # noqa: D102
        return self.head(self.encoder(images)[:, 0])


def load_views(roots: list[Path]) -> tuple[dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]], list[str]]:
    """Every view of every object, by split, and the object ids by object index.

    A split's arrays are images (N, 3, H, W) uint8, kind index (N,) and object index (N,).
    """
    out: dict[str, list[tuple[np.ndarray, int, int]]] = {}
    ids: list[str] = []
    for root in roots:
        for entry in read_manifest(root)["objects"]:
            if entry["kind"] not in KINDS:
                continue
            images = load_object(root, entry)["images"]
            out.setdefault(entry["split"], []).extend((img, KINDS.index(entry["kind"]), len(ids)) for img in images)
            ids.append(entry["id"])
    return ({split: (np.stack([r[0] for r in rows]), np.array([r[1] for r in rows]), np.array([r[2] for r in rows]))
             for split, rows in out.items()}, ids)


@torch.no_grad()
def read_kinds(model: KindClassifier, data: dict[str, tuple[np.ndarray, np.ndarray, np.ndarray]], ids: list[str],
               views: list[int], device: torch.device) -> dict[str, str]:
    """Each held-out object's kind as the classifier reads it from ``views``: the argmax of their mean softmax."""
    model.eval()
    out = {}
    for split in HELD_OUT:
        if split not in data:
            continue
        images, _, objects = data[split]
        for o in np.unique(objects):
            x = torch.from_numpy(images[objects == o][views]).to(device).float() / 255.0
            out[ids[o]] = KINDS[int(F.softmax(model(x), dim=1).mean(dim=0).argmax())]
    return out


@torch.no_grad()
def accuracy(model: KindClassifier, images: np.ndarray, kinds: np.ndarray, objects: np.ndarray,
             device: torch.device, batch: int) -> tuple[float, float]:
    """(share of views classified right, share of objects whose views' majority vote is right)."""
    model.eval()
    preds = np.concatenate([model(torch.from_numpy(images[i:i + batch]).to(device).float() / 255.0)
                            .argmax(dim=1).cpu().numpy() for i in range(0, len(images), batch)])
    votes = [np.bincount(preds[objects == o], minlength=len(KINDS)).argmax() == kinds[objects == o][0]
             for o in np.unique(objects)]
    return float((preds == kinds).mean()), float(np.mean(votes))


def main() -> None:
    """Train the encoder + head on the training views, print held-out accuracy after every epoch."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("checkpoint", help="checkpoint stem or .safetensors whose encoder is trained")
    ap.add_argument("datasets", type=Path, nargs="+", help="datasets with training and held-out objects")
    ap.add_argument("--epochs", type=int, default=8)
    ap.add_argument("--batch", type=int, default=64)
    ap.add_argument("--lr", type=float, default=3e-4)
    ap.add_argument("--from-scratch", action="store_true", help="reinitialize the encoder (same architecture)")
    ap.add_argument("--device", default="cpu")
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--kinds-out", type=Path, default=None,
                    help="write the held-out objects' kinds as read after the last epoch (JSON, for "
                         "part_level_ceiling.py --read-kinds)")
    ap.add_argument("--steps", type=int, default=None, help="stop after this many optimizer steps")
    ap.add_argument("--eval-every", type=int, default=None, metavar="K",
                    help="also print the held-out accuracy every K steps")
    ap.add_argument("--save-network", type=Path, default=None, metavar="STEM",
                    help="write the network (architecture of CHECKPOINT, which needs kind_head) with this encoder "
                         "and kind classifier, for learnability_scale.py --init")
    ap.add_argument("--kind-views", type=int, nargs="+", default=[0, 7],
                    help="the views --kinds-out reads each object from (bench/part_levels.py's)")
    args = ap.parse_args()
    if args.epochs < 1 or args.batch < 1 or not args.lr > 0:
        raise SystemExit(f"kind_from_image: --epochs and --batch must be >= 1 and --lr > 0, got {args.epochs}, "
                         f"{args.batch}, {args.lr}")
    if (args.steps is not None and args.steps < 1) or (args.eval_every is not None and args.eval_every < 1):
        raise SystemExit(f"kind_from_image: --steps and --eval-every must be >= 1, got {args.steps}, "
                         f"{args.eval_every}")
    torch.manual_seed(args.seed)
    device = resolve_device(args.device)
    network, _ = load_checkpoint(checkpoint_stem(args.checkpoint))
    if args.save_network is not None and network.kind_head is None:
        raise SystemExit(f"kind_from_image: --save-network: {args.checkpoint} has no kind head (kind_head: true) to "
                         "carry the classifier")
    if args.from_scratch:  # a fresh network: its encoder is trained here, its other parts start from their init
        network = TactileLRM(network.config)
    if network.kind_head is None:
        head = nn.Linear(network.config.encoder_dim, len(KINDS))
    else:  # trained in place, so --save-network writes it as it is
        head = network.kind_head.classifier
        if not args.from_scratch:
            print(f"the head starts from {args.checkpoint}'s kind head")
    model = KindClassifier(network.encoder, head).to(device)
    data, ids = load_views(args.datasets)
    if "train" not in data:
        raise SystemExit("kind_from_image: no training objects in the datasets given")
    if args.kinds_out is not None:  # refused before training, not after it
        fewest = min((int(np.unique(data[s][2], return_counts=True)[1].min()) for s in HELD_OUT if s in data),
                     default=0)
        if any(not 0 <= v < fewest for v in args.kind_views):
            raise SystemExit(f"kind_from_image: --kind-views {args.kind_views}: a held-out object has {fewest} views")
    images, kinds, _ = data["train"]
    print(f"{len(images)} training views; held out: "
          + ", ".join(f"{s} {len(np.unique(data[s][2]))} objects" for s in HELD_OUT if s in data))
    opt = torch.optim.AdamW(model.parameters(), lr=args.lr, weight_decay=0.05)
    rng = np.random.default_rng(args.seed)

    def report(head: str, losses: list[float], seconds: float) -> None:
        line = f"{head}: loss {np.mean(losses):.3f} ({seconds:.0f} s)"
        for split in ("train",) + HELD_OUT:
            if split in data:
                views, objects = accuracy(model, *data[split], device, 64)
                line += f" | {split} views {views:.2f} objects {objects:.2f}"
        print(line, flush=True)
        model.train()

    step, done = 0, False
    for epoch in range(1, args.epochs + 1):
        model.train()
        order = rng.permutation(len(images))
        t0, losses = time.monotonic(), []
        for i in tqdm(range(0, len(order), args.batch), desc=f"epoch {epoch}", leave=False):
            idx = order[i:i + args.batch]
            x = torch.from_numpy(images[idx]).to(device).float() / 255.0
            loss = F.cross_entropy(model(x), torch.from_numpy(kinds[idx]).to(device))
            opt.zero_grad()
            loss.backward()
            opt.step()
            losses.append(loss.detach().item())
            step += 1
            done = args.steps is not None and step >= args.steps
            if args.eval_every and step % args.eval_every == 0 and not done:
                report(f"step {step}", losses[-args.eval_every:], time.monotonic() - t0)
            if done:
                break
        report(f"epoch {epoch}" + (f" (stopped at step {step})" if done else ""), losses, time.monotonic() - t0)
        if done:
            break
    if args.kinds_out is not None:
        kinds_read = read_kinds(model, data, ids, args.kind_views, device)
        args.kinds_out.write_text(json.dumps({"checkpoint": str(args.checkpoint), "from_scratch": args.from_scratch,
                                              "epochs": args.epochs, "views": args.kind_views,
                                              "kinds": kinds_read}, indent=2))
        print(f"wrote {args.kinds_out}")
    if args.save_network is not None:  # its encoder and kind head are the classifier's modules, trained above
        path = save_checkpoint(args.save_network, network.cpu(), train_state={
            "step": 0, "kind_pretraining": {"checkpoint": str(args.checkpoint), "from_scratch": args.from_scratch,
                                            "epochs": args.epochs, "batch": args.batch, "lr": args.lr}})
        print(f"wrote {path}")


if __name__ == "__main__":
    main()
