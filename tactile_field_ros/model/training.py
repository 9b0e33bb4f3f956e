# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Training (paper §III-B-2): AdamW (0.9, 0.95), cosine 5e-3 -> 1e-4, freezing, resume, DDP via torchrun.

``train(config)`` is what ``tactile-field train CONFIG`` calls. It runs single-process, or as one replica of
a ``torchrun``/``python -m torch.distributed.run`` job (WORLD_SIZE set: gloo on CPU, NCCL on CUDA, a
DistributedSampler per rank and gradient all-reduce by DDP). Rank 0 writes the metrics log (JSON lines),
the progress bar and the checkpoints.
"""

from __future__ import annotations

import json
import math
import os
import time
from dataclasses import asdict, dataclass, field, fields
from pathlib import Path
from typing import Any

import numpy as np
import torch
import torch.distributed as dist
import torch.nn.functional as F
from torch.nn.parallel import DistributedDataParallel
from torch.utils.data import DataLoader, DistributedSampler
from tqdm import tqdm

from tactile_field_ros.model.camera import pixel_rays
from tactile_field_ros.model.checkpoint import checkpoint_stem, load_checkpoint, load_optimizer_state, save_checkpoint
from tactile_field_ros.model.config import get_config
from tactile_field_ros.model.dataset import TactileFieldDataset
from tactile_field_ros.model.device import resolve_device as resolve_torch_device
from tactile_field_ros.model.kind_head import kind_loss
from tactile_field_ros.model.losses import LossWeights, load_lpips, photometric_loss, total_loss, volumetric_loss
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.openlrm import load_openlrm
from tactile_field_ros.types import ValidationError
from tactile_field_ros.validation import check_field_types

PAPER_FROZEN = ("encoder", "camera_embedder", "pos_embed", "transformer")  # upsampler + decoder train
MODES = ("tactile", "photometric_only")
MAX_KIND_BATCH = 4096  # more images a step than any dataset here has views: a typo, refused before it allocates


@dataclass
class TrainConfig:
    """Everything a training run needs; read from YAML/JSON by :func:`load_train_config`."""

    dataset: str
    out_dir: str
    model: Any = "tiny"  # preset name or dict (``{"preset": "tiny", ...overrides}``)
    init: str | None = None  # our checkpoint (stem/.safetensors) or an OpenLRM v1.1 folder
    mode: str = "tactile"
    epochs: int = 10
    batch_size: int = 4
    lr: float = 5e-3
    lr_min: float = 1e-4
    warmup_steps: int = 0
    betas: tuple[float, float] = (0.9, 0.95)
    weight_decay: float = 0.05  # OpenLRM's value (the paper gives none); no decay on biases/norms
    lr_multipliers: dict[str, float] = field(default_factory=dict)  # parameter-name prefix -> lr factor
    grad_clip: float = 1.0
    freeze: list[str] = field(default_factory=lambda: list(PAPER_FROZEN))
    loss: dict[str, Any] = field(default_factory=dict)  # LossWeights overrides
    lpips_weights: str | None = None
    side_views: int = 2
    patch_size: int = 32
    render_res_min: int | None = None  # views are resized to a random size in [min, max] before cropping
    render_res_max: int | None = None
    bg_color: tuple[float, float, float] = (1.0, 1.0, 1.0)
    voxel_samples: int | None = 4096
    object_fraction: float = 0.5
    contact_fraction: float = 0.0  # share of the voxel samples drawn from the contact voxels (S > loss eps)
    device: str = "cpu"  # cpu | cuda | cuda:N | auto
    amp: bool = False  # autocast (bfloat16) on the chosen device
    num_threads: int = 0  # 0: the machine's cores divided among local replicas
    num_workers: int = 0
    seed: int = 0
    max_steps: int | None = None  # stop early (tests, smoke runs)
    max_minutes: float | None = None  # wall-clock budget; stops after the step that exceeds it
    lr_schedule: str = "steps"  # "steps": cosine over the planned steps; "time": cosine over max_minutes of wall time
    checkpoint_every: int = 1  # epochs
    checkpoint_minutes: float | None = None  # also checkpoint after every this many minutes of training
    keep_checkpoints: bool = False  # also keep every checkpoint as checkpoints/step_<step> (learning curves)
    views: list[int] | None = None  # source views of every training object (None: all; [0]: one view)
    # A model with a kind head also reads the kind of this many more random training images a step: from one
    # image a step its cross-entropy is too noisy to learn the kind, or to keep one it was pretrained on
    # (weights/EVALUATION.md, "A kind head in the network"). The images go through the encoder only.
    kind_batch: int = 0
    resume: bool | str = False  # True: out_dir/checkpoints/last; or an explicit checkpoint
    log_every: int = 1
    name: str = "model"
    progress: bool = True
    replica_checkpoints: bool = False  # every DDP rank also writes out_dir/replica_<rank>.safetensors (checks)

    def __post_init__(self) -> None:
        check_field_types(self, "train config")
        if self.mode not in MODES:
            raise ValidationError(f"train config mode: expected one of {MODES}, got {self.mode!r}")
        for key in ("epochs", "batch_size", "patch_size", "checkpoint_every", "log_every"):
            v = getattr(self, key)
            if not isinstance(v, int) or v < 1:
                raise ValidationError(f"train config {key}: must be a positive integer, got {v!r}")
        if not isinstance(self.kind_batch, int) or isinstance(self.kind_batch, bool) or not 0 <= self.kind_batch \
                <= MAX_KIND_BATCH:
            raise ValidationError(f"train config kind_batch: must be an integer in [0, {MAX_KIND_BATCH}], got "
                                  f"{self.kind_batch!r}")
        if self.lr_schedule not in ("steps", "time"):
            raise ValidationError(f"train config lr_schedule: expected 'steps' or 'time', got {self.lr_schedule!r}")
        if self.lr_schedule == "time" and not (self.max_minutes and self.max_minutes > 0):
            raise ValidationError("train config lr_schedule: 'time' needs a positive max_minutes")
        if self.checkpoint_minutes is not None and not self.checkpoint_minutes > 0:
            raise ValidationError(f"train config checkpoint_minutes: must be positive, got {self.checkpoint_minutes!r}")
        if not (self.lr > 0 and 0 < self.lr_min <= self.lr):
            raise ValidationError(f"train config lr/lr_min: need 0 < lr_min <= lr, got {self.lr}, {self.lr_min}")
        if self.views is not None:
            if not (isinstance(self.views, list | tuple) and self.views
                    and all(isinstance(v, int) and not isinstance(v, bool) and v >= 0 for v in self.views)):
                raise ValidationError(f"train config views: expected a non-empty list of view indices >= 0, got "
                                      f"{self.views!r}")
            self.views = list(self.views)
        self.betas = tuple(self.betas)  # type: ignore[assignment]
        self.bg_color = tuple(self.bg_color)  # type: ignore[assignment]
        known = {f.name for f in fields(LossWeights)}
        unknown = sorted(set(self.loss) - known)
        if unknown:
            raise ValidationError(f"train config loss: unknown keys {unknown}, known {sorted(known)}")
        try:
            self.loss_weights()
        except (TypeError, ValueError) as exc:
            raise ValidationError(f"train config loss: {exc}") from None

    def loss_weights(self) -> LossWeights:
        """The loss constants with this config's overrides."""
        data = dict(self.loss)
        if "taus" in data:
            data["taus"] = tuple(float(t) for t in data["taus"])
        return LossWeights(**data)


