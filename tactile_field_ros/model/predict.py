# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Image -> predicted tactile field on a grid (the predictor node and the evaluation call this).

The network works in the source-normalized frame (``camera.py``). Given the source camera pose in the
object frame, the output grid is laid out in the object frame and each voxel centre is mapped into the
network frame before the query, so the field comes back in the same frame as the ground truth. Without a
pose, the grid is the network frame itself (view-aligned, as LRM outputs).
"""

from __future__ import annotations

import time
from dataclasses import dataclass, field

import numpy as np
import torch

from tactile_field_ros.kinds import KINDS
from tactile_field_ros.model.camera import (
    camera_feature,
    canonical_c2w,
    normalize_intrinsics,
    object_to_network,
)
from tactile_field_ros.model.network import TactileLRM
from tactile_field_ros.model.voxel_sampling import grid_points
from tactile_field_ros.types import ValidationError


@dataclass(frozen=True)
class SourceCamera:
    """The input camera: OpenCV c2w (4x4) in the object frame and pixel intrinsics of the image."""

    c2w: np.ndarray
    intrinsics: np.ndarray
    width: int
    height: int

    def network_inputs(self, network_frame: str = "source") -> tuple[np.ndarray, np.ndarray]:
        """(normalized 16-d camera feature, object -> network frame transform) for the model's frame."""
        t = object_to_network(np.asarray(self.c2w, dtype=np.float64), network_frame)
        k = normalize_intrinsics(self.intrinsics, self.width, self.height)
        return camera_feature(t @ np.asarray(self.c2w, dtype=np.float64), k), t


def default_camera_feature(distance: float = 2.0, focal: float = 0.75) -> np.ndarray:
    """OpenLRM's inference camera: canonical pose at ``distance``, normalized focal ``focal``, centre 0.5."""
    k = np.array([[focal, 0, 0.5], [0, focal, 0.5], [0, 0, 1]])
    return camera_feature(canonical_c2w(distance), k)


@dataclass
class PredictTimings:
    """Seconds spent per stage of one prediction."""

    encoder_s: float = 0.0
    transformer_s: float = 0.0
    field_s: float = 0.0
    extra: dict[str, float] = field(default_factory=dict)

    @property
    def total_s(self) -> float:
        """Sum of the stages."""
        return self.encoder_s + self.transformer_s + self.field_s


def _moved_grid(shape: tuple[int, int, int], transform: np.ndarray) -> np.ndarray:
    """Object-frame voxel centres mapped into the network frame, (D*H*W, 3) float32."""
    pts = grid_points(shape)
    return (pts @ transform[:3, :3].T.astype(np.float32) + transform[:3, 3].astype(np.float32)).astype(np.float32)


def _as_image_tensor(image: np.ndarray | torch.Tensor) -> torch.Tensor:
    img = torch.as_tensor(np.asarray(image)) if not isinstance(image, torch.Tensor) else image
    if img.dim() != 3:
        raise ValidationError(f"image: expected (H, W, 3) or (3, H, W), got shape {tuple(img.shape)}")
    if img.shape[0] != 3 and img.shape[-1] == 3:
        img = img.permute(2, 0, 1)
    if img.shape[0] != 3:
        raise ValidationError(f"image: expected 3 colour channels, got shape {tuple(img.shape)}")
    if img.dtype == torch.uint8:
        return img.float() / 255.0
    return img.float()


def _sync(device: torch.device) -> None:
    if device.type == "cuda":
        torch.cuda.synchronize(device)


