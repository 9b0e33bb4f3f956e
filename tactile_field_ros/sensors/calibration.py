# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""GelSight calibration: fitting it from ball presses, and storing it as one safetensors file.

A calibration holds everything the classical estimator needs besides the image: the no-contact
reference frame, the colour -> gradient table, the noise-derived thresholds, the gel's Winkler
modulus (pressure per metre of indentation) and P_max (paper eq. 3). It is fitted from a session of
presses with a rigid ball of known radius:

1. reference = per-pixel median of the no-contact frames; their spread gives the contact threshold;
2. each press: find the contact circle, pair every pixel's colour change with the true slope of the
   sphere cap (pixels near the rim, where blur mixes inside and outside, are left out), and pixels
   well outside with slope 0;
3. the gradient table is the per-bin mean of those pairs;
4. with the table, reconstruct each press's indentation; the modulus is the least-squares ratio of
   the load-cell forces to the indented volumes, so the estimated force matches the measured one
   (a local Winkler model; for a real gel it absorbs the thickness and E*).

The file is safetensors (arrays) with the scalar settings and a fit report as JSON in its metadata:
no pickles.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
from safetensors import SafetensorError, safe_open
from safetensors.numpy import load_file, save_file

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.sensors.contact_circle import detect_contact_circle, sphere_cap_gradients
from tactile_field_ros.sensors.gradient_lut import GradientLUT
from tactile_field_ros.sensors.height import HeightReconstructor
from tactile_field_ros.sensors.image_input import check_rgb_array
from tactile_field_ros.sensors.reference import reference_from_frames
from tactile_field_ros.types import ValidationError
from tactile_field_ros.validation import json_object

FORMAT = "tactile_field_ros.gelsight_calibration"
VERSION = 1


@dataclass(frozen=True)
class FitSettings:
    """Knobs of the calibration fit (defaults suit the Mini at 320x240)."""

    shrink_factor: int = 2
    blur_px: float = 1.0
    lut_bins: int = 64
    lut_lo: float = -128.0
    lut_step: float = 4.0
    min_contact_threshold: float = 4.0
    threshold_over_noise: float = 3.0
    inner_fraction: float = 0.9  # pixels with r < this * a are paired with the cap slope
    outer_fraction: float = 1.3  # pixels with r > this * a are paired with slope 0
    floor_over_noise: float = 2.0
    min_height_floor_m: float = 5e-6
    keep_depth_m: float = 4e-5  # deeper than this counts as contact even outside a colour outline


