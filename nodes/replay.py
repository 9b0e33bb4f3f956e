# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""MCAP replay as a local-host source: recorded CDR messages in log-time order, decoded lazily."""

from __future__ import annotations

import os
from collections.abc import Iterable, Iterator

from tactile_field_ros_msg_adapters.recording.reader import McapRecording, open_recording
from tactile_field_ros_nodes.local_host import RawMessage


def replay_source(
    recording: McapRecording | str | os.PathLike[str],
    *,
    topics: Iterable[str] | None = None,
    start_ns: int | None = None,
    end_ns: int | None = None,
) -> Iterator[tuple[str, int, RawMessage]]:
    """Yield ``(topic, log_time_ns, RawMessage)``; subscribers decode only what they take.

    A recording cut off mid-write replays every message up to its last complete chunk.
    """
    rec = recording if isinstance(recording, McapRecording) else open_recording(recording)
    for topic, typename, log_time, data in rec.messages(topics=topics, start=start_ns, end=end_ns):
        yield topic, log_time, RawMessage(typename, bytes(data))
