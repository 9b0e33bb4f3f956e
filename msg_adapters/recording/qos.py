# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""QoS profiles as rosbag2 stores them in ``offered_qos_profiles`` (metadata version 9).

Why: ``ros2 bag play`` re-offers the recorded QoS; a sensor stream recorded as best
effort must not be replayed as reliable (a best-effort subscriber can read a reliable
publisher, not the reverse), and latched topics need transient_local to reach late joiners.

rosbag2 keeps the same profiles in two places: the MCAP channel's ``offered_qos_profiles``
metadata holds the list as YAML *text*; the ``rosbag2`` metadata record (and metadata.yaml)
holds it as a YAML *sequence* (version 9; the quoted text form was version 8's and makes
rosbag2's v9 parser fail with "bad conversion").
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

#: The keys of one profile, in the order rosbag2 (rmw_qos_profile_t) writes them.
QOS_KEYS: tuple[str, ...] = tuple(_BASE)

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
    """YAML list text for the ``offered_qos_profiles`` channel metadata key (rosbag2's exact layout)."""
    return yaml.safe_dump(profiles, sort_keys=False, default_flow_style=False).strip()


def parse_qos_profiles(text: str) -> list[dict[str, Any]]:
    """The profiles held by an ``offered_qos_profiles`` channel text; ``""`` is no profile.

    Both forms rosbag2 has written are accepted as they are (policy names since version 9,
    enum integers before): rosbag2's own parser tells them apart per profile. The text comes
    from files, so anything but a list of mappings is refused with a ValueError naming it.
    """
    if not isinstance(text, str):
        raise TypeError(f"offered_qos_profiles: expected str, got {type(text).__name__}")
    if not text.strip():
        return []
    try:
        profiles = yaml.safe_load(text)
    except yaml.YAMLError as exc:
        raise ValueError(f"offered_qos_profiles: not valid YAML ({exc.__class__.__name__})") from None
    if not isinstance(profiles, list) or not all(isinstance(p, dict) for p in profiles):
        raise ValueError(f"offered_qos_profiles: expected a YAML list of profiles, got {type(profiles).__name__}")
    return profiles
