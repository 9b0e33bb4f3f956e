# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""``ros2 bag info``-style summary of a recording.

Why: people check a capture run with the same numbers ``ros2 bag info`` prints (duration,
start, end, message count, per-topic type/count/format), so the text mirrors its layout.
Service-event topics are listed apart, as rosbag2 Jazzy does.
"""

from __future__ import annotations

import datetime as _dt
from dataclasses import dataclass

from .reader import McapRecording, TopicSummary

_SERVICE_SUFFIX = "/_service_event"


@dataclass
class BagInfo:
    """The figures ``ros2 bag info`` reports."""

    files: list[str]
    size_bytes: int
    storage_id: str
    duration_ns: int
    start_ns: int | None
    end_ns: int | None
    message_count: int
    topics: list[TopicSummary]
    services: list[TopicSummary]
    complete: bool
    problems: list[str]


def bag_info(rec: McapRecording) -> BagInfo:
    """Collect the info figures; messages count topics only (service events listed apart)."""
    all_topics = rec.topics()
    topics = [t for t in all_topics if not t.name.endswith(_SERVICE_SUFFIX)]
    services = [t for t in all_topics if t.name.endswith(_SERVICE_SUFFIX)]
    # As rosbag2: start/end/duration span every message (service events too), Messages counts topics.
    span = rec.time_range()
    start, end = span if span else (None, None)
    return BagInfo(
        files=[f.path.name for f in rec.files], size_bytes=sum(f.path.stat().st_size for f in rec.files),
        storage_id="mcap", duration_ns=(end - start) if span else 0, start_ns=start, end_ns=end,
        message_count=sum(t.count for t in topics), topics=topics, services=services,
        complete=rec.complete, problems=rec.problems(),
    )


def _stamp(ns: int | None) -> str:
    if ns is None:
        return "n/a"
    when = _dt.datetime.fromtimestamp(ns / 1e9, tz=_dt.UTC).strftime("%b %d %Y %H:%M:%S.%f")[:-3]
    return f"{when} UTC ({ns // 10**9}.{ns % 10**9:09d})"


def _size(n: int) -> str:
    for unit in ("B", "KiB", "MiB", "GiB"):
        if n < 1024 or unit == "GiB":
            return f"{n:.1f} {unit}" if unit != "B" else f"{n} B"
        n /= 1024
    return f"{n} B"


def format_info(info: BagInfo, verbose: bool = False) -> str:
    """Text laid out like ``ros2 bag info``; ``verbose`` adds each topic's size contribution.

    The contribution is the topic's serialized message data and its share of all topics' data (what to
    drop or compress when a recording is too big); record framing, indexes and compression are not counted,
    so the shares sum to 100 % while the bytes sum to less than the bag size.
    """
    lines = [
        f"Files:             {', '.join(info.files)}",
        f"Bag size:          {_size(info.size_bytes)}",
        f"Storage id:        {info.storage_id}",
        f"Duration:          {info.duration_ns // 10**9}.{info.duration_ns % 10**9:09d}s",
        f"Start:             {_stamp(info.start_ns)}",
        f"End:               {_stamp(info.end_ns)}",
        f"Messages:          {info.message_count}",
    ]
    pad = " " * 19
    total = sum(t.size_bytes for t in info.topics) if verbose else None
    topic_lines = [_topic_line(t, total) for t in info.topics]
    lines.append(f"Topic information: {topic_lines[0] if topic_lines else ''}".rstrip())
    lines += [pad + line for line in topic_lines[1:]]
    lines.append(f"Service:           {len(info.services)}")
    if info.services:
        lines.append("Service information: " + _service_line(info.services[0]))
        lines += [" " * 21 + _service_line(s) for s in info.services[1:]]
    if not info.complete or info.problems:
        lines.append("Warning:           " + "; ".join(info.problems or ["file not closed cleanly"]))
    return "\n".join(lines)


def _topic_line(t: TopicSummary, total_bytes: int | None = None) -> str:
    line = f"Topic: {t.name} | Type: {t.type} | Count: {t.count} | Serialization Format: {t.serialization_format}"
    if total_bytes is None:
        return line
    share = 100.0 * t.size_bytes / total_bytes if total_bytes else 0.0
    return f"{line} | Size Contribution: {_size(t.size_bytes)} ({share:.1f} %)"


def _service_line(t: TopicSummary) -> str:
    name = t.name[: -len(_SERVICE_SUFFIX)]
    typename = t.type[: -len("_Event")] if t.type.endswith("_Event") else t.type
    return (f"Service: {name} | Type: {typename} | Event Count: {t.count} | "
            f"Serialization Format: {t.serialization_format}")
