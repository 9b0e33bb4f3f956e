# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``tactile-field train CONFIG``: train the tactile-field network from a YAML/JSON training config.

Thin: parses arguments and calls :func:`tactile_field_ros.model.training.train`. For several processes run
it under torchrun, e.g. ``torchrun --nproc_per_node 2 -m tactile_field_ros_nodes.cli train CONFIG`` (DDP, gloo on CPU).
"""

from __future__ import annotations

import argparse


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``train`` subcommand."""
    p = subparsers.add_parser(
        "train", help="train the tactile-field network (progress bar, metrics.jsonl, safetensors checkpoints)",
        description="Train from a YAML/JSON config (keys of tactile_field_ros.model.training.TrainConfig: "
                    "dataset, out_dir, model, mode tactile|photometric_only, epochs, batch_size, lr, freeze, "
                    "loss, device, seed, ...). Example configs: tactile_field_ros/model/configs/.")
    p.add_argument("config", help="training config file (.yaml/.yml/.json)")
    p.add_argument("--out-dir", help="override out_dir of the config")
    p.add_argument("--init", help="override init of the config: the checkpoint to start from (a run kept "
                                  "outside the folder the config names, as scripts/train_tiny.sh's RUNS)")
    p.add_argument("--device", help="override device (cpu, cuda, cuda:N, auto)")
    p.add_argument("--epochs", type=int, help="override epochs")
    p.add_argument("--resume", action="store_true", help="resume from OUT_DIR/checkpoints/last if present")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Load the config, apply overrides, train; print the checkpoint path. Exit 0 on success."""
    from dataclasses import replace

    from tactile_field_ros.model.training import load_train_config, train
    from tactile_field_ros_nodes.jobs.outputs import check_output_dir

    cfg = load_train_config(args.config)
    given = (("out_dir", args.out_dir), ("init", args.init), ("device", args.device), ("epochs", args.epochs))
    overrides = {k: v for k, v in given if v is not None}
    if args.resume:
        overrides["resume"] = True
    if args.no_progress:
        overrides["progress"] = False
    cfg = replace(cfg, **overrides) if overrides else cfg
    check_output_dir(cfg.out_dir)
    path = train(cfg)
    print(path)
    return 0
