# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Learned pressure estimator: training the small FEATS-style U-Net, and running it.

Trained on (image, true pressure) pairs from the simulator; saved as ``NAME.safetensors`` (weights)
plus ``NAME.json`` (architecture, input normalisation, how it was trained), never as a pickle.
Like FEATS it needs no reference frame: the raw image, averaged to 80x60 (``input_shrink`` 4) and normalised with the
training set's per-channel mean and spread, goes straight in.
"""

from __future__ import annotations

import json
import os
import time
from collections.abc import Callable
from dataclasses import asdict, dataclass, field
from pathlib import Path

import numpy as np
import torch
from safetensors import SafetensorError
from safetensors.torch import load_file, save_file
from torch.nn import functional as F  # noqa: N812

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.sensors.image_input import tactile_rgb
from tactile_field_ros.sensors.unet import FeatsUNet
from tactile_field_ros.types import ImageFrame, PressureMap, ValidationError
from tactile_field_ros.validation import json_object

ARCH = "feats_unet_small"


@dataclass(frozen=True)
class UNetConfig:
    """What is needed to rebuild and feed the network (stored as the JSON beside the weights)."""

    channels: tuple[int, int, int, int] = (8, 16, 32, 64)
    input_shrink: int = 4
    mean: tuple[float, float, float] = (128.0, 128.0, 128.0)
    std: tuple[float, float, float] = (32.0, 32.0, 32.0)
    arch: str = ARCH
    training: dict = field(default_factory=dict)

    def to_json(self) -> str:
        """JSON text of the config."""
        return json.dumps(asdict(self), indent=2, sort_keys=True)

    @classmethod
    def from_dict(cls, d: dict, source: str) -> UNetConfig:
        """Config from parsed JSON, refusing an unknown architecture."""
        if d.get("arch") != ARCH:
            raise ValidationError(f"{source}: arch is {d.get('arch')!r}, expected {ARCH!r}")
        try:
            return cls(tuple(int(c) for c in d["channels"]), int(d["input_shrink"]),
                       tuple(float(v) for v in d["mean"]), tuple(float(v) for v in d["std"]), ARCH,
                       dict(d.get("training", {})))
        except (KeyError, TypeError, ValueError) as exc:
            raise ValidationError(f"{source}: bad U-Net config: {exc}") from exc


def network_input(rgb: np.ndarray, cfg: UNetConfig) -> torch.Tensor:
    """(N, 240, 320, 3) or (240, 320, 3) uint8 RGB -> (N, 3, 240/s, 320/s) normalised float32 tensor."""
    arr = np.asarray(rgb)
    if arr.ndim == 3:
        arr = arr[None]
    n, h, w, _ = arr.shape
    s = cfg.input_shrink
    out = np.empty((n, 3, h // s, w // s), np.float32)
    mean = np.asarray(cfg.mean, np.float32)
    inv_std = 1.0 / np.asarray(cfg.std, np.float32)
    for lo in range(0, n, 256):  # chunks keep the float copy of a big training set small
        part = arr[lo:lo + 256]
        small = part.reshape(part.shape[0], h // s, s, w // s, s, 3).mean(axis=(2, 4), dtype=np.float32)
        out[lo:lo + 256] = ((small - mean) * inv_std).transpose(0, 3, 1, 2)
    return torch.from_numpy(out)


def config_path(weights: str | os.PathLike[str]) -> Path:
    """The JSON config that goes with a weights file."""
    return Path(weights).with_suffix(".json")


def save_model(model: FeatsUNet, cfg: UNetConfig, path: str | os.PathLike[str]) -> Path:
    """Write ``path`` (.safetensors) and its .json config."""
    path = Path(path)
    if path.suffix != ".safetensors":
        raise ValueError(f"weights file {path}: use the .safetensors suffix")
    path.parent.mkdir(parents=True, exist_ok=True)
    state = {k: v.detach().cpu().contiguous() for k, v in model.state_dict().items()}
    save_file(state, str(path), metadata={"arch": ARCH})
    config_path(path).write_text(cfg.to_json() + "\n")
    return path


def load_model(path: str | os.PathLike[str]) -> tuple[FeatsUNet, UNetConfig]:
    """Rebuild the network and its config from a weights file and the JSON beside it."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"U-Net weights {path}: no such file (train one with `tactile-field train-pressure`)")
    cpath = config_path(path)
    if not cpath.is_file():
        raise FileNotFoundError(f"U-Net weights {path}: its config {cpath} is missing")
    cfg = UNetConfig.from_dict(json_object(cpath.read_text(encoding="utf-8", errors="replace"), str(cpath)),
                               str(cpath))
    model = FeatsUNet(cfg.channels)
    try:
        state = load_file(str(path), device="cpu")
    except SafetensorError as exc:  # a damaged file; anything else (a bug, an OSError) is not hidden
        raise ValidationError(f"U-Net weights {path}: not a valid safetensors file: {exc}") from exc
    try:
        model.load_state_dict(state)
    except RuntimeError as exc:
        raise ValidationError(f"U-Net weights {path}: do not fit the architecture in {cpath}: {exc}") from exc
    model.eval()
    return model, cfg


