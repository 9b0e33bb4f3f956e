# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""builtin_interfaces/Time <-> integer nanoseconds, and std_msgs/Header helpers.

Why: the core keeps stamps as exact integer nanoseconds; ROS splits them into ``int32 sec`` and
``uint32 nanosec``. Converting through float seconds would lose nanoseconds, so this is integer-only
and refuses what cannot be represented (negative core stamps, seconds past int32) instead of wrapping.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from tactile_field_ros.types import ValidationError
from tactile_field_ros_msg_adapters.convert._backend import make

__all__ = ["MAX_STAMP_NS", "header_msg", "read_header", "stamp_msg", "stamp_ns"]

_NS_PER_S = 1_000_000_000
_INT32_MAX = 2**31 - 1
#: The largest stamp a builtin_interfaces/Time can hold (sec = 2^31 - 1, nanosec = 999999999).
MAX_STAMP_NS = _INT32_MAX * _NS_PER_S + _NS_PER_S - 1


def stamp_msg(ns: int, field: str = "stamp") -> Any:
    """A builtin_interfaces/Time for ``ns`` integer nanoseconds (0 <= ns <= :data:`MAX_STAMP_NS`)."""
    if isinstance(ns, bool) or not isinstance(ns, int | np.integer):
        raise ValidationError(f"{field}: expected integer nanoseconds, got {type(ns).__name__} {ns!r}")
    ns = int(ns)
    if ns < 0:
        raise ValidationError(f"{field}: {ns} ns is negative; core stamps are >= 0")
    if ns > MAX_STAMP_NS:
        raise ValidationError(f"{field}: {ns} ns overflows builtin_interfaces/Time (int32 sec, max {MAX_STAMP_NS} ns)")
    sec, nanosec = divmod(ns, _NS_PER_S)
    return make("builtin_interfaces/msg/Time", sec=sec, nanosec=nanosec)


def stamp_ns(msg: Any, field: str = "stamp") -> int:
    """Integer nanoseconds of a builtin_interfaces/Time, refusing negative times and bad nanosec."""
    sec, nanosec = int(msg.sec), int(msg.nanosec)
    if not 0 <= nanosec < _NS_PER_S:
        raise ValidationError(f"{field}.nanosec: {nanosec} is outside [0, 999999999]")
    if sec < 0:
        raise ValidationError(f"{field}.sec: {sec} is negative; core stamps are >= 0 ns")
    return sec * _NS_PER_S + nanosec


def header_msg(stamp: int, frame_id: str) -> Any:
    """A std_msgs/Header with an integer-ns stamp."""
    return make("std_msgs/msg/Header", stamp=stamp_msg(stamp, "header.stamp"), frame_id=frame_id)


def read_header(header: Any, field: str = "header") -> tuple[int, str]:
    """``(stamp_ns, frame_id)`` of a std_msgs/Header."""
    return stamp_ns(header.stamp, f"{field}.stamp"), str(header.frame_id)
