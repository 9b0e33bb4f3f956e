# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Motion-capture simulator: noisy, late, sometimes lost rigid-body poses on the mocap's own clock.

Timing model (all integer nanoseconds), for a mocap frame measured at host time ``t``:

* ``stamp = t + clock_offset_ns`` -- the header stamp, on the mocap system's clock. To bring it onto
  the host (camera / GelSight) clock, subtract ``clock_offset_ns`` (it is written into the
  recording's metadata, as a real setup would calibrate it).
* ``arrival = t + latency_ns + jitter`` -- when the host receives it (the recording's log time).

Frames come at ``rate_hz`` starting at ``t_start``. Noise: independent Gaussian position noise
(``position_noise_m`` per axis) and a Gaussian rotation vector (``orientation_noise_deg`` per axis).
Dropouts start with probability ``dropout_rate`` per frame and last a geometric number of frames
(mean ``dropout_mean_frames``), independently per body; during a dropout the body is reported with
``tracking_valid = False`` and its last valid pose (what a driver holding the last value does).
The rigid-body frames coincide with the tracked frames (camera optical frame, gelsight_skin, object):
marker-to-sensor extrinsics are identity in this world.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy.spatial.transform import Rotation

from tactile_field_ros.synth.trajectory import Trajectory


@dataclass(frozen=True)
class MocapConfig:
    """Rate, clock and error model of the simulated mocap (see module docstring)."""

    rate_hz: float = 120.0
    clock_offset_ns: int = 12_500_000
    latency_ns: int = 4_000_000
    latency_jitter_ns: int = 300_000
    position_noise_m: float = 0.0002
    orientation_noise_deg: float = 0.1
    dropout_rate: float = 0.002
    dropout_mean_frames: float = 6.0
    frame_id: str = "world"

    def __post_init__(self) -> None:
        if not self.rate_hz > 0:
            raise ValueError(f"MocapConfig.rate_hz: must be positive, got {self.rate_hz}")
        if self.latency_jitter_ns * 2 >= 1e9 / self.rate_hz:
            raise ValueError("MocapConfig.latency_jitter_ns: must stay below half a frame period")


@dataclass(frozen=True)
class MocapBody:
    """A tracked rigid body: NatNet id, name, frame it reports, and where it truly is."""

    body_id: int
    name: str
    child_frame_id: str
    trajectory: Trajectory


@dataclass(frozen=True)
class MocapStream:
    """All frames of a mocap run: per frame k and body b, the reported pose and validity."""

    frame_numbers: np.ndarray  # (K,)
    true_ns: np.ndarray  # (K,) host time of measurement
    stamp_ns: np.ndarray  # (K,) mocap-clock stamp
    arrival_ns: np.ndarray  # (K,) host receive time
    positions: np.ndarray  # (B, K, 3)
    orientations: np.ndarray  # (B, K, 4) xyzw
    valid: np.ndarray  # (B, K) bool
    mean_error: np.ndarray  # (B, K) marker residual, metres
    bodies: tuple[MocapBody, ...]


def simulate_mocap(bodies: Sequence[MocapBody], t_start_ns: int, t_end_ns: int, cfg: MocapConfig,
                   rng: np.random.Generator, first_frame_number: int = 1) -> MocapStream:
    """Sample every body at the mocap rate between ``t_start_ns`` and ``t_end_ns`` (inclusive)."""
    period = 1e9 / cfg.rate_hz
    count = int(np.floor((t_end_ns - t_start_ns) / period)) + 1
    k = np.arange(count)
    true_ns = t_start_ns + np.rint(k * period).astype(np.int64)
    jitter = rng.integers(-cfg.latency_jitter_ns, cfg.latency_jitter_ns + 1, count)
    arrival = true_ns + cfg.latency_ns + jitter
    arrival = np.maximum.accumulate(arrival)
    nb = len(bodies)
    pos = np.empty((nb, count, 3))
    quat = np.empty((nb, count, 4))
    valid = np.ones((nb, count), dtype=bool)
    err = np.empty((nb, count))
    for b, body in enumerate(bodies):
        p, q = body.trajectory.sample(true_ns)
        p = p + rng.normal(0.0, cfg.position_noise_m, p.shape)
        noise = Rotation.from_rotvec(rng.normal(0.0, np.radians(cfg.orientation_noise_deg), (count, 3)))
        q = (Rotation.from_quat(q) * noise).as_quat()
        starts = rng.uniform(size=count) < cfg.dropout_rate
        lengths = rng.geometric(1.0 / max(cfg.dropout_mean_frames, 1.0), size=count)
        lost = np.zeros(count, dtype=bool)
        for i in np.flatnonzero(starts):
            lost[i:i + lengths[i]] = True
        lost[0] = False  # a body is found before the recording starts
        for i in np.flatnonzero(lost):  # hold the last reported pose
            p[i], q[i] = p[i - 1], q[i - 1]
        pos[b], quat[b], valid[b] = p, q, ~lost
        err[b] = np.abs(rng.normal(0.0, 0.0004, count))
    return MocapStream(first_frame_number + k, true_ns, true_ns + cfg.clock_offset_ns, arrival, pos, quat, valid,
                       err, tuple(bodies))
