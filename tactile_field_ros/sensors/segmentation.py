# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Object segmentation of a live camera image, without learned weights: the predictor's white-background input.

LRM-family networks (and our training renders) see the object on white; a live camera sees it on a
table. Two cues are available on a tracked setup, and both start from the object's box in its own frame
and the camera's pose in that frame (mocap):

* **GrabCut** (:func:`grabcut_mask`): the box's eight corners projected into the image give a convex
  region the object cannot leave. Outside it (grown by a small margin) is sure background; inside it is
  "probably object", and GrabCut's colour models + graph cut decide. It runs on a crop around the region,
  scaled to ``work_px`` on its longer side, so its cost does not grow with the camera's resolution.
* **Depth** (:func:`depth_mask`): an aligned depth image (RealSense ``aligned_depth_to_color``) back-projected
  into the object frame; a pixel is object when its point lies inside the box. The table the object stands
  on lies inside the box too, at the box's floor, so points within ``floor_margin_m`` of the floor are left
  to GrabCut (:func:`depth_grabcut_mask` seeds it with the depth verdicts) instead of guessed.

Everything is numpy in, numpy out (images as (H, W, 3) uint8 RGB, masks as (H, W) bool); no ROS types.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from tactile_field_ros.validation import ValidationError, as_finite_array

#: The background value of the training renders (and of OpenLRM's segmented inputs).
WHITE = 255
#: Side (pixels) of the longer edge of the crop GrabCut works on; see bench/segmentation.py for the trade-off.
DEFAULT_WORK_PX = 256
#: GrabCut iterations (each re-fits the colour models and re-cuts the graph).
DEFAULT_ITERATIONS = 4
#: Sure-background ring: the projected box is grown by this share of its size (pose and box errors).
DEFAULT_BOX_MARGIN = 0.06
#: Depth points this close (m) above the box's floor are ambiguous (object base or table).
DEFAULT_FLOOR_MARGIN_M = 0.006
#: Depth points may stick out of the box by this much (m): depth noise and box tolerance.
DEFAULT_DEPTH_TOLERANCE_M = 0.008
#: 16UC1 depth images are millimetres (REP-118); 0 means no reading.
DEPTH_16U_SCALE_M = 0.001


@dataclass(frozen=True)
class ObjectBox:
    """The object's axis-aligned box in its own frame (metres); its floor ``lo[2]`` is where it stands."""

    lo: np.ndarray
    hi: np.ndarray

    def __post_init__(self) -> None:
        lo = as_finite_array(self.lo, "ObjectBox.lo", shape=(3,))
        hi = as_finite_array(self.hi, "ObjectBox.hi", shape=(3,))
        if np.any(hi <= lo):
            raise ValidationError(f"ObjectBox: max {hi.tolist()} must exceed min {lo.tolist()} on every axis")
        object.__setattr__(self, "lo", lo)
        object.__setattr__(self, "hi", hi)

    def corners(self) -> np.ndarray:
        """The eight corners (8, 3)."""
        idx = np.array([[i >> 2 & 1, i >> 1 & 1, i & 1] for i in range(8)])
        return np.where(idx == 1, self.hi, self.lo)