def _parse_config_file(path: Path) -> Any:
    """The YAML or JSON value of a config file; any way it fails to parse is one error naming the file."""
    import yaml

    try:
        text = path.read_text(encoding="utf-8")
        return yaml.safe_load(text) if path.suffix in (".yaml", ".yml") else json.loads(text)
    except UnicodeDecodeError as exc:
        raise ValidationError(f"train config {path}: not a text file (byte {exc.start} is not UTF-8)") from exc
    except (yaml.YAMLError, json.JSONDecodeError) as exc:
        raise ValidationError(f"train config {path}: not valid {path.suffix.lstrip('.').upper() or 'JSON'}: "
                              f"{' '.join(str(exc).split())}") from exc
    except RecursionError:  # the parsers recurse once per nesting level
        raise ValidationError(f"train config {path}: nested too deeply to parse") from None


def load_train_config(spec: str | os.PathLike[str] | dict[str, Any]) -> TrainConfig:
    """A TrainConfig from a YAML/JSON file or a dict; relative paths in a file resolve against its folder."""
    base = None
    if isinstance(spec, dict):
        data = dict(spec)
    else:
        path = Path(spec)
        if not path.is_file():
            raise ValidationError(f"train config {path}: no such file")
        data = _parse_config_file(path)
        base = path.parent
        if not isinstance(data, dict):
            raise ValidationError(f"train config {path}: expected a mapping at the top level")
    known = {f.name for f in fields(TrainConfig)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ValidationError(f"train config: unknown keys {unknown}")
    for key in ("dataset", "out_dir"):
        if key not in data:
            raise ValidationError(f"train config: missing {key!r}")
    if base is not None:
        for key in ("dataset", "out_dir", "init", "lpips_weights"):
            if isinstance(data.get(key), str) and not os.path.isabs(data[key]):
                data[key] = str((base / data[key]).resolve())
    return TrainConfig(**data)


def resolve_device(name: str) -> torch.device:
    """The training device; a device this machine lacks is refused before any work, listing those it has."""
    return resolve_torch_device(name, "train config device")


def apply_freeze(model: TactileLRM, prefixes: list[str]) -> list[str]:
    """requires_grad False on parameters whose name starts with a prefix; returns the trainable names."""
    names = [n for n, _ in model.named_parameters()]
    for pre in prefixes:
        if not any(n == pre or n.startswith(pre + ".") for n in names):
            raise ValidationError(f"train config freeze: {pre!r} matches no parameter")
    trainable = []
    for n, p in model.named_parameters():
        frozen = any(n == pre or n.startswith(pre + ".") for pre in prefixes)
        p.requires_grad_(not frozen)
        if not frozen:
            trainable.append(n)
    if not trainable:
        raise ValidationError("train config freeze: every parameter is frozen")
    return trainable


def _lr_factor(name: str, multipliers: dict[str, float]) -> float:
    for pre, factor in multipliers.items():
        if name == pre or name.startswith(pre + "."):
            return float(factor)
    return 1.0


def make_optimizer(model: TactileLRM, cfg: TrainConfig) -> torch.optim.AdamW:
    """AdamW with betas from the config; biases, norms and 1-d gains get no weight decay (OpenLRM).

    ``lr_multipliers`` scale the learning rate of parameters by name prefix (each group keeps its factor
    in ``lr_factor``; the schedule sets ``lr = schedule * lr_factor``). Trained from scratch, the triplane
    query tokens (``pos_embed``) are the only position-specific input of the transformer and learn too
    slowly at the base rate: without a higher rate the tiny model's field stays position-independent.
    """
    for pre in cfg.lr_multipliers:
        if not any(n == pre or n.startswith(pre + ".") for n, _ in model.named_parameters()):
            raise ValidationError(f"train config lr_multipliers: {pre!r} matches no parameter")
    groups: dict[tuple[bool, float], list[torch.nn.Parameter]] = {}
    for name, p in model.named_parameters():
        if p.requires_grad:
            groups.setdefault((p.dim() < 2, _lr_factor(name, cfg.lr_multipliers)), []).append(p)
    return torch.optim.AdamW([{"params": ps, "weight_decay": 0.0 if no_decay else cfg.weight_decay,
                               "lr_factor": factor, "lr": cfg.lr * factor}
                              for (no_decay, factor), ps in sorted(groups.items())], lr=cfg.lr, betas=cfg.betas)


def cosine_lr(step: int, total: int, cfg: TrainConfig, elapsed_s: float | None = None) -> float:
    """Cosine annealing lr -> lr_min over ``total`` steps (optional linear warm-up).

    With ``lr_schedule: time`` the cosine runs over the wall-clock budget (``elapsed_s`` of
    ``max_minutes``) instead: on a shared CPU the step rate is not known in advance, and a schedule cut
    off by the budget would end at a high learning rate.
    """
    if cfg.warmup_steps and step < cfg.warmup_steps:
        return cfg.lr * (step + 1) / cfg.warmup_steps
    if cfg.lr_schedule == "time" and elapsed_s is not None and cfg.max_minutes:
        t = min(1.0, elapsed_s / (60.0 * cfg.max_minutes))
    else:
        span = max(1, total - cfg.warmup_steps)
        t = min(1.0, (step - cfg.warmup_steps) / span)
    return cfg.lr_min + 0.5 * (cfg.lr - cfg.lr_min) * (1.0 + math.cos(math.pi * t))


def patch_rays(batch: dict[str, torch.Tensor], cfg: TrainConfig, gen: torch.Generator, device: torch.device
               ) -> tuple[torch.Tensor, torch.Tensor, torch.Tensor]:
    """Random patches of every view: rays (N, V*P*P, 3) x2 and target colours (N, V*P*P, 3).

    As LRM/OpenLRM: each view is resized to a random resolution in [render_res_min, render_res_max] and a
    random patch_size x patch_size crop of it is rendered and compared.
    """
    imgs, c2w, intr = batch["view_images"], batch["view_c2w"], batch["view_intrinsics"]
    n, v, _, h, _ = imgs.shape
    p = cfg.patch_size
    lo = cfg.render_res_min or p
    hi = cfg.render_res_max or h
    if not p <= lo <= hi:
        raise ValidationError(f"train config render_res_min/max: need patch_size <= min <= max, got {p}, {lo}, {hi}")
    origins, dirs, targets = [], [], []
    for i in range(n):
        o_i, d_i, t_i = [], [], []
        for j in range(v):
            res = int(torch.randint(lo, hi + 1, (1,), generator=gen))
            top = int(torch.randint(0, res - p + 1, (1,), generator=gen))
            left = int(torch.randint(0, res - p + 1, (1,), generator=gen))
            img = imgs[i, j][None]
            if res != h:
                img = F.interpolate(img, size=(res, res), mode="bilinear", align_corners=False, antialias=True)
            t_i.append(img[0, :, top:top + p, left:left + p].permute(1, 2, 0).reshape(-1, 3))
            o, d = pixel_rays(c2w[i, j][None], intr[i, j][None], res, top, left, p)
            o_i.append(o[0])
            d_i.append(d[0])
        origins.append(torch.cat(o_i))
        dirs.append(torch.cat(d_i))
        targets.append(torch.cat(t_i))
    return (torch.stack(origins).to(device), torch.stack(dirs).to(device), torch.stack(targets).to(device))


def draw_kind_images(data: TactileFieldDataset, n: int, gen: torch.Generator, device: torch.device
                     ) -> tuple[torch.Tensor | None, torch.Tensor | None]:
    """``n`` random training images and their kind labels for the kind loss, or (None, None) for n = 0."""
    if n == 0:
        return None, None
    picks = torch.randint(0, len(data), (n,), generator=gen).tolist()
    images, labels = zip(*(data.source_image(i) for i in picks), strict=True)
    return torch.stack(images).to(device), torch.tensor(labels, device=device)


def _init_model(cfg: TrainConfig) -> TactileLRM:
    if cfg.init is None:
        return TactileLRM(get_config(cfg.model))
    init = Path(cfg.init)
    if init.is_dir() and (init / "config.json").is_file():
        return load_openlrm(init)
    model, _ = load_checkpoint(init)
    return model


def _dist_env() -> tuple[int, int, int]:
    return (int(os.environ.get("RANK", 0)), int(os.environ.get("WORLD_SIZE", 1)),
            int(os.environ.get("LOCAL_RANK", 0)))


def _resumed_elapsed_s(train_state: dict[str, Any], source: Path | None) -> float:
    """The wall-clock seconds a resumed run had trained (0 for a fresh one); a damaged value is named."""
    value = train_state.get("elapsed_s", 0.0)
    if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value) or value < 0:
        raise ValidationError(f"checkpoint {source}: train_state elapsed_s must be a finite number of seconds "
                              f">= 0, got {value!r}")
    return float(value)


