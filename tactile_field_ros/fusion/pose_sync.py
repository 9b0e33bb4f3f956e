# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""A bounded pose buffer that answers "where was the sensor at time t?" the way tf2 does.

Mocap (fast) poses are buffered; each GelSight (slow) frame asks for the pose at its own stamp, which
is interpolated between the two neighbouring samples (linear position, slerp rotation). No
extrapolation: a stamp outside the buffered span gets no pose. A frame is also refused when its
neighbours are further apart than ``max_gap_ns`` (a dropout: interpolating across it would invent a
path) or when either neighbour had lost tracking. ``clock_offset_ns`` is added to each query stamp
to bring it onto the mocap clock (mocap_time = sensor_stamp + offset), for a camera whose stamps lag.

With ``max_jump_ns`` set, one sample stamped that far past the newest is not believed on its own
(a corrupted packet would otherwise move the buffer's end, and every consumer's window, seconds
ahead): it is held until the next sample confirms the jump (tracking resumed after a pause) or
continues from where the stream was (then it is dropped and counted in ``outliers``).
"""

from __future__ import annotations

import bisect
from dataclasses import dataclass

from tactile_field_ros.geometry import Pose, interpolate_pose
from tactile_field_ros.types import PoseSample
from tactile_field_ros.validation import ValidationError, check_stamp


@dataclass(frozen=True)
class PoseBufferParams:
    """How a pose buffer trusts its samples (nanoseconds).

    ``max_gap_ns``: largest neighbour spacing interpolated across; ``max_length``: samples kept;
    ``max_jump_ns``: a lone sample further ahead of the newest is held for confirmation (0: off).
    """

    max_gap_ns: int = 50_000_000
    clock_offset_ns: int = 0
    max_length: int = 10_000
    max_jump_ns: int = 0

    def __post_init__(self) -> None:
        for name in ("max_gap_ns", "clock_offset_ns", "max_length", "max_jump_ns"):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int):
                raise ValidationError(f"PoseBufferParams.{name}: expected an integer, got {value!r}")
        if self.max_gap_ns <= 0:
            raise ValidationError(f"PoseBufferParams.max_gap_ns: must be > 0, got {self.max_gap_ns}")
        if self.max_jump_ns < 0:
            raise ValidationError(f"PoseBufferParams.max_jump_ns: must be >= 0, got {self.max_jump_ns}")
        if self.max_length < 2:
            raise ValidationError(f"PoseBufferParams.max_length: must be >= 2, got {self.max_length}")


class PoseBuffer:
    """Time-ordered pose samples of one rigid body, oldest dropped past ``max_length``."""

    def __init__(self, params: PoseBufferParams | None = None, **kwargs: int) -> None:
        self.params = params if params is not None else PoseBufferParams(**kwargs)
        self._stamps: list[int] = []
        self._samples: list[PoseSample] = []
        self.rejected: dict[str, int] = {"outside": 0, "gap": 0, "tracking_lost": 0}
        self.outliers = 0
        self._ahead: PoseSample | None = None  # a lone sample past max_jump_ns, awaiting confirmation

    def __len__(self) -> int:
        return len(self._stamps)

    def newest_stamp(self) -> int | None:
        """Stamp of the newest buffered sample on the sensor clock (offset removed), None when empty.

        A consumer joining a slower stream waits until this passes a frame's stamp, as tf2's message
        filters do, because :meth:`at` never extrapolates.
        """
        return self._stamps[-1] - self.params.clock_offset_ns if self._stamps else None

    def oldest_stamp(self) -> int | None:
        """Stamp of the oldest buffered sample on the sensor clock, None when empty.

        A frame stamped before it can never be given a pose any more: the consumer's window starts here.
        """
        return self._stamps[0] - self.params.clock_offset_ns if self._stamps else None

    def insert(self, sample: PoseSample) -> None:
        """Add a sample (any order; a sample with an already buffered stamp replaces it)."""
        if not isinstance(sample, PoseSample):
            raise ValidationError(f"sample: expected a PoseSample, got {type(sample).__name__}")
        jump = self.params.max_jump_ns
        if jump and self._stamps and sample.stamp > self._stamps[-1] + jump:
            held, self._ahead = self._ahead, sample
            if held is not None and 0 < sample.stamp - held.stamp <= jump:  # two agree: the stream jumped
                self._ahead = None
                self._store(held)
                self._store(sample)
            elif held is not None:
                self.outliers += 1
            return
        if self._ahead is not None:  # the stream went on where it was: the sample ahead was alone
            self._ahead = None
            self.outliers += 1
        self._store(sample)

    def _store(self, sample: PoseSample) -> None:
        i = bisect.bisect_left(self._stamps, sample.stamp)
        if i < len(self._stamps) and self._stamps[i] == sample.stamp:
            self._samples[i] = sample
            return
        self._stamps.insert(i, sample.stamp)
        self._samples.insert(i, sample)
        if len(self._stamps) > self.params.max_length:
            drop = len(self._stamps) - self.params.max_length
            del self._stamps[:drop], self._samples[:drop]

    def at(self, stamp: int) -> Pose | None:
        """The pose at a sensor stamp (integer ns), or None when it cannot be trusted (see module doc)."""
        t = check_stamp(stamp, "stamp") + self.params.clock_offset_ns
        i = bisect.bisect_left(self._stamps, t)
        if i < len(self._stamps) and self._stamps[i] == t:
            sample = self._samples[i]
            if not sample.tracking_valid:
                self.rejected["tracking_lost"] += 1
                return None
            return sample.pose
        if i == 0 or i == len(self._stamps):
            self.rejected["outside"] += 1
            return None
        before, after = self._samples[i - 1], self._samples[i]
        if after.stamp - before.stamp > self.params.max_gap_ns:
            self.rejected["gap"] += 1
            return None
        if not (before.tracking_valid and after.tracking_valid):
            self.rejected["tracking_lost"] += 1
            return None
        alpha = (t - before.stamp) / (after.stamp - before.stamp)
        return interpolate_pose(before.pose, after.pose, alpha)