@dataclass(frozen=True)
class GelSightCalibration:
    """A fitted calibration (see the module docstring); ``report`` says how well the fit went."""

    reference: np.ndarray
    lut: GradientLUT
    shrink_factor: int
    blur_px: float
    contact_threshold: float
    height_floor_m: float
    winkler_modulus_pa_per_m: float
    p_max_pa: float
    ball_radius_m: float
    keep_depth_m: float = 4e-5
    report: dict = field(default_factory=dict)

    def __post_init__(self) -> None:
        ref = np.asarray(self.reference, dtype=np.float32)
        if ref.shape != (mini.IMAGE_HEIGHT, mini.IMAGE_WIDTH, 3):
            raise ValidationError(f"GelSightCalibration.reference: expected "
                                  f"({mini.IMAGE_HEIGHT}, {mini.IMAGE_WIDTH}, 3), got {ref.shape}")
        object.__setattr__(self, "reference", ref)
        for name in ("winkler_modulus_pa_per_m", "p_max_pa", "ball_radius_m"):
            value = getattr(self, name)
            if not (np.isfinite(value) and value > 0):
                raise ValidationError(f"GelSightCalibration.{name}: must be a positive number, got {value}")

    def reconstructor(self) -> HeightReconstructor:
        """The image -> indentation pipeline this calibration defines."""
        return HeightReconstructor(self.reference, self.lut, self.shrink_factor, self.blur_px,
                                   self.contact_threshold, self.height_floor_m, self.keep_depth_m)

    def settings(self) -> dict:
        """The scalar part, JSON-ready."""
        return {"shrink_factor": self.shrink_factor, "blur_px": self.blur_px,
                "contact_threshold": self.contact_threshold, "height_floor_m": self.height_floor_m,
                "winkler_modulus_pa_per_m": self.winkler_modulus_pa_per_m, "p_max_pa": self.p_max_pa,
                "ball_radius_m": self.ball_radius_m,
                "keep_depth_m": self.keep_depth_m, "lut_lo": self.lut.lo, "lut_step": self.lut.step}

    def save(self, path: str | os.PathLike[str]) -> Path:
        """Write the calibration as a .safetensors file (arrays + JSON metadata)."""
        path = Path(path)
        if path.suffix != ".safetensors":
            raise ValueError(f"calibration file {path}: use the .safetensors suffix")
        path.parent.mkdir(parents=True, exist_ok=True)
        tensors = {"reference": self.reference, "lut_table": self.lut.table,
                   "lut_counts": self.lut.counts.astype(np.int64)}
        meta = {"format": FORMAT, "version": str(VERSION), "settings": json.dumps(self.settings()),
                "report": json.dumps(self.report)}
        save_file(tensors, str(path), metadata=meta)
        return path

    @classmethod
    def load(cls, path: str | os.PathLike[str]) -> GelSightCalibration:
        """Read a file written by :meth:`save`; refuses anything else with a message naming the file."""
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"GelSight calibration {path}: no such file (build one with "
                                    f"`tactile-field calibrate-gelsight`)")
        try:
            with safe_open(str(path), framework="numpy") as f:
                meta = f.metadata() or {}
            tensors = load_file(str(path))
        except SafetensorError as exc:  # a damaged file; anything else (a bug, an OSError) is not hidden
            raise ValidationError(f"GelSight calibration {path}: not a valid safetensors file: {exc}") from exc
        if meta.get("format") != FORMAT:
            raise ValidationError(f"GelSight calibration {path}: metadata format is {meta.get('format')!r}, "
                                  f"expected {FORMAT!r}")
        if meta.get("version") != str(VERSION):
            raise ValidationError(f"GelSight calibration {path}: version {meta.get('version')}, expected {VERSION}")
        missing = {"reference", "lut_table", "lut_counts"} - set(tensors)
        if missing:
            raise ValidationError(f"GelSight calibration {path}: missing arrays {sorted(missing)}")
        s = _settings(path, meta)
        lut = GradientLUT(tensors["lut_table"], tensors["lut_counts"], float(s["lut_lo"]), float(s["lut_step"]))
        return cls(tensors["reference"], lut, int(s["shrink_factor"]), float(s["blur_px"]),
                   float(s["contact_threshold"]), float(s["height_floor_m"]), float(s["winkler_modulus_pa_per_m"]),
                   float(s["p_max_pa"]), float(s["ball_radius_m"]), float(s.get("keep_depth_m", 4e-5)),
                   json_object(meta.get("report", "{}"), f"GelSight calibration {path}: metadata 'report'"))


#: The numbers a calibration file's 'settings' metadata must hold (keep_depth_m is optional).
_SETTINGS_KEYS = ("lut_lo", "lut_step", "shrink_factor", "blur_px", "contact_threshold", "height_floor_m",
                  "winkler_modulus_pa_per_m", "p_max_pa", "ball_radius_m")


def _settings(path: Path, meta: dict[str, str]) -> dict:
    """The 'settings' metadata of a calibration file, checked: a JSON object of finite numbers."""
    where = f"GelSight calibration {path}: metadata 'settings'"
    settings = json_object(meta.get("settings", ""), where)
    for key in (*_SETTINGS_KEYS, *(["keep_depth_m"] if "keep_depth_m" in settings else [])):
        value = settings.get(key)
        if isinstance(value, bool) or not isinstance(value, int | float) or not math.isfinite(value):
            raise ValidationError(f"{where}: {key!r} must be a finite number, got {value!r}")
    return settings