def train(config: str | os.PathLike[str] | dict[str, Any] | TrainConfig) -> Path:
    """Train as configured; returns the final checkpoint's ``.safetensors`` path (written by rank 0)."""
    cfg = config if isinstance(config, TrainConfig) else load_train_config(config)
    rank, world, local_rank = _dist_env()
    distributed = world > 1
    device = resolve_device(cfg.device)
    if device.type == "cuda" and distributed:
        device = torch.device("cuda", local_rank)
        torch.cuda.set_device(device)
    if distributed and not dist.is_initialized():
        dist.init_process_group(backend="nccl" if device.type == "cuda" else "gloo")
    local_world = int(os.environ.get("LOCAL_WORLD_SIZE", world))
    threads = cfg.num_threads or max(1, (os.cpu_count() or 1) // max(1, local_world))
    torch.set_num_threads(threads)
    torch.manual_seed(cfg.seed)
    np.random.seed(cfg.seed)
    try:
        return _train(cfg, rank, world, device, distributed)
    finally:
        if distributed and dist.is_initialized():
            dist.destroy_process_group()


def _train(cfg: TrainConfig, rank: int, world: int, device: torch.device, distributed: bool) -> Path:
    out_dir = Path(cfg.out_dir)
    ckpt_dir = out_dir / "checkpoints"
    is_main = rank == 0
    model = _init_model(cfg)  # before anything is written: a bad init leaves no run folder behind
    if cfg.kind_batch and model.kind_head is None:  # known only now: an init checkpoint may carry the head
        raise ValidationError(f"train config kind_batch: {cfg.kind_batch} images a step for a kind loss, but the model "
                              "has no kind head (model option kind_head: true)")
    if is_main:
        ckpt_dir.mkdir(parents=True, exist_ok=True)
        (out_dir / "train_config.json").write_text(json.dumps(asdict(cfg), indent=2, default=str))

    weights = cfg.loss_weights()
    resume_from: Path | None = None
    if cfg.resume:
        resume_from = ckpt_dir / "last" if cfg.resume is True else checkpoint_stem(str(cfg.resume))
        if not resume_from.with_name(resume_from.name + ".json").is_file():
            if cfg.resume is True:
                resume_from = None  # nothing to resume yet: a fresh run
            else:
                raise ValidationError(f"train config resume: no checkpoint at {cfg.resume}")
    train_state: dict[str, Any] = {"epoch": 0, "step": 0}
    if resume_from is not None:
        model, meta = load_checkpoint(resume_from)
        train_state = dict(meta.get("train_state") or train_state)
    model.to(device)
    apply_freeze(model, list(cfg.freeze))
    optimizer = make_optimizer(model, cfg)
    if resume_from is not None:
        load_optimizer_state(resume_from, optimizer)
    perceptual = load_lpips(cfg.lpips_weights)

    data = TactileFieldDataset(cfg.dataset, "train", side_views=cfg.side_views,
                               voxel_samples=cfg.voxel_samples if cfg.mode == "tactile" else 1,
                               object_fraction=cfg.object_fraction, seed=cfg.seed,
                               contact_fraction=cfg.contact_fraction, contact_eps=weights.eps, views=cfg.views,
                               network_frame=model.config.network_frame)
    if cfg.views is not None and max(cfg.views) >= data.n_views:
        raise ValidationError(f"train config views: view {max(cfg.views)} is not among the dataset's {data.n_views}")
    sampler = DistributedSampler(data, num_replicas=world, rank=rank, shuffle=True, seed=cfg.seed,
                                 drop_last=True) if distributed else None
    loader = DataLoader(data, batch_size=cfg.batch_size, shuffle=False if sampler else True,
                        sampler=sampler, num_workers=cfg.num_workers, drop_last=len(data) >= cfg.batch_size * world,
                        generator=torch.Generator().manual_seed(cfg.seed) if sampler is None else None)
    steps_per_epoch = len(loader)
    if steps_per_epoch == 0:
        raise ValidationError(f"dataset {cfg.dataset}: {len(data)} samples give no batch of {cfg.batch_size}")
    total_steps = cfg.epochs * steps_per_epoch
    if cfg.max_steps is not None:
        total_steps = min(total_steps, cfg.max_steps)
    net = DistributedDataParallel(model) if distributed else model
    bg = torch.tensor(cfg.bg_color, dtype=torch.float32, device=device)

    log_path = out_dir / "metrics.jsonl"
    step = int(train_state["step"])
    start_epoch = int(train_state["epoch"])
    # a resumed run continues its wall clock, so a time-based schedule and budget pick up where they stopped
    t_start = time.monotonic() - _resumed_elapsed_s(train_state, resume_from)
    last_save = time.monotonic()

    def save_last(epoch_done: int) -> None:
        nonlocal last_save
        last_save = time.monotonic()
        state = {"epoch": epoch_done, "step": step, "mode": cfg.mode,
                 "elapsed_s": round(time.monotonic() - t_start, 3)}
        save_checkpoint(ckpt_dir / "last", model, optimizer=optimizer, train_state=state)
        if cfg.keep_checkpoints:  # weights only: a learning curve reads them, a resume uses last
            save_checkpoint(ckpt_dir / f"step_{step:07d}", model, train_state=state)

    bar = tqdm(total=total_steps, initial=step, desc=f"train[{cfg.mode}]", unit="step",
               disable=not (is_main and cfg.progress))
    stop = step >= total_steps
    epoch = start_epoch
    for epoch in range(start_epoch, cfg.epochs):
        if stop:
            break
        data.set_epoch(epoch)
        if sampler is not None:
            sampler.set_epoch(epoch)
        net.train()
        for batch in loader:
            gen = torch.Generator().manual_seed(cfg.seed * 1_000_003 + step * world + rank)
            torch.manual_seed(cfg.seed * 7_919 + step * world + rank)  # stratified jitter, importance draws
            lr = cosine_lr(step, total_steps, cfg, time.monotonic() - t_start)
            for group in optimizer.param_groups:
                group["lr"] = lr * group.get("lr_factor", 1.0)
            origins, dirs, target_rgb = patch_rays(batch, cfg, gen, device)
            use_field = cfg.mode == "tactile"
            kind_images, kind_labels = draw_kind_images(data, cfg.kind_batch, gen, device)
            with torch.autocast(device_type=device.type, dtype=torch.bfloat16, enabled=cfg.amp):
                out = net(batch["image"].to(device), batch["camera"].to(device),
                          points=batch["points"].to(device) if use_field else None,
                          ray_origins=origins, ray_dirs=dirs, bg_color=bg.expand(origins.shape[0], 3),
                          kind_images=kind_images)
            terms: dict[str, torch.Tensor] = {}
            lp = photometric_loss(out["rgb"].float(), target_rgb, perceptual=None, lpips_weight=weights.lpips_weight)
            if perceptual is not None:
                p = cfg.patch_size
                pred_img = out["rgb"].float().reshape(-1, p, p, 3).permute(0, 3, 1, 2)
                gt_img = target_rgb.reshape(-1, p, p, 3).permute(0, 3, 1, 2)
                lp = photometric_loss(pred_img, gt_img, perceptual=perceptual, lpips_weight=weights.lpips_weight)
            terms["photometric"] = lp
            lv = None
            if use_field:
                vol = volumetric_loss(out["field"].float(), batch["target"].to(device), weights,
                                      batch["weights"].to(device))
                terms.update(vol)
                lv = vol["volumetric"]
            lk = None
            if "kind_logits" in out:  # the model reads the object's kind: supervise it with the dataset's label
                logits, labels = out["kind_logits"], batch["kind"].to(device)
                if kind_labels is not None:
                    logits, labels = torch.cat([logits, out["extra_kind_logits"]]), torch.cat([labels, kind_labels])
                lk = kind_loss(logits, labels)
                terms["kind"] = lk
            if use_field:
                loss = total_loss(lp, lv, weights, lk)
            else:  # the photometric-only baseline's loss is L_p unweighted, as before
                loss = lp if lk is None else lp + weights.lambda_kind * lk
            optimizer.zero_grad(set_to_none=True)
            loss.backward()
            if cfg.grad_clip:
                torch.nn.utils.clip_grad_norm_([p for p in model.parameters() if p.requires_grad], cfg.grad_clip)
            optimizer.step()
            step += 1
            bar.update(1)
            if is_main and (step % cfg.log_every == 0 or step == total_steps):
                record = {"step": step, "epoch": epoch, "lr": lr, "loss": float(loss.detach()),
                          **{k: float(v.detach()) for k, v in terms.items()},
                          "time_s": round(time.monotonic() - t_start, 3)}
                bar.set_postfix(loss=f"{record['loss']:.4f}")
                with log_path.open("a") as f:
                    f.write(json.dumps(record) + "\n")
            out_of_time = cfg.max_minutes is not None and time.monotonic() - t_start > 60 * cfg.max_minutes
            if distributed:  # every rank must stop at the same step
                flag = torch.tensor([float(out_of_time)], device=device)
                dist.all_reduce(flag, op=dist.ReduceOp.MAX)
                out_of_time = bool(flag.item())
            if step >= total_steps or out_of_time:
                stop = True
                break
            if is_main and cfg.checkpoint_minutes and time.monotonic() - last_save > 60 * cfg.checkpoint_minutes:
                save_last(epoch)  # mid-epoch: a resume replays this epoch's order from its start
        done_epoch = epoch + (0 if stop and step % steps_per_epoch else 1)
        if is_main and ((epoch + 1) % cfg.checkpoint_every == 0 or stop):
            save_last(done_epoch)
    bar.close()
    final = out_dir / cfg.name
    if is_main:
        path = save_checkpoint(final, model, train_state={"epoch": cfg.epochs, "step": step, "mode": cfg.mode},
                               extra={"train_config": asdict(cfg)})
    else:
        path = final.with_name(final.name + ".safetensors")
    if cfg.replica_checkpoints:
        from safetensors.torch import save_file

        save_file({k: v.detach().cpu().contiguous() for k, v in model.state_dict().items()},
                  str(out_dir / f"replica_{rank}.safetensors"))
    if distributed:
        dist.barrier()
    return path
