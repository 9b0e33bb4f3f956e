# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Run a parameter-file graph in the local host, fed by recordings, recording what it publishes.

``tactile-field run`` and ``tactile-field replay`` are thin wrappers around :func:`run_graph`.
"""

from __future__ import annotations

import os
from collections.abc import Iterable
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from tqdm import tqdm

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_nodes.component import Component
from tactile_field_ros_nodes.graph import build_components
from tactile_field_ros_nodes.local_host import HostStats, LocalHost
from tactile_field_ros_nodes.names import Remap
from tactile_field_ros_nodes.param_specs import INT64_MAX
from tactile_field_ros_nodes.recorder import RecorderSink
from tactile_field_ros_nodes.replay import replay_source

#: The longest run: stamps are int64 nanoseconds (ROS 2 time), about 292 years.
MAX_DURATION_NS = INT64_MAX


@dataclass
class GraphRun:
    """The outcome of one run: the components (for their results) and what the host counted."""

    components: list[Component]
    stats: HostStats
    record: Path | None


def run_graph(
    params_file: str | os.PathLike[str],
    recordings: Iterable[str | os.PathLike[str]] = (),
    *,
    record: str | os.PathLike[str] | None = None,
    record_topics: Iterable[str] | None = None,
    only: list[str] | None = None,
    overrides: dict[str, dict[str, Any]] | None = None,
    components: list[Component] | None = None,
    duration_ns: int | None = None,
    progress: bool = True,
    overwrite: bool = False,
    remap: Iterable[str | Remap] = (),
) -> GraphRun:
    """Build the graph of ``params_file`` (or use ``components``), replay ``recordings`` through it.

    Every recording is opened first, so a missing or unreadable file fails before anything runs.
    ``duration_ns`` bounds the run on the simulated clock, counted from the first recorded message
    (or from 0 without recordings); without it the run ends when the recordings do.
    """
    if duration_ns is not None and (isinstance(duration_ns, bool) or not isinstance(duration_ns, int)
                                    or not 0 < duration_ns <= MAX_DURATION_NS):
        raise ValidationError(f"duration_ns: expected an integer in (0, {MAX_DURATION_NS}] or None, "
                              f"got {duration_ns!r}")
    recordings = list(recordings)
    _refuse_a_recording_twice(recordings)
    if record is not None:
        _refuse_recording_over_an_input(record, recordings)
    recs = [open_recording(p) for p in recordings]
    comps = components if components is not None else build_components(params_file, overrides, only)
    host = LocalHost(comps, remap=remap)  # ROS 2 rules ('a:=b', '__ns:=/robot'), as rcl applies them
    if record is not None:
        host.add_sink(RecorderSink(record, topics=record_topics, qos_of=host.topic_qos, overwrite=overwrite))
    total = sum(r.message_count() for r in recs)
    starts = [r.time_range()[0] for r in recs if r.time_range() is not None]
    until_ns = None if duration_ns is None else min(starts, default=0) + duration_ns
    for rec in recs:
        host.add_source(replay_source(rec))
    bar = tqdm(total=total or None, unit="msg", desc="replay", disable=not progress, leave=False)
    try:
        stats = host.run(until_ns=until_ns, progress=bar.update)
    finally:
        bar.close()
        host.close()
    return GraphRun(comps, host.stats if stats is None else stats, Path(record) if record else None)


def _refuse_a_recording_twice(recordings: list[str | os.PathLike[str]]) -> None:
    """Refuse the same recording given twice (also as a link): every message would be delivered twice."""
    seen: list[str | os.PathLike[str]] = []
    for source in recordings:
        if os.path.exists(source):
            twin = next((s for s in seen if os.path.samefile(s, source)), None)
            if twin is not None:
                raise ValidationError(f"recording {source}: is {twin} again; give each recording once")
            seen.append(source)


def _refuse_recording_over_an_input(record: str | os.PathLike[str],
                                    recordings: list[str | os.PathLike[str]]) -> None:
    """Refuse ``record`` if it is one of the files being replayed (also through a link or another spelling).

    With ``--force`` the recorder would truncate the file the replay is reading: the input is lost.
    Files are compared (device and inode), not path strings.
    """
    if not os.path.exists(record):
        return
    for source in recordings:
        if os.path.isfile(source) and os.path.samefile(record, source):
            raise ValidationError(f"record {record}: is {source}, a recording being replayed; record to another file")


def format_stats(stats: HostStats) -> str:
    """A short human summary of a run."""
    lines = [f"delivered {sum(stats.delivered.values())} messages, published {sum(stats.published.values())}, "
             f"dropped {stats.dropped_total}"]
    for topic, n in sorted(stats.published.items()):
        lines.append(f"  published {topic}: {n}")
    for (node, topic, reason), n in sorted(stats.dropped.items()):
        lines.append(f"  dropped by {node} on {topic}: {n} ({reason})")
    return "\n".join(lines)
