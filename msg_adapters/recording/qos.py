# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""QoS profiles as rosbag2 stores them in ``offered_qos_profiles`` (metadata version 9).

Why: ``ros2 bag play`` re-offers the recorded QoS; a sensor stream recorded as best
effort must not be replayed as reliable (a best-effort subscriber can read a reliable
publisher, not the reverse), and latched topics need transient_local to reach late joiners.
"""

from __future__ import annotations

from typing import Any

import yaml

# rmw's "infinite" duration as rosbag2 Jazzy writes it (RMW_DURATION_INFINITE split into sec/nsec).
INFINITE = {"sec": 9223372036, "nsec": 854775807}

_BASE: dict[str, Any] = {
    "history": "keep_last", "depth": 10, "reliability": "reliable", "durability": "volatile",
    "deadline": dict(INFINITE), "lifespan": dict(INFINITE), "liveliness": "automatic",
    "liveliness_lease_duration": dict(INFINITE), "avoid_ros_namespace_conventions": False,
}

PRESETS: dict[str, dict[str, Any]] = {
    # rmw_qos_profile_sensor_data: KEEP_LAST 5, BEST_EFFORT, VOLATILE.
    "sensor": {**_BASE, "depth": 5, "reliability": "best_effort"},
    "reliable": dict(_BASE),
    "latched": {**_BASE, "depth": 1, "durability": "transient_local"},
}

_ENUMS = {
    "history": {"system_default", "keep_last", "keep_all", "unknown"},
    "reliability": {"system_default", "reliable", "best_effort", "unknown", "best_available"},
    "durability": {"system_default", "transient_local", "volatile", "unknown", "best_available"},
    "liveliness": {"system_default", "automatic", "manual_by_topic", "unknown", "best_available"},
}


def resolve_qos(qos: str | dict[str, Any]) -> dict[str, Any]:
    """A full QoS dict from a preset name or a (partial) dict layered over the reliable default."""
    if isinstance(qos, str):
        if qos not in PRESETS:
            raise ValueError(f"qos: unknown preset {qos!r}; choose one of {sorted(PRESETS)} or pass a dict")
        return {k: (dict(v) if isinstance(v, dict) else v) for k, v in PRESETS[qos].items()}
    if not isinstance(qos, dict):
        raise TypeError(f"qos: expected a preset name or a dict, got {type(qos).__name__}")
    unknown = set(qos) - set(_BASE)
    if unknown:
        raise ValueError(f"qos: unknown keys {sorted(unknown)}")
    merged = {**resolve_qos("reliable"), **qos}
    for key, allowed in _ENUMS.items():
        if merged[key] not in allowed:
            raise ValueError(f"qos.{key}: {merged[key]!r} is not one of {sorted(allowed)}")
    if not isinstance(merged["depth"], int) or merged["depth"] < 0:
        raise ValueError(f"qos.depth: expected a non-negative int, got {merged['depth']!r}")
    return merged


def dump_qos_profiles(profiles: list[dict[str, Any]]) -> str:
    """YAML list text for the ``offered_qos_profiles`` channel metadata key."""
    return yaml.safe_dump(profiles, sort_keys=False, default_flow_style=False).strip()
