# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A measured error model of a GelSight pressure estimator: true 24x32 pressure -> a plausible estimate.

Training ground truth (paper §III-A, eq. 5) is fused from *estimated* pressures, so a field built
from the simulator's true pressure would be too clean. Rendering tactile images only to run the
estimator on them is what makes a capture expensive; this model replaces both by sampling what the
estimator would have said, given the truth. Measured on the classical estimator, its errors have a
structure per frame, and that structure is what eq. 5 (the mean of the K largest samples near a
voxel) is sensitive to, so it is what is modelled:

* blank frames: where the touched cells hold (almost) no pressure gradient (a flat face pressed
  evenly) the image holds no shading gradient either, and the estimator returns nothing at all
  (about half of all contact frames). Blank or not is a matter of the contact's shape: all but
  certain given the frame's flatness (``FLAT_EDGES``) and touched area (``AREA_EDGES``), and
  constant over a press. The probability is kept per (flatness, area) class and drawn through a
  latent AR(1) over the press's frames (``blank_rho``);
* a gain per frame that is not blank: estimate ~ gain * truth (least squares over its touched
  cells). The gain's quantiles are kept per (peak truth class ``PEAK_EDGES``, area class): light
  touches come out far weaker, or not at all, than firm ones. Drawn AR(1) over the press
  (``gain_rho``). A per-pixel draw from the pooled distribution of estimates given the truth would instead give
  every frame a few pixels from the upper tail, which the top-K of eq. 5 picks up;
* the residual of each touched cell about gain * truth, relative to the frame's peak truth (a light
  touch errs by little in absolute terms): quantiles per truth bin, interpolated between bin
  centres; the estimate is clipped to [0, 1], so a negative sum is a missed contact;
* false positives on untouched cells of frames that are not blank, by chessboard distance to the
  nearest touched cell (the estimator blurs a footprint outwards), kept apart for "spill" frames
  (a few percent, by area class, AR(1) over the press: ``spill_rho``) where pressure leaks two or
  more cells past the footprint over a wide patch, and for the others where it hardly does; levels
  relative to the frame's peak truth, as the residuals; and on frames with no contact (absolute);
* the residual's correlation across neighbouring cells (Gaussian blur of ``spatial_sigma_px``) and
  consecutive frames (AR(1), ``temporal_rho``): a Gaussian copula maps the latent field through
  each cell's quantile function.

