# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Synthetic calibration session: a rigid ball of known radius pressed at many places on the gel.

This is the simulator's stand-in for the bench procedure of a real GelSight calibration (Taxim,
gs_sdk: "press a ball of known radius ~50 times"): some frames with nothing touching (for the
reference), then one frame per press at a random position and depth, each with the force a load
cell would read. It uses only the simulator's public functions (ball height map, Winkler pressure,
tactile imager) and produces what a recording of the real procedure would hold, so the same
:func:`~tactile_field_ros.sensors.calibration.fit_calibration` runs on either.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np

from tactile_field_ros.sensors import gelsight_mini as mini
from tactile_field_ros.synth.gelsight_sim import (
    GelSightConfig,
    TactileImager,
    ball_height_map,
    force_at,
    pressure_at,
    skin_pressure,
)
from tactile_field_ros.types import ImageFrame, PressureMap

#: Topics of a calibration recording (the same image topic as a capture).
IMAGE_TOPIC = "gelsight/image_raw"
TRUTH_TOPIC = "gelsight/pressure_truth"
#: Metadata key (in the recording's ``tactile_field_ros`` record) describing the calibration session.
METADATA_KEY = "gelsight_calibration"
#: 25 Hz, as the Mini streams.
PERIOD_NS = int(round(1e9 / mini.FRAME_RATE_HZ))


@dataclass(frozen=True)
class BallPressConfig:
    """The calibration session: ball, number of presses, depth range, frames without contact."""

    ball_radius_m: float = 0.0025
    presses: int = 40
    reference_frames: int = 10
    min_depth_m: float = 0.00015
    max_depth_m: float = 0.0015  # past the ~1 mm at which the gel reaches P_max: steep slopes get calibrated
    edge_margin_m: float = 0.0005
    seed: int = 0
    start_ns: int = 1_767_225_600 * 1_000_000_000

    def __post_init__(self) -> None:
        if not self.ball_radius_m > 0:
            raise ValueError(f"BallPressConfig.ball_radius_m: must be positive, got {self.ball_radius_m}")
        if self.presses < 1 or self.reference_frames < 1:
            raise ValueError(f"BallPressConfig: presses and reference_frames must be >= 1, got "
                             f"{self.presses} and {self.reference_frames}")
        if not 0 < self.min_depth_m <= self.max_depth_m < self.ball_radius_m:
            raise ValueError(f"BallPressConfig: need 0 < min_depth_m <= max_depth_m < ball_radius_m, got "
                             f"{self.min_depth_m}, {self.max_depth_m}, {self.ball_radius_m}")


@dataclass(frozen=True)
class BallPressFrame:
    """One calibration frame; ``depth_m`` 0 and ``force_n`` 0 for the no-contact frames."""

    stamp: int
    image: np.ndarray
    truth: np.ndarray
    force_n: float
    depth_m: float
    centre_xy_m: tuple[float, float]


def ball_press_frames(cfg: BallPressConfig | None = None,
                      gelsight: GelSightConfig | None = None) -> list[BallPressFrame]:
    """Reference frames followed by one frame per ball press (random centre and depth, seeded)."""
    cfg = cfg or BallPressConfig()
    gel = gelsight or GelSightConfig()
    imager = TactileImager(gel)
    rng = np.random.default_rng(np.random.SeedSequence([int(cfg.seed), 0xCA11B]))
    frames: list[BallPressFrame] = []
    stamp = int(cfg.start_ns)
    empty_truth = np.zeros((mini.GRID_ROWS, mini.GRID_COLS), np.float32)
    for _ in range(cfg.reference_frames):
        frames.append(BallPressFrame(stamp, imager.image(None, rng), empty_truth, 0.0, 0.0, (0.0, 0.0)))
        stamp += PERIOD_NS
    r = cfg.ball_radius_m
    for _ in range(cfg.presses):
        depth = float(rng.uniform(cfg.min_depth_m, cfg.max_depth_m))
        a = np.sqrt(2 * r * depth - depth * depth)  # contact radius of the cap
        half_w = mini.SENSING_WIDTH_M / 2 - a - cfg.edge_margin_m
        half_h = mini.SENSING_HEIGHT_M / 2 - a - cfg.edge_margin_m
        centre = (float(rng.uniform(-half_w, half_w)), float(rng.uniform(-half_h, half_h)))
        hmap = ball_height_map(r, depth, centre)
        fine = pressure_at(hmap, 0.0)
        image = imager.image(fine / gel.gel_stiffness, rng)
        frames.append(BallPressFrame(stamp, image, skin_pressure(fine, gel.p_max), force_at(hmap, 0.0), depth,
                                     centre))
        stamp += PERIOD_NS
    return frames


def split_session(frames: list[BallPressFrame]) -> tuple[list[np.ndarray], list[np.ndarray], list[float]]:
    """Reference images, press images and press forces of a session (what ``fit_calibration`` takes)."""
    refs = [f.image for f in frames if f.force_n == 0.0]
    presses = [f for f in frames if f.force_n > 0.0]
    return refs, [f.image for f in presses], [f.force_n for f in presses]


def session_metadata(cfg: BallPressConfig, frames: list[BallPressFrame], p_max_pa: float) -> dict:
    """What the calibration recording's metadata says about the session (JSON-ready).

    ``press_forces_n`` maps each press frame's stamp (as a string) to its load-cell force; frames not
    listed are taken as no-contact frames (the first ``reference_frames`` form the reference).
    """
    return {
        "ball_radius_m": cfg.ball_radius_m,
        "p_max_pa": float(p_max_pa),
        "reference_frames": cfg.reference_frames,
        "image_topic": IMAGE_TOPIC,
        "press_forces_n": {str(f.stamp): f.force_n for f in frames if f.force_n > 0},
    }


def calibration_stream(frames: list[BallPressFrame]) -> Iterator[tuple[str, int, object]]:
    """(topic, stamp, core message) items for recording the session with ``jobs.capture.record_stream``."""
    for f in frames:
        yield IMAGE_TOPIC, f.stamp, ImageFrame(f.stamp, mini.SKIN_FRAME, "rgb8", f.image)
        yield TRUTH_TOPIC, f.stamp, PressureMap(f.stamp, mini.SKIN_FRAME, f.truth)