@torch.no_grad()
def predict_field(model: TactileLRM, image: np.ndarray | torch.Tensor,
                  camera: SourceCamera | np.ndarray | None = None, grid_shape: tuple[int, int, int] = (100, 100, 100),
                  *, chunk: int = 262_144, timings: PredictTimings | None = None, exact: bool = True) -> np.ndarray:
    """Predicted tactile field (D, H, W) float32 on the paper's grid over [-1, 1]^3.

    ``image``: (H, W, 3) or (3, H, W), uint8 or float in [0, 1]. ``camera``: a :class:`SourceCamera` (grid in
    the object frame), a normalized 16-d camera feature (grid in the network frame) or None (OpenLRM's
    default camera, network frame). On the network-frame grid the field is computed exactly with the
    separable triplane evaluation (``triplane.raw_sigma_on_grid``). In the object frame the rotated voxel
    centres are queried point by point in chunks of ``chunk`` (``exact=True``), or the network-frame grid is
    computed and trilinearly resampled at them (``exact=False``: about 4x faster, interpolation error at the
    grid spacing; voxels that leave the network box are 0 either way).
    """
    if len(grid_shape) != 3 or min(grid_shape) < 1:
        raise ValidationError(f"grid_shape: expected three positive sizes, got {grid_shape}")
    was_training = model.training
    model.eval()
    device = next(model.parameters()).device
    transform = None
    if isinstance(camera, SourceCamera):
        feat, transform = camera.network_inputs(model.config.network_frame)
        if model.config.network_frame == "object":
            transform = None  # the network grid is the object grid: computed exactly, nothing to resample
    elif camera is None:
        feat = default_camera_feature()
    else:
        feat = np.asarray(camera, dtype=np.float32)
        if feat.shape != (16,):
            raise ValidationError(f"camera: expected a (16,) camera feature, got shape {feat.shape}")
    img = _as_image_tensor(image)[None].to(device)
    cam = torch.as_tensor(feat, dtype=torch.float32, device=device)[None]
    t0 = time.perf_counter()
    tokens = model.encode_image(img)
    _sync(device)
    t1 = time.perf_counter()
    planes = model.upsample(model.triplane_tokens(tokens, cam))
    pixels = model.pixel_context(img, tokens, cam)
    _sync(device)
    t2 = time.perf_counter()
    shape = tuple(int(s) for s in grid_shape)
    if transform is None:
        out = model.tactile_field_grid(planes, shape, pixels).float()
    elif not exact:
        net_grid = model.tactile_field_grid(planes, shape, pixels).float()
        pts = torch.from_numpy(_moved_grid(shape, transform)).to(device)
        # grid_sample's (x, y, z) index (W, H, D): our field is (D=x, H=y, W=z), so pass (z, y, x)
        out = torch.nn.functional.grid_sample(net_grid[None, None], pts.flip(-1).reshape(1, 1, 1, -1, 3),
                                              mode="bilinear", padding_mode="zeros", align_corners=False)
        out = out.reshape(shape)
    else:
        pts_t = torch.from_numpy(_moved_grid(shape, transform)).to(device)
        out = torch.empty(pts_t.shape[0], dtype=torch.float32, device=device)
        for s in range(0, pts_t.shape[0], chunk):
            out[s:s + chunk] = model.tactile_field(planes, pts_t[None, s:s + chunk], pixels)[0].float()
    _sync(device)
    t3 = time.perf_counter()
    if timings is not None:
        timings.encoder_s, timings.transformer_s, timings.field_s = t1 - t0, t2 - t1, t3 - t2
    model.train(was_training)
    return out.reshape(grid_shape).cpu().numpy()


@torch.no_grad()
def predict_kind(model: TactileLRM, image: np.ndarray | torch.Tensor) -> dict[str, float] | None:
    """The object's kind as the model reads it from ``image``: {kind: probability}, or None without a kind head.

    This is the reading that conditions the model's field (``kind_head.py``), so a wrong kind here explains
    a field at another kind's levels.
    """
    if model.kind_head is None:
        return None
    was_training = model.training
    model.eval()
    device = next(model.parameters()).device
    logits = model.kind_logits(model.encode_image(_as_image_tensor(image)[None].to(device)))
    model.train(was_training)
    return dict(zip(KINDS, logits[0].float().softmax(-1).cpu().tolist(), strict=True))