:func:`fit_error_model` measures a model from (truth, estimate) frames of whole presses; the
measured model ships as ``weights/estimator_error_classical.json``.
"""

from __future__ import annotations

import json
import math
from collections.abc import Iterable
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from scipy import ndimage
from scipy.special import ndtr

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.validation import ValidationError, as_finite_array

#: Where the package keeps the model measured for the classical estimator (see its "measured_on").
DEFAULT_MODEL_PATH = Path(__file__).with_name("weights") / "estimator_error_classical.json"
FORMAT = "tactile_field_ros.estimator_error/1"
#: Truth bins (s in (lo, hi]); finer at low s where the estimator misses and errs most, a bin of its own
#: for saturated cells (s = 1).
TRUTH_EDGES = (0.0, 0.01, 0.02, 0.04, 0.07, 0.1, 0.15, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.999, 1.0)
#: Classes of a frame's touched-area fraction (fraction of the 24x32 cells with s > 0): (lo, hi].
AREA_EDGES = (0.0, 0.3, 0.5, 0.8, 0.95, 1.0)
#: Classes of a frame's flatness: the fraction of its touched cells whose truth gradient (central
#: differences, per cell) is below FLAT_GRADIENT: (lo, hi]; blank frames are the (near) flat ones.
FLAT_EDGES = (0.0, 0.85, 0.9, 0.95, 0.999, 1.0)
FLAT_GRADIENT = 0.01
#: A (flatness, area) class with fewer contact frames than this takes its area class's pooled blank rate.
MIN_BLANK_FRAMES = 20
#: Classes of a frame's peak true pressure: (lo, hi].
PEAK_EDGES = (0.0, 0.05, 0.1, 0.2, 0.5, 1.0)
#: Chessboard distance bands (pixels) of untouched cells to the nearest touched cell: [lo, hi].
DISTANCE_BANDS = ((1, 1), (2, 2), (3, 3), (4, 6), (7, 10_000))
#: Levels of the stored quantile functions: dense in the tails, since eq. 5 keeps the largest values of
#: many cells and a straight line from the 95th percentile to the sample maximum would overstate them.
QUANTILE_LEVELS = (0.0, 0.001, 0.003, 0.01, 0.03, 0.05, 0.1, 0.2, 0.3, 0.4, 0.5, 0.6, 0.7, 0.8, 0.9, 0.95, 0.97,
                   0.99, 0.997, 0.999, 1.0)
#: Fewer samples than this leave a bin out of the model (its neighbours are interpolated instead).
MIN_BIN_SAMPLES = 50
#: Untouched cells this far (chessboard) from the footprint are lit only on "spill" frames.
SPILL_DISTANCE_PX = 2
#: A frame gain beyond this would be a broken file (the estimator's gains cluster around 0.9).
MAX_GAIN = 4.0
#: Residuals and false positives relative to the frame's peak truth are clipped to this when measured.
MAX_RELATIVE = 4.0
#: A larger blur than this (pixels) would be a broken file, not a measurement (the pad is 24x32).
MAX_SPATIAL_SIGMA_PX = 16.0


@dataclass(frozen=True)
class ConditionalBins:
    """Per group: where it sits, how often the value is exactly 0, quantiles of the other values."""

    centres: np.ndarray  # (G,) mean truth of the group (truth bins) or band index (distance bands)
    p_zero: np.ndarray  # (G,)
    quantiles: np.ndarray  # (G, len(QUANTILE_LEVELS)), non-decreasing along each row

    def to_json(self) -> dict[str, list]:
        """Plain lists (rounded to 6 digits: far below the estimator's own noise)."""
        return {"centres": np.round(self.centres, 6).tolist(), "p_zero": np.round(self.p_zero, 6).tolist(),
                "quantiles": np.round(self.quantiles, 6).tolist()}


@dataclass(frozen=True)
class EstimatorErrorModel:
    """See the module docstring. ``summary`` and ``measured_on`` are descriptive; sampling does not read them."""

    p_blank: np.ndarray  # (flatness classes, area classes): probability that a contact frame is all zero
    blank_rho: float
    gains: np.ndarray  # (peak classes, area classes, len(QUANTILE_LEVELS)): quantiles of the frame gain
    gain_rho: float
    residual: ConditionalBins  # touched cells: (estimate - gain * truth) / peak truth, by truth bin (p_zero: 0)
    p_spill: np.ndarray  # (area classes,): probability that a live frame spills past its footprint
    spill_rho: float
    untouched: tuple[ConditionalBins, ...]  # (quiet, spill frames): estimate / peak truth, a row per DISTANCE_BANDS
    no_contact: tuple[float, np.ndarray]  # (p_zero, quantiles) on frames without any true contact
    spatial_sigma_px: float
    temporal_rho: float
    measured_on: dict[str, Any] = field(default_factory=dict)
    summary: dict[str, Any] = field(default_factory=dict)

    # -- sampling ------------------------------------------------------------------------------

    def latent(self, frames: int, rng: np.random.Generator) -> np.ndarray:
        """Unit-variance normal field (frames, 24, 32): blurred in space, AR(1) over the frames of a press."""
        shape = (mini.GRID_ROWS, mini.GRID_COLS)
        rho = self.temporal_rho
        out = np.empty((frames, *shape))
        for k in range(frames):
            z = rng.standard_normal(shape)
            if self.spatial_sigma_px > 0:
                z = ndimage.gaussian_filter(z, self.spatial_sigma_px, mode="reflect")
                z /= max(float(z.std()), 1e-12)
            out[k] = z if k == 0 else rho * out[k - 1] + math.sqrt(1.0 - rho * rho) * z
        return out

    def sample_press(self, truth: object, rng: np.random.Generator | None) -> np.ndarray:
        """Estimates (float32, same shape) for the true pressures of one press, (frames, 24, 32) in [0, 1].

        ``rng=None`` gives the conditional median of every draw instead (deterministic): no sampling
        noise, so the field it makes scatters less about the full route's one realization of the
        estimator's errors than a sampled field does (which carries its own realization).
        """
        s = check_truth(truth)
        frames = s.shape[0]
        if rng is None:
            u = np.full(s.shape, 0.5)
            w_blank = w_gain = w_spill = np.full(frames, 0.5)
        else:
            u = ndtr(self.latent(frames, rng))
            w_blank = ndtr(_ar1(rng.standard_normal(frames), self.blank_rho))
            w_gain = ndtr(_ar1(rng.standard_normal(frames), self.gain_rho))
            w_spill = ndtr(_ar1(rng.standard_normal(frames), self.spill_rho))
        levels = np.asarray(QUANTILE_LEVELS)
        out = np.zeros(s.shape, dtype=np.float64)
        pressed = s > 0
        area_class = area_classes(pressed)
        flat_class = flatness_classes(s, pressed)
        peak_class = peak_classes(s)
        for k in range(frames):
            if not pressed[k].any():
                p_zero, q = self.no_contact
                out[k] = _draw(p_zero, q, u[k])
                continue
            if w_blank[k] < self.p_blank[flat_class[k], area_class[k]]:
                continue  # a blank frame: the estimator sees nothing
            gain = np.interp(w_gain[k], levels, self.gains[peak_class[k], area_class[k]])
            touched = pressed[k]
            peak = float(s[k].max())
            out[k][touched] = gain * s[k][touched] + peak * _draw_interpolated(self.residual, s[k][touched],
                                                                               u[k][touched])
            dist = ndimage.distance_transform_cdt(~touched, metric="chessboard")
            bands = self.untouched[int(w_spill[k] < self.p_spill[area_class[k]])]
            for band, (lo, hi) in enumerate(DISTANCE_BANDS):
                sel = (~touched) & (dist >= lo) & (dist <= hi)
                if sel.any():
                    out[k][sel] = peak * _draw(bands.p_zero[band], bands.quantiles[band], u[k][sel])
        return np.clip(out, 0.0, 1.0).astype(np.float32)

    # -- files ---------------------------------------------------------------------------------

    def to_json(self) -> dict[str, Any]:
        """The model as a JSON object (see :func:`model_from_json`)."""
        return {"format": FORMAT, "truth_edges": list(TRUTH_EDGES), "distance_bands": [list(b) for b in DISTANCE_BANDS],
                "area_edges": list(AREA_EDGES), "flat_edges": list(FLAT_EDGES), "flat_gradient": FLAT_GRADIENT,
                "peak_edges": list(PEAK_EDGES),
                "quantile_levels": list(QUANTILE_LEVELS),
                "p_blank": np.round(self.p_blank, 6).tolist(), "blank_rho": round(self.blank_rho, 6),
                "gains": np.round(self.gains, 6).tolist(), "gain_rho": round(self.gain_rho, 6),
                "residual": self.residual.to_json(), "p_spill": np.round(self.p_spill, 6).tolist(),
                "spill_rho": round(self.spill_rho, 6), "untouched": [b.to_json() for b in self.untouched],
                "no_contact": {"p_zero": round(float(self.no_contact[0]), 6),
                               "quantiles": np.round(self.no_contact[1], 6).tolist()},
                "spatial_sigma_px": round(self.spatial_sigma_px, 6), "temporal_rho": round(self.temporal_rho, 6),
                "measured_on": self.measured_on, "summary": self.summary}

    def save(self, path: str | Path) -> Path:
        """Write the JSON file (indented, so a diff of a re-measurement reads)."""
        path = Path(path)
        path.write_text(json.dumps(self.to_json(), indent=1, sort_keys=True) + "\n")
        return path


def _ar1(z: np.ndarray, rho: float) -> np.ndarray:
    """Unit-variance AR(1) sequence from white normals ``z`` (lag-1 correlation ``rho``)."""
    out = np.empty_like(z)
    for k, value in enumerate(z):
        out[k] = value if k == 0 else rho * out[k - 1] + math.sqrt(1.0 - rho * rho) * value
    return out


def area_classes(pressed: np.ndarray) -> np.ndarray:
    """The AREA_EDGES class of each frame's touched-area fraction: (frames, 24, 32) bool -> (frames,) int."""
    frac = pressed.reshape(len(pressed), -1).mean(axis=1)
    return np.clip(np.searchsorted(np.asarray(AREA_EDGES), frac, side="left") - 1, 0, len(AREA_EDGES) - 2)


def flatness_classes(s: np.ndarray, pressed: np.ndarray) -> np.ndarray:
    """The FLAT_EDGES class of each frame (frames with no touched cell: class 0)."""
    gy, gx = np.gradient(s, axis=(1, 2))
    flat = (np.hypot(gx, gy) < FLAT_GRADIENT) & pressed
    n = pressed.reshape(len(s), -1).sum(axis=1)
    frac = flat.reshape(len(s), -1).sum(axis=1) / np.maximum(n, 1)
    return np.clip(np.searchsorted(np.asarray(FLAT_EDGES), frac, side="left") - 1, 0, len(FLAT_EDGES) - 2)


def peak_classes(s: np.ndarray) -> np.ndarray:
    """The PEAK_EDGES class of each frame's largest true pressure."""
    peak = s.reshape(len(s), -1).max(axis=1)
    return np.clip(np.searchsorted(np.asarray(PEAK_EDGES), peak, side="left") - 1, 0, len(PEAK_EDGES) - 2)


def _draw(p_zero: float, quantiles: np.ndarray, u: np.ndarray) -> np.ndarray:
    """Inverse CDF of 'zero with probability p_zero, else the quantile function' at levels u."""
    q = np.asarray(quantiles, dtype=np.float64)
    levels = np.asarray(QUANTILE_LEVELS)
    v = np.clip((u - p_zero) / max(1.0 - p_zero, 1e-12), 0.0, 1.0)
    return np.where(u < p_zero, 0.0, np.interp(v, levels, q))


def _draw_interpolated(bins: ConditionalBins, s: np.ndarray, u: np.ndarray) -> np.ndarray:
    """The quantile function at levels u, interpolated linearly in the true value s between bin centres."""
    c = bins.centres
    i = np.clip(np.searchsorted(c, s) - 1, 0, len(c) - 2)
    w = np.clip((s - c[i]) / (c[i + 1] - c[i]), 0.0, 1.0)
    levels = np.asarray(QUANTILE_LEVELS)
    lo = np.clip(np.searchsorted(levels, u, side="right") - 1, 0, len(levels) - 2)
    f = np.clip((u - levels[lo]) / (levels[lo + 1] - levels[lo]), 0.0, 1.0)
    qi = (1 - f) * bins.quantiles[i, lo] + f * bins.quantiles[i, lo + 1]
    qj = (1 - f) * bins.quantiles[i + 1, lo] + f * bins.quantiles[i + 1, lo + 1]
    return (1 - w) * qi + w * qj


def check_truth(truth: object, field_name: str = "truth") -> np.ndarray:
    """One press's pressures as float64 (frames, 24, 32) in [0, 1], or one clear error."""
    s = as_finite_array(truth, field_name, ndim=3, dtype=np.float64)
    if s.shape[1:] != (mini.GRID_ROWS, mini.GRID_COLS) or s.shape[0] < 1:
        raise ValidationError(f"{field_name}: expected (frames >= 1, {mini.GRID_ROWS}, {mini.GRID_COLS}), "
                              f"got {s.shape}")
    if s.min() < 0.0 or s.max() > 1.0:
        raise ValidationError(f"{field_name}: normalized pressures must lie in [0, 1], got [{s.min()}, {s.max()}]")
    return s


# -- measuring ---------------------------------------------------------------------------------


def _group_stats(values: np.ndarray) -> tuple[float, np.ndarray]:
    positive = values[values > 0]
    p_zero = 1.0 - positive.size / values.size
    q = np.quantile(positive, QUANTILE_LEVELS) if positive.size else np.zeros(len(QUANTILE_LEVELS))
    return float(p_zero), q


def _lag_correlation(a: np.ndarray, b: np.ndarray) -> float:
    if a.size < MIN_BIN_SAMPLES or a.std() == 0 or b.std() == 0:
        return 0.0
    return float(np.corrcoef(a, b)[0, 1])


def sigma_for_lag1(rho: float) -> float:
    """Gaussian blur sigma (pixels) whose blurred white noise has lag-1 correlation ``rho``: exp(-1/(4 s^2))."""
    if rho <= 0.02:
        return 0.0
    return float(min(math.sqrt(-1.0 / (4.0 * math.log(min(rho, 0.999)))), MAX_SPATIAL_SIGMA_PX))


def frame_gains(s: np.ndarray, e: np.ndarray) -> np.ndarray:
    """Least-squares gain of each frame over its touched cells: sum(e s) / sum(s^2) (0 where nothing touches)."""
    pressed = s > 0
    num = (e * s * pressed).reshape(len(s), -1).sum(axis=1)
    den = (s * s * pressed).reshape(len(s), -1).sum(axis=1)
    return num / np.maximum(den, 1e-12)


def fit_error_model(presses: Iterable[tuple[np.ndarray, np.ndarray]], measured_on: dict[str, Any] | None = None
                    ) -> EstimatorErrorModel:
    """Measure the model from whole presses: (truth, estimate) arrays of shape (frames, 24, 32) each."""
    truths, ests = [], []
    for n, (t, e) in enumerate(presses):
        t, e = check_truth(t, f"press {n} truth"), check_truth(e, f"press {n} estimate")
        if t.shape != e.shape:
            raise ValidationError(f"press {n}: truth {t.shape} and estimate {e.shape} differ")
        truths.append(t)
        ests.append(e)
    if not truths:
        raise ValidationError("fit_error_model: no presses to measure")
    s_all, e_all = np.concatenate(truths), np.concatenate(ests)
    press_of = np.concatenate([np.full(len(t), i) for i, t in enumerate(truths)])
    same_press = press_of[1:] == press_of[:-1]
    pressed = s_all > 0
    contact = pressed.reshape(len(s_all), -1).any(axis=1)
    blank = contact & (e_all.reshape(len(e_all), -1).max(axis=1) == 0)
    live = contact & ~blank
    area = area_classes(pressed)
    flat = flatness_classes(s_all, pressed)

    # blank frames by (flatness, area) class, and how they persist over a press's consecutive contact frames
    p_blank = np.zeros((len(FLAT_EDGES) - 1, len(AREA_EDGES) - 1))
    blank_table = []
    for c in range(len(AREA_EDGES) - 1):
        in_area = contact & (area == c)
        pooled_rate = float(blank[in_area].mean()) if in_area.any() else 0.0
        for f in range(len(FLAT_EDGES) - 1):
            sel = in_area & (flat == f)
            p_blank[f, c] = float(blank[sel].mean()) if sel.sum() >= MIN_BLANK_FRAMES else pooled_rate
            if sel.any():
                blank_table.append({"area_fraction": [AREA_EDGES[c], AREA_EDGES[c + 1]],
                                    "flatness": [FLAT_EDGES[f], FLAT_EDGES[f + 1]], "contact_frames": int(sel.sum()),
                                    "blank_rate": round(float(blank[sel].mean()), 4)})
    pairs = contact[1:] & contact[:-1] & same_press
    blank_rho = _lag_correlation(blank[1:][pairs].astype(float), blank[:-1][pairs].astype(float))

    # the gain of each live frame, per (peak, area) class; sparse classes take their area's, then all frames'
    gain = frame_gains(s_all, e_all)
    if live.sum() < 2:
        raise ValidationError("fit_error_model: fewer than 2 contact frames with a non-zero estimate")
    peak = peak_classes(s_all)
    pooled_gain = np.quantile(gain[live], QUANTILE_LEVELS)
    gains = np.zeros((len(PEAK_EDGES) - 1, len(AREA_EDGES) - 1, len(QUANTILE_LEVELS)))
    gain_table = []
    for c in range(len(AREA_EDGES) - 1):
        in_area = live & (area == c)
        area_gain = np.quantile(gain[in_area], QUANTILE_LEVELS) if in_area.sum() >= MIN_BLANK_FRAMES else pooled_gain
        for k in range(len(PEAK_EDGES) - 1):
            sel = in_area & (peak == k)
            gains[k, c] = np.quantile(gain[sel], QUANTILE_LEVELS) if sel.sum() >= MIN_BLANK_FRAMES else area_gain
            if sel.any():
                gain_table.append({"area_fraction": [AREA_EDGES[c], AREA_EDGES[c + 1]],
                                   "peak_truth": [PEAK_EDGES[k], PEAK_EDGES[k + 1]], "live_frames": int(sel.sum()),
                                   "gain_median": round(float(np.median(gain[sel])), 4)})
    live_pairs = live[1:] & live[:-1] & same_press
    gain_rho = _lag_correlation(gain[1:][live_pairs], gain[:-1][live_pairs])

    # residual of touched cells of live frames about gain * truth, by truth bin
    cells = pressed & live[:, None, None]
    peak_of = np.maximum(s_all.reshape(len(s_all), -1).max(axis=1), 1e-6)[:, None, None]
    resid = np.clip((e_all - gain[:, None, None] * s_all) / peak_of, -MAX_RELATIVE, MAX_RELATIVE)
    e_rel = np.clip(e_all / peak_of, 0.0, MAX_RELATIVE)
    centres, quants, table = [], [], []
    for lo, hi in zip(TRUTH_EDGES[:-1], TRUTH_EDGES[1:]):
        sel = cells & (s_all > lo) & (s_all <= hi)
        if sel.sum() < MIN_BIN_SAMPLES:
            continue  # too sparse to measure: interpolated over
        centres.append(float(s_all[sel].mean()))
        quants.append(np.quantile(resid[sel], QUANTILE_LEVELS))
        table.append({"truth_range": [lo, hi], "n": int(sel.sum()), "mean_truth": round(centres[-1], 4),
                      "mean_estimate": round(float(e_all[sel].mean()), 4),
                      "residual_std": round(float((e_all[sel] - s_all[sel]).std()), 4),
                      "relative_residual_std_about_gain": round(float(resid[sel].std()), 4),
                      "missed_rate": round(float(np.mean(e_all[sel] == 0)), 4)})
    if len(centres) < 2:
        raise ValidationError(f"fit_error_model: fewer than 2 truth bins with {MIN_BIN_SAMPLES} touched cells")
    residual = ConditionalBins(np.asarray(centres), np.zeros(len(centres)), np.asarray(quants))

    dist = np.stack([ndimage.distance_transform_cdt(~p, metric="chessboard") if p.any() else np.full(p.shape, -1)
                     for p in pressed])
    far = (~pressed) & (dist >= SPILL_DISTANCE_PX)
    spill = live & (np.where(far, e_all, 0.0).reshape(len(e_all), -1).max(axis=1) > 0)
    p_spill = np.array([float(spill[live & (area == c)].mean()) if (live & (area == c)).any() else 0.0
                        for c in range(len(AREA_EDGES) - 1)])
    spill_rho = _lag_correlation(spill[1:][live_pairs].astype(float), spill[:-1][live_pairs].astype(float))
    untouched, bands = [], {}
    for kind, frames_of in (("quiet", live & ~spill), ("spill", spill)):
        band_p, band_q, rows = [], [], []
        for lo, hi in DISTANCE_BANDS:
            sel = (~pressed) & frames_of[:, None, None] & (dist >= lo) & (dist <= hi)
            values = e_rel[sel] if sel.any() else np.zeros(1)
            pz, q = _group_stats(values)
            band_p.append(pz)
            band_q.append(q)
            rows.append({"distance_px": [lo, hi], "n": int(sel.sum()), "false_positive_rate": round(1 - pz, 4),
                         "mean_relative_false_positive_level": round(float(values[values > 0].mean())
                                                                     if (values > 0).any() else 0.0, 4)})
        untouched.append(ConditionalBins(np.arange(len(DISTANCE_BANDS), dtype=float), np.asarray(band_p),
                                         np.asarray(band_q)))
        bands[f"{kind}_frames"] = rows
    bands["spill_rate_by_area"] = np.round(p_spill, 4).tolist()
    free = e_all[~contact]
    nc_p, nc_q = _group_stats(free if free.size else np.zeros(1))

    # correlation of the residuals (standardized per truth bin) with their neighbours, in space and time
    z = np.zeros_like(s_all)
    for lo, hi in zip(TRUTH_EDGES[:-1], TRUTH_EDGES[1:]):
        sel = cells & (s_all > lo) & (s_all <= hi)
        if sel.any():
            r = resid[sel] - resid[sel].mean()
            z[sel] = r / max(float(r.std()), 1e-9)
    hx, hy = cells[:, :, 1:] & cells[:, :, :-1], cells[:, 1:, :] & cells[:, :-1, :]
    rx = _lag_correlation(z[:, :, 1:][hx], z[:, :, :-1][hx])
    ry = _lag_correlation(z[:, 1:, :][hy], z[:, :-1, :][hy])
    ht = cells[1:] & cells[:-1] & same_press[:, None, None]
    rt = _lag_correlation(z[1:][ht], z[:-1][ht])
    summary = {"blank_frames": blank_table, "blank_lag1_correlation": round(blank_rho, 4),
               "frame_gain": gain_table, "gain_lag1_correlation": round(gain_rho, 4),
               "conditional_response_live_frames": table, "untouched_by_distance": bands,
               "no_contact_frames": {"n": int(free.size), "false_positive_rate": round(1 - nc_p, 6),
                                     "mean_false_positive_level": round(float(free[free > 0].mean())
                                                                        if (free > 0).any() else 0.0, 4)},
               "missed_contact_rate_all_frames": round(float(np.mean(e_all[pressed] == 0)), 4),
               "missed_contact_rate_live_frames": round(float(np.mean(e_all[cells] == 0)), 4),
               "mean_response_monotone": bool(np.all(np.diff([r["mean_estimate"] for r in table]) >= 0)),
               "residual_lag1_correlation": {"x": round(rx, 4), "y": round(ry, 4), "frames": round(rt, 4)},
               "cells": int(s_all.size), "frames": int(len(s_all)), "contact_frames": int(contact.sum()),
               "blank_frames_total": int(blank.sum()), "presses": len(truths)}
    return EstimatorErrorModel(p_blank, float(np.clip(blank_rho, 0.0, 0.999)), gains,
                               float(np.clip(gain_rho, 0.0, 0.999)), residual, p_spill,
                               float(np.clip(spill_rho, 0.0, 0.999)), (untouched[0], untouched[1]), (nc_p, nc_q),
                               sigma_for_lag1(0.5 * (rx + ry)), float(np.clip(rt, 0.0, 0.999)),
                               dict(measured_on or {}), summary)


# -- loading -----------------------------------------------------------------------------------


def _vector(obj: dict, key: str, where: str, length: int) -> np.ndarray:
    return as_finite_array(obj.get(key), f"{where}.{key}", shape=(length,))


def _check_range(arr: np.ndarray, where: str, low: float = 0.0, high: float = 1.0) -> None:
    if arr.size and (arr.min() < low or arr.max() > high):
        raise ValidationError(f"{where}: values must lie in [{low}, {high}], got [{arr.min()}, {arr.max()}]")


def _bins_from_json(obj: object, where: str, groups: int | None, low: float = 0.0, high: float = 1.0
                    ) -> ConditionalBins:
    if not isinstance(obj, dict):
        raise ValidationError(f"{where}: expected an object, got {type(obj).__name__}")
    centres = as_finite_array(obj.get("centres"), f"{where}.centres", ndim=1)
    if centres.size < 2 or np.any(np.diff(centres) <= 0) or (groups is not None and centres.size != groups):
        raise ValidationError(f"{where}.centres: expected {groups or '>= 2'} increasing values, got {centres.tolist()}")
    p_zero = _vector(obj, "p_zero", where, centres.size)
    q = as_finite_array(obj.get("quantiles"), f"{where}.quantiles", shape=(centres.size, len(QUANTILE_LEVELS)))
    _check_range(p_zero, f"{where}.p_zero")
    _check_range(q, f"{where}.quantiles", low, high)
    if np.any(np.diff(q, axis=1) < 0):
        raise ValidationError(f"{where}.quantiles: each row must be non-decreasing")
    return ConditionalBins(centres, p_zero, q)


def _unit_scalar(obj: dict, key: str, where: str) -> float:
    value = float(as_finite_array(obj.get(key), f"{where}.{key}", shape=()))
    if not 0.0 <= value < 1.0:
        raise ValidationError(f"{where}.{key}: expected [0, 1), got {value}")
    return value


def model_from_json(obj: object, where: str = "error model") -> EstimatorErrorModel:
    """Check and build a model from its JSON object; one ValidationError naming the bad entry."""
    if not isinstance(obj, dict):
        raise ValidationError(f"{where}: expected a JSON object, got {type(obj).__name__}")
    if obj.get("format") != FORMAT:
        raise ValidationError(f"{where}: 'format' is {obj.get('format')!r}, expected {FORMAT!r}")
    for key, expected in (("truth_edges", list(TRUTH_EDGES)), ("quantile_levels", list(QUANTILE_LEVELS)),
                          ("area_edges", list(AREA_EDGES)), ("flat_edges", list(FLAT_EDGES)),
                          ("peak_edges", list(PEAK_EDGES)),
                          ("flat_gradient", FLAT_GRADIENT), ("distance_bands", [list(b) for b in DISTANCE_BANDS])):
        if obj.get(key) != expected:
            raise ValidationError(f"{where}: {key!r} is {obj.get(key)!r}, this version reads {expected}")
    areas = len(AREA_EDGES) - 1
    p_blank = as_finite_array(obj.get("p_blank"), f"{where}.p_blank", shape=(len(FLAT_EDGES) - 1, areas))
    _check_range(p_blank, f"{where}.p_blank")
    gains = as_finite_array(obj.get("gains"), f"{where}.gains",
                            shape=(len(PEAK_EDGES) - 1, areas, len(QUANTILE_LEVELS)))
    _check_range(gains, f"{where}.gains", -MAX_GAIN, MAX_GAIN)
    if np.any(np.diff(gains, axis=-1) < 0):
        raise ValidationError(f"{where}.gains: each row must be non-decreasing")
    residual = _bins_from_json(obj.get("residual"), f"{where}.residual", None, -MAX_RELATIVE, MAX_RELATIVE)
    raw = obj.get("untouched")
    if not isinstance(raw, list) or len(raw) != 2:
        raise ValidationError(f"{where}.untouched: expected a list of 2 band tables (quiet, spill frames)")
    untouched = tuple(_bins_from_json(b, f"{where}.untouched[{i}]", len(DISTANCE_BANDS), 0.0, MAX_RELATIVE)
                      for i, b in enumerate(raw))
    p_spill = _vector(obj, "p_spill", where, areas)
    _check_range(p_spill, f"{where}.p_spill")
    nc = obj.get("no_contact")
    if not isinstance(nc, dict):
        raise ValidationError(f"{where}.no_contact: expected an object, got {type(nc).__name__}")
    nc_p = as_finite_array(nc.get("p_zero"), f"{where}.no_contact.p_zero", shape=())
    nc_q = _vector(nc, "quantiles", f"{where}.no_contact", len(QUANTILE_LEVELS))
    _check_range(nc_p, f"{where}.no_contact.p_zero")
    _check_range(nc_q, f"{where}.no_contact.quantiles")
    sigma = float(as_finite_array(obj.get("spatial_sigma_px"), f"{where}.spatial_sigma_px", shape=()))
    if not 0.0 <= sigma <= MAX_SPATIAL_SIGMA_PX:
        raise ValidationError(f"{where}.spatial_sigma_px: expected [0, {MAX_SPATIAL_SIGMA_PX}], got {sigma}")
    measured_on, summary = obj.get("measured_on", {}), obj.get("summary", {})
    return EstimatorErrorModel(p_blank, _unit_scalar(obj, "blank_rho", where), gains,
                               _unit_scalar(obj, "gain_rho", where), residual, p_spill,
                               _unit_scalar(obj, "spill_rho", where), untouched, (float(nc_p), nc_q), sigma,
                               _unit_scalar(obj, "temporal_rho", where),
                               measured_on if isinstance(measured_on, dict) else {},
                               summary if isinstance(summary, dict) else {})


def load_error_model(path: str | Path | None = None) -> EstimatorErrorModel:
    """The model in ``path`` (default: the one measured for the classical estimator, shipped in the package)."""
    path = Path(path) if path is not None else DEFAULT_MODEL_PATH
    try:
        text = path.read_text()
    except (OSError, UnicodeDecodeError) as exc:
        raise ValidationError(f"error model {path}: cannot be read ({exc})") from exc
    try:
        obj = json.loads(text)
    except ValueError as exc:
        raise ValidationError(f"error model {path}: not JSON ({exc})") from exc
    return model_from_json(obj, f"error model {path}")


def press_rng(seed: int, press: int) -> np.random.Generator:
    """The generator of one press's estimator errors: the same seed and press always draw the same errors."""
    return np.random.default_rng(np.random.SeedSequence([int(seed), int(press), 0xE57]))


__all__ = ["DEFAULT_MODEL_PATH", "ConditionalBins", "EstimatorErrorModel", "check_truth", "fit_error_model",
           "frame_gains", "load_error_model", "model_from_json", "press_rng", "sigma_for_lag1"]