class LearnedPressureEstimator:
    """Implements ``estimate(image) -> PressureMap`` with a trained :class:`FeatsUNet`."""

    def __init__(self, model: FeatsUNet, cfg: UNetConfig) -> None:
        self.model = model.eval()
        self.cfg = cfg

    @classmethod
    def from_file(cls, path: str | os.PathLike[str]) -> LearnedPressureEstimator:
        """Load weights + config (see :func:`load_model`)."""
        return cls(*load_model(path))

    @torch.no_grad()
    def estimate_batch(self, rgb: np.ndarray) -> np.ndarray:
        """(N, 24, 32) float32 s in [0, 1] for (N, 240, 320, 3) uint8 RGB frames."""
        out = self.model(network_input(rgb, self.cfg))[:, 0]
        return out.clamp_(0.0, 1.0).numpy().astype(np.float32)

    def estimate_array(self, rgb: np.ndarray) -> np.ndarray:
        """(24, 32) float32 s in [0, 1] for one (240, 320, 3) uint8 RGB frame."""
        return self.estimate_batch(rgb[None])[0]

    def estimate(self, image: ImageFrame) -> PressureMap:
        """The pressure map of one tactile image, with the image's stamp and frame."""
        rgb = tactile_rgb(image)
        return PressureMap(image.stamp, image.frame_id, self.estimate_array(rgb))


@dataclass(frozen=True)
class TrainSettings:
    """Optimisation settings for :func:`train_unet`."""

    steps: int = 600
    batch_size: int = 16
    lr: float = 3e-3
    weight_decay: float = 1e-4
    seed: int = 0
    max_seconds: float | None = None
    channels: tuple[int, int, int, int] = (8, 16, 32, 64)
    input_shrink: int = 4


def _learning_rate(peak: float, done: float, warmup: float = 0.1) -> float:
    """Linear warm-up to ``peak`` over the first ``warmup`` of training, then cosine decay to 2% of it."""
    if done < warmup:
        return peak * (0.1 + 0.9 * done / warmup)
    t = (done - warmup) / (1.0 - warmup)
    return peak * (0.02 + 0.98 * 0.5 * (1.0 + np.cos(np.pi * min(t, 1.0))))


def _loss(pred: torch.Tensor, target: torch.Tensor) -> torch.Tensor:
    """MSE plus L1: MSE drives the large pressures, L1 keeps the many near-zero cells at zero."""
    return F.mse_loss(pred, target) + 0.1 * F.l1_loss(pred, target)


def train_unet(images: np.ndarray, truth: np.ndarray, settings: TrainSettings | None = None,
               progress: Callable[[int, float], None] | None = None) -> tuple[FeatsUNet, UNetConfig, list[float]]:
    """Train a U-Net on (N, 240, 320, 3) uint8 images and (N, 24, 32) targets in [0, 1].

    Returns the model (eval mode), its config (normalisation from these images) and the loss per
    step. Stops after ``steps`` or ``max_seconds``; ``progress(step, loss)`` is called each step.
    """
    st = settings or TrainSettings()
    images = np.asarray(images)
    truth = np.asarray(truth, dtype=np.float32)
    if images.ndim != 4 or images.shape[1:] != (mini.IMAGE_HEIGHT, mini.IMAGE_WIDTH, 3) or images.dtype != np.uint8:
        raise ValidationError(f"train_unet images: expected (N, {mini.IMAGE_HEIGHT}, {mini.IMAGE_WIDTH}, 3) uint8, "
                              f"got {images.dtype} {images.shape}")
    if truth.shape != (images.shape[0], mini.GRID_ROWS, mini.GRID_COLS):
        raise ValidationError(f"train_unet truth: expected ({images.shape[0]}, {mini.GRID_ROWS}, {mini.GRID_COLS}), "
                              f"got {truth.shape}")
    torch.manual_seed(st.seed)
    rng = np.random.default_rng(st.seed)
    sample = images[rng.choice(images.shape[0], size=min(256, images.shape[0]), replace=False)]
    mean = tuple(float(v) for v in sample.reshape(-1, 3).mean(axis=0))
    std = tuple(float(max(v, 1.0)) for v in sample.reshape(-1, 3).std(axis=0))
    cfg = UNetConfig(tuple(st.channels), st.input_shrink, mean, std)
    x_all = network_input(images, cfg)
    y_all = torch.from_numpy(truth[:, None])
    model = FeatsUNet(cfg.channels)
    opt = torch.optim.AdamW(model.parameters(), lr=st.lr, weight_decay=st.weight_decay)
    losses: list[float] = []
    start = time.monotonic()
    model.train()
    for step in range(st.steps):
        # warm-up then cosine decay over whichever runs out first, the steps or the time budget
        done = step / max(st.steps, 1)
        if st.max_seconds is not None:
            done = max(done, (time.monotonic() - start) / st.max_seconds)
        if done >= 1.0:
            break
        for group in opt.param_groups:
            group["lr"] = _learning_rate(st.lr, done)
        idx = torch.from_numpy(rng.choice(x_all.shape[0], size=min(st.batch_size, x_all.shape[0]), replace=False))
        loss = _loss(model(x_all[idx]), y_all[idx])
        opt.zero_grad(set_to_none=True)
        loss.backward()
        opt.step()
        losses.append(loss.item())
        if progress is not None:
            progress(step, losses[-1])
    model.eval()
    training = {"steps_run": len(losses), "final_loss": losses[-1] if losses else None,
                "seconds": time.monotonic() - start, "frames": int(images.shape[0]), **asdict(st)}
    return model, UNetConfig(cfg.channels, cfg.input_shrink, mean, std, ARCH, training), losses
