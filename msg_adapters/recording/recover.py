# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Rewrite a damaged (cut-off, corrupt-chunk) recording as a clean, indexed MCAP file.

Why: a recording killed mid-write has no summary or footer; most tools then refuse or
scan slowly. ``recover`` keeps every message of every intact chunk (corrupt chunks are
skipped and reported), copies schemas, channels and metadata, and writes a fresh
summary and rosbag2 metadata record, like ``mcap recover``.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from pathlib import Path

from .bag_metadata import ROSBAG2_METADATA_NAME
from .reader import McapRecording
from .writer import OBJECT_METADATA_NAME, McapRecorder


@dataclass
class RecoverReport:
    """What ``recover`` kept and what it found wrong."""

    messages: int = 0
    topics: int = 0
    problems: list[str] = field(default_factory=list)


def recover(src: str | os.PathLike[str], dst: str | os.PathLike[str], *, compression: str = "lz4",
            overwrite: bool = False) -> RecoverReport:
    """Read ``src`` tolerantly and write everything readable to ``dst`` (log-time order)."""
    src, dst = Path(src), Path(dst)
    if src.resolve() == dst.resolve():
        raise ValueError("dst: must differ from src (recover never rewrites in place)")
    rec = McapRecording(src)
    report = RecoverReport(problems=rec.problems())
    meta = rec.metadata()
    with McapRecorder(dst, compression=compression, metadata=meta.get(OBJECT_METADATA_NAME),
                      overwrite=overwrite) as out:
        for name, data in meta.items():
            if name not in (ROSBAG2_METADATA_NAME, OBJECT_METADATA_NAME):
                out.add_metadata(name, data)
        declared: set[str] = set()
        for f in rec.files:
            for channel in f.channels.values():
                if channel.topic in declared:
                    continue
                schema = f.schemas.get(channel.schema_id)
                out.add_raw_topic(channel.topic, schema_name=schema.name if schema else "",
                                  schema_encoding=schema.encoding if schema else "",
                                  schema_data=schema.data if schema else b"",
                                  message_encoding=channel.message_encoding, metadata=channel.metadata)
                declared.add(channel.topic)
        for channel, _, message in rec.message_records():
            out.write(channel.topic, message.log_time, message.data, message.publish_time,
                      sequence=message.sequence)
            report.messages += 1
        report.topics = len(declared)
    return report
