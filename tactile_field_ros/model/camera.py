# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Camera conventions of the network: the 16-d OpenLRM camera feature, source-view normalization, rays.

Conventions (written once here, used by the dataset, training and prediction):

* Poses are camera-to-object ``c2w`` 4x4 matrices in the **OpenCV / ROS optical** convention
  (``camera_color_optical_frame``: x right, y down, z forward), in the object's normalized [-1, 1]^3 frame.
* Intrinsics are *normalized*: fx, cx divided by the image width, fy, cy by the height, so a pixel centre
  (u + 0.5) / W, (v + 0.5) / H maps to a ray independently of the rendering resolution (OpenLRM).
* The 16-d camera feature fed to the network is OpenLRM's: the flattened top 3x4 of the c2w in the
  **OpenGL** convention (camera looks down -z; OpenCV c2w @ diag(1, -1, -1, 1)) + (fx, fy, cx, cy) normalized.
* Source-view normalization (OpenLRM): the network always sees the input camera as a canonical camera at
  its own distance d on -y, looking at the origin with z up. The rigid transform ``T = C @ inv(c2w_src)``
  (C = canonical c2w) maps object-frame points into this *network frame*; training applies it to the
  side cameras and to the voxel query points, prediction applies it to the output grid. The ground-truth
  field therefore stays in the object frame and is never resampled.
* Object frame (``network_frame: object``, an option): T is the identity, the triplanes cover the object's
  [-1, 1]^3 box itself and the camera feature carries the source camera's real pose. Every view of an
  object then asks for the same field, where the source frame asks for a differently rotated one per view;
  the pose is known wherever the network runs (the capture's mocap or the robot's calibration).
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

from tactile_field_ros.model.config import NETWORK_FRAMES
from tactile_field_ros.types import ValidationError

OPENCV_TO_OPENGL = np.diag([1.0, -1.0, -1.0, 1.0])


class CameraEmbedder(nn.Module):
    """16-d camera -> Linear -> SiLU -> Linear (OpenLRM ``camera_embedder.mlp.{0,2}``)."""

    def __init__(self, dim: int, raw_dim: int = 16) -> None:
        super().__init__()
        self.mlp = nn.Sequential(nn.Linear(raw_dim, dim), nn.SiLU(), nn.Linear(dim, dim))

    def forward(self, camera: torch.Tensor) -> torch.Tensor:  # noqa: D102
        return self.mlp(camera)


def _check_pose(c2w: np.ndarray, name: str) -> np.ndarray:
    c2w = np.asarray(c2w, dtype=np.float64)
    if c2w.shape[-2:] != (4, 4):
        raise ValidationError(f"{name}: expected (..., 4, 4) camera-to-object matrices, got {c2w.shape}")
    if not np.all(np.isfinite(c2w)):
        raise ValidationError(f"{name}: contains NaN or inf")
    return c2w


def normalize_intrinsics(k: np.ndarray, width: int, height: int) -> np.ndarray:
    """Pixel intrinsics (..., 3, 3) -> normalized (fx/W, fy/H, cx/W, cy/H) intrinsics (..., 3, 3)."""
    k = np.asarray(k, dtype=np.float64)
    if k.shape[-2:] != (3, 3):
        raise ValidationError(f"intrinsics: expected (..., 3, 3), got {k.shape}")
    if width <= 0 or height <= 0:
        raise ValidationError(f"intrinsics: image size must be positive, got {width}x{height}")
    out = k.copy()
    out[..., 0, :] /= width
    out[..., 1, :] /= height
    return out


def camera_feature(c2w: np.ndarray, intrinsics_norm: np.ndarray) -> np.ndarray:
    """OpenLRM's 16-d source camera: OpenGL c2w[:3, :4] flattened + (fx, fy, cx, cy) normalized."""
    c2w = _check_pose(c2w, "c2w")
    k = np.asarray(intrinsics_norm, dtype=np.float64)
    gl = c2w @ OPENCV_TO_OPENGL
    extr = gl[..., :3, :4].reshape(*gl.shape[:-2], 12)
    intr = np.stack([k[..., 0, 0], k[..., 1, 1], k[..., 0, 2], k[..., 1, 2]], axis=-1)
    return np.concatenate([extr, intr], axis=-1).astype(np.float32)


def canonical_c2w(distance: float) -> np.ndarray:
    """OpenLRM's canonical source camera at ``distance`` on -y looking at the origin, z up (OpenCV c2w)."""
    gl = np.array([[1, 0, 0, 0], [0, 0, -1, -distance], [0, 1, 0, 0], [0, 0, 0, 1]], dtype=np.float64)
    return gl @ OPENCV_TO_OPENGL  # OPENCV_TO_OPENGL is its own inverse


def source_normalization(c2w_src: np.ndarray) -> np.ndarray:
    """Rigid transform T (4x4) from the object frame to the network frame of this source view."""
    c2w_src = _check_pose(c2w_src, "source c2w")
    distance = float(np.linalg.norm(c2w_src[:3, 3]))
    if distance < 1e-6:
        raise ValidationError("source c2w: the camera sits at the object origin; cannot normalize")
    return canonical_c2w(distance) @ np.linalg.inv(c2w_src)


def object_to_network(c2w_src: np.ndarray, network_frame: str) -> np.ndarray:
    """The 4x4 transform from the object frame to the network frame ``network_frame`` of this source view."""
    if network_frame == "object":
        _check_pose(c2w_src, "source c2w")
        return np.eye(4)
    if network_frame == "source":
        return source_normalization(c2w_src)
    raise ValidationError(f"network_frame: expected one of {NETWORK_FRAMES}, got {network_frame!r}")


def pixel_rays(c2w: torch.Tensor, intrinsics_norm: torch.Tensor, resolution: int, top: int, left: int,
               size: int) -> tuple[torch.Tensor, torch.Tensor]:
    """Rays (origins, unit directions), each (N, size*size, 3), of a size x size crop at (top, left).

    The view is imagined at ``resolution`` x ``resolution`` pixels; pixel centres are
    ((u + 0.5) / resolution, (v + 0.5) / resolution) in normalized image coordinates.
    """
    device, dtype = c2w.device, c2w.dtype
    v, u = torch.meshgrid(torch.arange(top, top + size, device=device, dtype=dtype),
                          torch.arange(left, left + size, device=device, dtype=dtype), indexing="ij")
    x = (u.reshape(-1) + 0.5) / resolution
    y = (v.reshape(-1) + 0.5) / resolution
    fx, fy = intrinsics_norm[:, 0, 0, None], intrinsics_norm[:, 1, 1, None]
    cx, cy = intrinsics_norm[:, 0, 2, None], intrinsics_norm[:, 1, 2, None]
    d_cam = torch.stack([(x[None] - cx) / fx, (y[None] - cy) / fy, torch.ones_like(cx.expand(-1, x.numel()))],
                        dim=-1)
    d = torch.einsum("nij,nrj->nri", c2w[:, :3, :3], d_cam)
    d = d / d.norm(dim=-1, keepdim=True)
    o = c2w[:, None, :3, 3].expand_as(d)
    return o, d
