# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Rewrite a damaged (cut-off, corrupt-chunk) recording as a clean, indexed MCAP file.

Why: a recording killed mid-write has no summary or footer; most tools then refuse or
scan slowly. ``recover`` keeps every message of every intact chunk and the complete
messages of a cut-off one (chunks failing their CRC are skipped and reported), copies
schemas, channels and metadata, and writes a fresh summary and rosbag2 metadata record,
like ``mcap recover``.
"""

from __future__ import annotations

import os
import secrets
from dataclasses import dataclass, field
from pathlib import Path

from .bag_metadata import ROSBAG2_METADATA_NAME
from .reader import McapRecording, bag_files
from .writer import OBJECT_METADATA_NAME, McapRecorder


@dataclass
class RecoverReport:
    """What ``recover`` kept and what it found wrong."""

    messages: int = 0
    topics: int = 0
    problems: list[str] = field(default_factory=list)


def recover(src: str | os.PathLike[str], dst: str | os.PathLike[str], *, compression: str = "lz4",
            overwrite: bool = False) -> RecoverReport:
    """Read ``src`` tolerantly and write everything readable to ``dst`` (log-time order).

    ``dst`` appears only when complete: the output goes to a temporary file beside it,
    renamed over ``dst`` at the end, so a failure leaves an existing ``dst`` as it was.
    """
    src, dst = Path(src), Path(dst)
    _refuse_same_file(src, dst)
    if dst.is_dir():
        raise FileExistsError(f"dst: {dst} is a directory")
    if not dst.parent.is_dir():
        raise FileNotFoundError(f"dst: folder {dst.parent} does not exist")
    if dst.exists() and not overwrite:
        raise FileExistsError(f"dst: {dst} exists (pass overwrite=True to replace it)")
    rec = McapRecording(src, log_problems=False)
    tmp = dst.with_name(f".{dst.name}.{os.getpid()}.{secrets.token_hex(4)}.tmp")
    try:
        report = _copy(rec, tmp, dst.name, compression)
        os.replace(tmp, dst)
    finally:
        tmp.unlink(missing_ok=True)
    return report


def _refuse_same_file(src: Path, dst: Path) -> None:
    """Recover never rewrites in place: ``dst`` may not be ``src`` (or a file of it) by any name.

    Comparing files, not resolved paths, also catches hard links.
    """
    if not dst.exists():
        return
    for f in bag_files(src) if src.exists() else []:
        if os.path.samefile(f, dst):
            raise ValueError(f"dst: {dst} is the same file as {f} (recover never rewrites in place)")


def _copy(rec: McapRecording, out_path: Path, name: str, compression: str) -> RecoverReport:
    report = RecoverReport(problems=rec.problems())
    meta = rec.metadata()
    with McapRecorder(out_path, compression=compression, metadata=meta.get(OBJECT_METADATA_NAME),
                      bag_file_name=name) as out:
        for record_name, data in meta.items():
            if record_name not in (ROSBAG2_METADATA_NAME, OBJECT_METADATA_NAME):
                out.add_metadata(record_name, data)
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