def fit_calibration(reference_frames: Sequence[np.ndarray], press_frames: Sequence[np.ndarray], ball_radius_m: float,
                    p_max_pa: float, press_forces_n: Sequence[float] | None = None,
                    winkler_modulus_pa_per_m: float | None = None,
                    settings: FitSettings | None = None) -> GelSightCalibration:
    """Fit a calibration from no-contact frames and ball-press frames (uint8 RGB, 240x320).

    Give ``press_forces_n`` (one load-cell reading per press frame) to fit the gel modulus, or the
    modulus itself; with both, the forces win and the given modulus is only reported for comparison.
    """
    st = settings or FitSettings()
    h, w = mini.IMAGE_HEIGHT, mini.IMAGE_WIDTH
    if not (np.isfinite(ball_radius_m) and ball_radius_m > 0):
        raise ValidationError(f"ball_radius_m: must be positive, got {ball_radius_m}")
    if not (np.isfinite(p_max_pa) and p_max_pa > 0):
        raise ValidationError(f"p_max_pa: must be positive, got {p_max_pa}")
    refs = [check_rgb_array(f, w, h, f"reference frame {i}") for i, f in enumerate(reference_frames)]
    presses = [check_rgb_array(f, w, h, f"press frame {i}") for i, f in enumerate(press_frames)]
    if not presses:
        raise ValidationError("press frames: a calibration needs at least one ball press, got none")
    if press_forces_n is not None and len(press_forces_n) != len(presses):
        raise ValidationError(f"press_forces_n: {len(press_forces_n)} forces for {len(presses)} press frames")
    if press_forces_n is None and winkler_modulus_pa_per_m is None:
        raise ValidationError("calibration: give press_forces_n (load-cell readings) or winkler_modulus_pa_per_m; "
                              "pressure cannot be scaled without one of them")
    reference = reference_from_frames(refs)

    # 1. noise level of the colour difference -> contact threshold
    empty_lut = GradientLUT(np.zeros((2, 2, 2, 2), np.float32), np.zeros((2, 2, 2), np.int64), 0.0, 1.0)
    probe = HeightReconstructor(reference, empty_lut, st.shrink_factor, st.blur_px, np.inf, 0.0)
    noise = [np.linalg.norm(probe.colour_difference(f), axis=2) for f in refs]
    noise_level = float(np.percentile(np.stack(noise), 99.9))
    threshold = max(st.min_contact_threshold, st.threshold_over_noise * noise_level)

    # 2. pair colour changes with sphere-cap slopes
    diffs, gxs, gys, radii, used = [], [], [], [], []
    for i, frame in enumerate(presses):
        diff = probe.colour_difference(frame)
        change = np.linalg.norm(diff, axis=2)
        circle = detect_contact_circle(change, threshold)
        if circle is None:
            continue
        gx, gy, r_rel = sphere_cap_gradients(probe.shape, circle, ball_radius_m, probe.pixel_m)
        inner = r_rel < st.inner_fraction
        outer = r_rel > st.outer_fraction
        take = inner | outer
        diffs.append(diff[take])
        gxs.append(gx[take])
        gys.append(gy[take])
        radii.append(circle.radius)
        used.append(i)
    if not used:
        raise ValidationError(f"calibration: no contact circle found in any of the {len(presses)} press frames "
                              f"(threshold {threshold:.1f}); are these ball presses against this reference?")
    lut = GradientLUT.fit(np.concatenate(diffs), np.concatenate(gxs), np.concatenate(gys), st.lut_bins, st.lut_lo,
                          st.lut_step)

    # 3. noise floor of the reconstructed height, from the no-contact frames
    recon = HeightReconstructor(reference, lut, st.shrink_factor, st.blur_px, threshold, 0.0, st.keep_depth_m)
    rest = [recon.reconstruct(f).depth_m for f in refs]
    height_noise = float(np.percentile(np.stack(rest), 99.5))
    floor = max(st.min_height_floor_m, st.floor_over_noise * height_noise)
    recon = HeightReconstructor(reference, lut, st.shrink_factor, st.blur_px, threshold, floor, st.keep_depth_m)

    # 4. Winkler modulus so that estimated forces match the load cell
    cell = recon.pixel_m[0] * recon.pixel_m[1]
    volumes = np.array([float(recon.reconstruct(presses[i]).depth_m.sum()) * cell for i in used])
    cap_depth = [ball_radius_m - np.sqrt(max(ball_radius_m**2 - (r * np.sqrt(cell)) ** 2, 0.0)) for r in radii]
    est_depth = [float(recon.reconstruct(presses[i]).depth_m.max()) for i in used]
    report: dict = {"press_frames": len(presses), "circles_found": len(used), "noise_colour_p999": noise_level,
                    "contact_threshold": threshold, "height_noise_p995_m": height_noise,
                    "lut_filled_bins": int((lut.counts > 0).sum()), "lut_samples": int(lut.counts.sum()),
                    "cap_depth_from_circle_m": [float(d) for d in cap_depth],
                    "cap_depth_reconstructed_m": est_depth}
    if press_forces_n is not None:
        forces = np.asarray(press_forces_n, dtype=np.float64)[used]
        modulus = float(np.dot(forces, volumes) / max(np.dot(volumes, volumes), 1e-30))
        predicted = modulus * volumes
        report["force_fit_rel_rms"] = float(np.sqrt(np.mean((predicted - forces) ** 2)) / max(np.mean(forces), 1e-12))
        if winkler_modulus_pa_per_m is not None:
            report["given_modulus_pa_per_m"] = float(winkler_modulus_pa_per_m)
    else:
        modulus = float(winkler_modulus_pa_per_m)
    report["winkler_modulus_pa_per_m"] = modulus
    return GelSightCalibration(reference, lut, st.shrink_factor, st.blur_px, threshold, floor, modulus,
                               float(p_max_pa), float(ball_radius_m), st.keep_depth_m, report)
