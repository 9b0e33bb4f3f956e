# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field train-pressure``: train the learned GelSight pressure estimator (small FEATS-style U-Net).

Pairs of tactile image and true 24x32 pressure come from simulated press campaigns on procedural
objects (``--objects``, seeds from ``--seed``), or from recordings that carry ``gelsight/image_raw``
and ``gelsight/pressure_truth`` (``--recordings``). Writes ``OUT.safetensors`` and ``OUT.json``.
"""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path

from tactile_field_ros_nodes.cli._args import finite_float


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``train-pressure`` subcommand."""
    p = subparsers.add_parser(
        "train-pressure", help="train the U-Net GelSight pressure estimator on simulator (or recorded) pairs",
        description="Train the small FEATS-style U-Net (tactile image -> 24x32 normalised pressure) and save it as "
                    "safetensors + JSON config.")
    p.add_argument("--out", type=Path, required=True, help="weights file to write (.safetensors; config beside it)")
    p.add_argument("--objects", type=int, default=24, help="simulated objects (default 24; 0 with --recordings)")
    p.add_argument("--frames-per-object", type=int, default=110, help="GelSight frames per object (default 110)")
    p.add_argument("--seed", type=int, default=0, help="seed of the first training object (default 0)")
    p.add_argument("--recordings", nargs="*", default=[], help="recordings with image + pressure truth topics")
    p.add_argument("--steps", type=int, default=800, help="optimiser steps (default 800)")
    p.add_argument("--batch-size", type=int, default=16, help="batch size (default 16)")
    p.add_argument("--lr", type=finite_float, default=3e-3, help="peak learning rate (default 3e-3)")
    p.add_argument("--max-minutes", type=finite_float, help="stop after this many minutes")
    p.add_argument("--channels", type=int, nargs=4, default=[8, 16, 32, 64], help="U-Net widths (default 8 16 32 64)")
    p.add_argument("--input-shrink", type=int, default=4, help="average the 320x240 image over NxN (default 4)")
    p.add_argument("--threads", type=int, help="torch CPU threads")
    p.set_defaults(func=run)


def _check_options(args: argparse.Namespace) -> None:
    """Refuse option values that would fail (or crash) only after the simulation, before it starts."""
    from tactile_field_ros.synth.capture import MAX_GELSIGHT_FRAMES

    if args.objects < 0 or (args.objects == 0 and not args.recordings):
        raise ValueError("--objects: need a positive number of simulated objects, or --recordings")
    if not 0 < args.frames_per_object <= MAX_GELSIGHT_FRAMES:
        raise ValueError(f"--frames-per-object: expected an integer in [1, {MAX_GELSIGHT_FRAMES}], "
                         f"got {args.frames_per_object}")
    for option, value in (("--steps", args.steps), ("--batch-size", args.batch_size), ("--threads", args.threads)):
        if value is not None and value < 1:
            raise ValueError(f"{option}: must be a positive integer, got {value}")
    for option, value in (("--lr", args.lr), ("--max-minutes", args.max_minutes)):
        if value is not None and not value > 0:
            raise ValueError(f"{option}: must be > 0, got {value}")
    _check_network_input(args.input_shrink, tuple(args.channels))


def _check_network_input(shrink: int, channels: tuple[int, ...]) -> None:
    """Refuse an --input-shrink whose blocks do not tile the GelSight image or leave too little for the U-Net.

    The second is probed with one forward pass of an untrained network of the asked widths on a zero
    image of that size (milliseconds), so the rule stays the network's own.
    """
    import torch

    from tactile_field_ros.sensors import gelsight_mini as mini
    from tactile_field_ros.sensors.unet import FeatsUNet

    width, height = mini.IMAGE_WIDTH, mini.IMAGE_HEIGHT
    if shrink < 1 or width % shrink or height % shrink:
        raise ValueError(f"--input-shrink: must divide both sides of the {width}x{height} image, got {shrink}")
    network = FeatsUNet(channels).eval()
    try:
        with torch.no_grad():
            network(torch.zeros(1, 3, height // shrink, width // shrink))
    except RuntimeError as exc:
        raise ValueError(f"--input-shrink {shrink}: the {width // shrink}x{height // shrink} input is too small "
                         f"for the U-Net ({exc})") from exc


def run(args: argparse.Namespace) -> int:
    """Build the pairs, train, save. Exit 0 on success."""
    import numpy as np
    import torch
    from tqdm import tqdm

    from tactile_field_ros.sensors.learned import TrainSettings, config_path
    from tactile_field_ros_nodes.jobs.outputs import check_output_file
    from tactile_field_ros_nodes.jobs.train_pressure import train_pressure_estimator, training_pairs

    _check_options(args)
    check_output_file(args.out)
    check_output_file(config_path(args.out))
    if args.out.suffix != ".safetensors":  # refused before the simulation rather than after the training
        raise ValueError(f"--out {args.out}: use the .safetensors suffix")
    if args.threads:
        torch.set_num_threads(args.threads)
    with tqdm(total=args.objects, desc="simulating presses", unit="object", disable=not args.objects) as bar:
        pairs = training_pairs(args.objects, args.frames_per_object, args.seed, args.recordings, progress=bar.update)
    settings = TrainSettings(steps=args.steps, batch_size=args.batch_size, lr=args.lr, seed=args.seed,
                             max_seconds=None if args.max_minutes is None else 60.0 * args.max_minutes,
                             channels=tuple(args.channels), input_shrink=args.input_shrink)
    with tqdm(total=args.steps, desc="training", unit="step") as bar:
        def tick(step: int, loss: float) -> None:
            bar.update(1)
            bar.set_postfix(loss=f"{loss:.4f}")

        losses = train_pressure_estimator(pairs, args.out, settings, progress=tick,
                                          command="tactile-field " + " ".join(shlex.quote(a) for a in sys.argv[1:]))
    print(f"trained {len(losses)} steps on {len(pairs)} frames; loss {losses[0]:.4f} -> "
          f"{np.mean(losses[-20:]):.4f}; wrote {args.out}")
    return 0
