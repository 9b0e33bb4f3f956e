# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Record a stream of core messages (e.g. a synthetic capture run) into MCAP through the local host."""

from __future__ import annotations

import os
from collections.abc import Callable, Iterable
from pathlib import Path
from typing import Any

from tactile_field_ros_nodes.local_host import HostStats, LocalHost
from tactile_field_ros_nodes.recorder import RecorderSink


def record_stream(
    stream: Iterable[tuple[str, int, Any]],
    path: str | os.PathLike[str],
    metadata: dict[str, Any] | None = None,
    *,
    overwrite: bool = False,
    progress: Callable[[int], None] | None = None,
    **recorder_options: Any,
) -> HostStats:
    """Write ``(topic, stamp_ns, core message)`` items, in order, to an MCAP file at ``path``.

    ``metadata`` values that are not strings are stored as JSON text (the MCAP metadata record is
    str -> str). The stream goes through the same local host and recorder as any live graph.
    """
    import json

    meta = {k: v if isinstance(v, str) else json.dumps(v, sort_keys=True) for k, v in (metadata or {}).items()}
    Path(path).parent.mkdir(parents=True, exist_ok=True)
    host = LocalHost([])
    host.add_sink(RecorderSink(path, metadata=meta, overwrite=overwrite, qos_of=host.topic_qos, **recorder_options))
    host.add_source(stream)
    try:
        stats = host.run(progress=progress)
    finally:
        host.close()
    return stats