def _check_camera(camera_in_object: np.ndarray, k: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    c2o = as_finite_array(camera_in_object, "camera_in_object", shape=(4, 4))
    kk = as_finite_array(k, "K", shape=(3, 3))
    if kk[0, 0] <= 0 or kk[1, 1] <= 0:
        raise ValidationError(f"K: focal lengths must be positive, got fx={kk[0, 0]}, fy={kk[1, 1]}")
    return c2o, kk


def project_points(points_obj: np.ndarray, camera_in_object: np.ndarray, k: np.ndarray
                   ) -> tuple[np.ndarray, np.ndarray]:
    """Object-frame points (N, 3) -> pixel coordinates (N, 2) and depth along the optical axis (N,)."""
    c2o, kk = _check_camera(camera_in_object, k)
    rot, pos = c2o[:3, :3], c2o[:3, 3]
    cam = (np.asarray(points_obj, float) - pos) @ rot  # R^T (p - t), row-wise
    z = cam[:, 2]
    with np.errstate(divide="ignore", invalid="ignore"):
        uv = np.stack([kk[0, 0] * cam[:, 0] / z + kk[0, 2], kk[1, 1] * cam[:, 1] / z + kk[1, 2]], axis=1)
    return uv, z


def box_prior(box: ObjectBox, camera_in_object: np.ndarray, k: np.ndarray, width: int, height: int,
              margin: float = DEFAULT_BOX_MARGIN) -> np.ndarray | None:
    """The image region (H, W) bool that the projected box covers, grown by ``margin`` of its size.

    None when the box is not wholly in front of the camera (a corner behind it has no projection) or
    projects outside the image: no prior to segment with.
    """
    import cv2

    uv, z = project_points(box.corners(), camera_in_object, k)
    if np.any(z <= 1e-6):
        return None
    hull = cv2.convexHull(uv.astype(np.float32)).reshape(-1, 2)
    centre = hull.mean(axis=0)
    extent = float(np.max(hull.max(axis=0) - hull.min(axis=0)))
    grown = hull + (hull - centre) / max(np.linalg.norm(hull - centre, axis=1).max(), 1e-9) * margin * extent
    mask = np.zeros((height, width), np.uint8)
    cv2.fillConvexPoly(mask, np.round(grown * 16).astype(np.int32), 1, lineType=cv2.LINE_8, shift=4)
    return mask.astype(bool) if mask.any() else None


def _crop_of(region: np.ndarray, pad: float) -> tuple[slice, slice]:
    """The bounding rectangle of a region, padded by ``pad`` of its size on each side and clipped."""
    rows, cols = np.flatnonzero(region.any(axis=1)), np.flatnonzero(region.any(axis=0))
    h, w = region.shape
    r0, r1, c0, c1 = rows[0], rows[-1] + 1, cols[0], cols[-1] + 1
    pr, pc = int(np.ceil(pad * (r1 - r0))) + 2, int(np.ceil(pad * (c1 - c0))) + 2
    return slice(max(r0 - pr, 0), min(r1 + pr, h)), slice(max(c0 - pc, 0), min(c1 + pc, w))


def grabcut_seeded(rgb: np.ndarray, seeds: np.ndarray, *, work_px: int = DEFAULT_WORK_PX,
                   iterations: int = DEFAULT_ITERATIONS) -> np.ndarray:
    """GrabCut from a seed label image (cv2.GC_BGD / GC_FGD / GC_PR_BGD / GC_PR_FGD per pixel) -> object mask.

    Works on the crop around every pixel that is not sure background (padded so the background model
    sees the object's surroundings), scaled to ``work_px`` on its longer side; pixels outside the crop
    are background.
    """
    import cv2

    image = _check_rgb(rgb)
    if seeds.shape != image.shape[:2]:
        raise ValidationError(f"seeds: shape {seeds.shape} does not match the image's {image.shape[:2]}")
    if work_px < 16:
        raise ValidationError(f"work_px: must be >= 16, got {work_px}")
    out = np.zeros(image.shape[:2], bool)
    candidate = seeds != cv2.GC_BGD
    if not candidate.any():
        return out
    rs, cs = _crop_of(candidate, 0.25)
    crop, crop_seeds = image[rs, cs], seeds[rs, cs]
    ch, cw = crop.shape[:2]
    scale = min(1.0, work_px / max(ch, cw))
    size = (max(int(round(cw * scale)), 1), max(int(round(ch * scale)), 1))
    small = cv2.resize(crop, size, interpolation=cv2.INTER_AREA) if scale < 1.0 else crop
    small_seeds = cv2.resize(crop_seeds, size, interpolation=cv2.INTER_NEAREST) if scale < 1.0 else crop_seeds
    labels = np.ascontiguousarray(small_seeds, dtype=np.uint8)
    probable = (labels == cv2.GC_PR_FGD) | (labels == cv2.GC_FGD)
    if not probable.any() or probable.all():
        return out  # GrabCut needs both a foreground and a background sample
    bgd, fgd = np.zeros((1, 65), np.float64), np.zeros((1, 65), np.float64)
    bgr = np.ascontiguousarray(small[:, :, ::-1])
    cv2.grabCut(bgr, labels, None, bgd, fgd, iterations, cv2.GC_INIT_WITH_MASK)
    fg = ((labels == cv2.GC_FGD) | (labels == cv2.GC_PR_FGD)).astype(np.float32)
    if scale < 1.0:
        fg = cv2.resize(fg, (cw, ch), interpolation=cv2.INTER_LINEAR)
    # sure labels hold at full resolution, whatever the scaled cut made of them
    out[rs, cs] = ((fg >= 0.5) & (crop_seeds != cv2.GC_BGD)) | (crop_seeds == cv2.GC_FGD)
    return out


def grabcut_mask(rgb: np.ndarray, box: ObjectBox, camera_in_object: np.ndarray, k: np.ndarray, *,
                 margin: float = DEFAULT_BOX_MARGIN, work_px: int = DEFAULT_WORK_PX,
                 iterations: int = DEFAULT_ITERATIONS) -> np.ndarray | None:
    """The object's mask from colour alone, with the projected box as GrabCut's prior; None without a prior."""
    import cv2

    image = _check_rgb(rgb)
    prior = box_prior(box, camera_in_object, k, image.shape[1], image.shape[0], margin)
    if prior is None:
        return None
    seeds = np.where(prior, cv2.GC_PR_FGD, cv2.GC_BGD).astype(np.uint8)
    return grabcut_seeded(image, seeds, work_px=work_px, iterations=iterations)


def depth_in_metres(depth: np.ndarray) -> np.ndarray:
    """A depth image as float metres with NaN where there is no reading (16UC1 mm or 32FC1 m, REP-118)."""
    d = np.asarray(depth)
    if d.ndim != 2:
        raise ValidationError(f"depth: expected an (H, W) image, got shape {d.shape}")
    if d.dtype == np.uint16:
        m = d.astype(np.float32) * np.float32(DEPTH_16U_SCALE_M)
        m[d == 0] = np.nan
        return m
    if d.dtype == np.float32:
        m = d.copy()
        m[~np.isfinite(m) | (m <= 0)] = np.nan
        return m
    raise ValidationError(f"depth: expected uint16 (mm) or float32 (m), got {d.dtype}")


def depth_labels(depth: np.ndarray, box: ObjectBox, camera_in_object: np.ndarray, k: np.ndarray, *,
                 tolerance_m: float = DEFAULT_DEPTH_TOLERANCE_M, floor_margin_m: float = DEFAULT_FLOOR_MARGIN_M
                 ) -> np.ndarray:
    """Per-pixel verdicts of an aligned depth image: 1 object, 0 background, -1 unknown (no reading or floor)."""
    c2o, kk = _check_camera(camera_in_object, k)
    z = depth_in_metres(depth)
    h, w = z.shape
    v, u = np.mgrid[0:h, 0:w].astype(np.float32)
    cam = np.stack([(u - kk[0, 2]) / kk[0, 0] * z, (v - kk[1, 2]) / kk[1, 1] * z, z], axis=-1)
    pts = cam @ c2o[:3, :3].T.astype(np.float32) + c2o[:3, 3].astype(np.float32)
    valid = np.isfinite(z)
    inside = valid & np.all((pts >= box.lo - tolerance_m) & (pts <= box.hi + tolerance_m), axis=-1)
    floor = inside & (pts[..., 2] < box.lo[2] + floor_margin_m)
    labels = np.where(inside, 1, 0).astype(np.int8)
    labels[floor | ~valid] = -1
    return labels


def depth_mask(depth: np.ndarray, box: ObjectBox, camera_in_object: np.ndarray, k: np.ndarray, *,
               tolerance_m: float = DEFAULT_DEPTH_TOLERANCE_M, floor_margin_m: float = DEFAULT_FLOOR_MARGIN_M
               ) -> np.ndarray:
    """The object's mask from depth alone: points inside the box, above its floor band."""
    return depth_labels(depth, box, camera_in_object, k, tolerance_m=tolerance_m,
                        floor_margin_m=floor_margin_m) == 1


def depth_grabcut_mask(rgb: np.ndarray, depth: np.ndarray, box: ObjectBox, camera_in_object: np.ndarray,
                       k: np.ndarray, *, margin: float = DEFAULT_BOX_MARGIN, work_px: int = DEFAULT_WORK_PX,
                       iterations: int = DEFAULT_ITERATIONS, tolerance_m: float = DEFAULT_DEPTH_TOLERANCE_M,
                       floor_margin_m: float = DEFAULT_FLOOR_MARGIN_M) -> np.ndarray | None:
    """The object's mask from depth verdicts as GrabCut seeds, inside the projected box; None without a prior.

    Depth decides where it can (inside the box: sure object; outside: sure background), colour decides
    the rest: pixels without a reading and the floor band. (Letting colour also decide a seam along the
    depth verdicts' edges scored worse on blurred renders: 0.962 against 0.983 mean IoU, bench/segmentation.py.)
    """
    import cv2

    image = _check_rgb(rgb)
    prior = box_prior(box, camera_in_object, k, image.shape[1], image.shape[0], margin)
    if prior is None:
        return None
    labels = depth_labels(depth, box, camera_in_object, k, tolerance_m=tolerance_m, floor_margin_m=floor_margin_m)
    if labels.shape != image.shape[:2]:
        raise ValidationError(f"depth: shape {labels.shape} is not the colour image's {image.shape[:2]} "
                              "(needs depth aligned to colour)")
    seeds = np.full(labels.shape, cv2.GC_PR_FGD, np.uint8)
    seeds[labels == 1] = cv2.GC_FGD
    seeds[labels == 0] = cv2.GC_BGD
    seeds[~prior] = cv2.GC_BGD
    return grabcut_seeded(image, seeds, work_px=work_px, iterations=iterations)


def whiten(rgb: np.ndarray, mask: np.ndarray) -> np.ndarray:
    """A copy of ``rgb`` with every pixel off the object white, as the training renders are."""
    image = _check_rgb(rgb)
    if mask.shape != image.shape[:2]:
        raise ValidationError(f"mask: shape {mask.shape} does not match the image's {image.shape[:2]}")
    out = image.copy()
    out[~mask.astype(bool)] = WHITE
    return out


def mask_iou(a: np.ndarray, b: np.ndarray) -> float:
    """Intersection over union of two masks (1.0 when both are empty)."""
    a, b = np.asarray(a, bool), np.asarray(b, bool)
    union = np.count_nonzero(a | b)
    return 1.0 if union == 0 else np.count_nonzero(a & b) / union


def _check_rgb(rgb: np.ndarray) -> np.ndarray:
    image = np.asarray(rgb)
    if image.dtype != np.uint8 or image.ndim != 3 or image.shape[2] != 3:
        raise ValidationError(f"rgb: expected an (H, W, 3) uint8 image, got {image.dtype} {image.shape}")
    return np.ascontiguousarray(image)
