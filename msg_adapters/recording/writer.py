# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""MCAP recorder writing files as rosbag2 does (profile ros2, ros2msg schemas, cdr, QoS, hash).

Why our own chunk loop on top of the ``mcap`` record classes rather than ``mcap.writer``:
  * crash safety: every finished chunk and its message indexes go straight to the OS
    (unbuffered file), and schemas/channels are written *outside* chunks the moment a
    topic is added, so a SIGKILL loses at most the open chunk and never a topic;
  * speed: one join per chunk and no per-message BytesIO copies, so 30 Hz VGA images
    stay well above 200 MB/s (see bench/recording.py);
  * integrity: every chunk carries the CRC of its records and the DataEnd record the CRC
    of the whole data section (MCAP's integrity checks; rosbag2 defaults to none), so a
    reader can tell a corrupted chunk from a good one. Each byte is hashed once (an
    uncompressed chunk's CRC is combined into the data-section CRC with
    ``crc.crc32_combine``), on worker threads that run while lz4/zstd compress or while an
    uncompressed chunk is written (its CRC field is patched in place when they finish).
"""

from __future__ import annotations

import os
import struct
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from mcap.data_stream import RecordBuilder
from mcap.opcode import Opcode
from mcap.records import (
    Channel,
    ChunkIndex,
    DataEnd,
    Footer,
    Header,
    McapRecord,
    MessageIndex,
    Metadata,
    MetadataIndex,
    Schema,
    Statistics,
    SummaryOffset,
)

from tactile_field_ros_msg_adapters.recording.crc import crc32

from .. import typestore as ts
from .bag_metadata import ROSBAG2_METADATA_KEY, ROSBAG2_METADATA_NAME, TopicRecord, bag_metadata_yaml
from .crc import ParallelCrc, crc32_combine
from .lexer import MAGIC
from .qos import dump_qos_profiles, resolve_qos

COMPRESSIONS = ("auto", "zstd", "lz4", "none")
_AUTO_PROBE_EVERY = 8  # chunks between lz4 probes in 'auto' mode
_AUTO_MIN_GAIN = 0.9  # keep compressing only if a probe shrinks the chunk below 90 %
OBJECT_METADATA_NAME = "tactile_field_ros"
LIBRARY = "tactile_field_ros tactile_field_ros_msg_adapters.recording (mcap python records)"

_INLINE_CRC_BYTES = 1 << 20  # bigger writes are hashed on the CRC threads
_MSG_HEAD = struct.Struct("<BQHIQQ")
_CHUNK_HEAD = struct.Struct("<BQQQQI")
_CHUNK_CRC_AT = _CHUNK_HEAD.size - 4  # offset of the CRC field in a chunk record


def _with_path(exc: OSError, path: Path) -> OSError:
    """``exc`` again with the recording's path, which a failed write (a full disk: ENOSPC, EFBIG) lacks.

    Why: the error is then one line naming the file ("out.mcap: No space left on device"), not a
    bare "No space left on device" from somewhere in a run that writes several files.
    """
    return OSError(exc.errno, exc.strerror, str(path))


@dataclass
class _Topic:
    channel_id: int
    typename: str
    qos_yaml: str
    type_hash: str
    count: int = 0
    sequence: int = 0


class McapRecorder:
    """Write one ``.mcap`` recording; use as a context manager so it is always closed.

    ``chunk_size`` bounds what a crash can lose (the open chunk). ``compression='auto'``
    (default) uses lz4 while it pays and stores chunks uncompressed when it does not
    (noisy camera images barely compress, and lz4 would halve the write rate); it
    re-probes every few chunks. ``zstd`` compresses harder at a CPU cost, ``none`` is
    fastest. ``metadata`` (str -> str) is stored at once in a ``tactile_field_ros``
    metadata record and as rosbag2 ``custom_data`` at close. ``crc=False`` writes 0 (the
    spec's "not computed") for the chunk and data-section CRCs. ``bag_file_name`` is the
    name the rosbag2 metadata gives the file (default: the path's), for a file written
    under a temporary name and renamed when complete.
    """

    def __init__(self, path: str | os.PathLike[str], *, chunk_size: int = 4 * 1024 * 1024,
                 compression: str = "auto", metadata: dict[str, str] | None = None,
                 crc: bool = True, zstd_level: int = 1, overwrite: bool = False,
                 bag_file_name: str | None = None) -> None:
        if compression not in COMPRESSIONS:
            raise ValueError(f"compression: {compression!r} is not one of {COMPRESSIONS}")
        if not isinstance(chunk_size, int) or chunk_size < 1024:
            raise ValueError(f"chunk_size: expected an int >= 1024 bytes, got {chunk_size!r}")
        self.path = Path(path)
        if self.path.exists() and not overwrite:
            raise FileExistsError(f"path: {self.path} exists (pass overwrite=True to replace it)")
        self._metadata = _check_metadata("metadata", metadata or {})
        self._compression = compression
        self._compress = _compressor("lz4" if compression == "auto" else compression, zstd_level)
        self._auto_use_lz4 = True
        self._auto_countdown = 0
        self._chunk_size = chunk_size
        self._crc = crc
        self._data_crc: int | None = 0 if crc else None  # running CRC of the data section; None once it ends
        self._bag_file_name = bag_file_name or self.path.name
        self._crc_workers = ParallelCrc()
        self._file = open(self.path, "wb", buffering=0)  # noqa: SIM115 - closed in close()
        self._offset = 0
        self._closed = False
        self._schemas: dict[str, Schema] = {}
        self._channels: dict[int, Channel] = {}
        self._topics: dict[str, _Topic] = {}
        self._chunk_indexes: list[ChunkIndex] = []
        self._metadata_indexes: list[MetadataIndex] = []
        self._stats = Statistics(attachment_count=0, channel_count=0, channel_message_counts={}, chunk_count=0,
                                 message_count=0, message_end_time=0, message_start_time=0, metadata_count=0,
                                 schema_count=0)
        self._reset_chunk()
        self._write(MAGIC)
        self._write_record(Header(profile="ros2", library=LIBRARY))
        if self._metadata:
            self.add_metadata(OBJECT_METADATA_NAME, self._metadata)

    # -- topics and messages -------------------------------------------------------------
    def add_topic(self, topic: str, typename: str, qos: str | dict[str, Any] = "reliable", *,
                  definition: str | None = None) -> None:
        """Declare a topic (written immediately, so it survives a crash even with 0 messages).

        ``definition`` is the full ros2msg text for types not in the Jazzy store.
        """
        self._check_open()
        if not isinstance(topic, str) or not topic:
            raise ValueError(f"topic: expected a non-empty string, got {topic!r}")
        if topic in self._topics:
            raise ValueError(f"topic: {topic!r} was already added")
        name = ts.normalize_typename(typename)
        if definition is not None:
            ts.register_definition(name, definition)
        text = ts.message_definition(name)
        qos_yaml = dump_qos_profiles([resolve_qos(qos)])
        type_hash = ts.type_hash(name)
        schema = self._schemas.get(name)
        if schema is None:
            schema = Schema(id=len(self._schemas) + 1, name=name, encoding="ros2msg", data=text.encode())
            self._schemas[name] = schema
            self._write_record(schema)
        channel = Channel(id=len(self._channels) + 1, topic=topic, message_encoding="cdr", schema_id=schema.id,
                          metadata={"offered_qos_profiles": qos_yaml, "topic_type_hash": type_hash})
        self._channels[channel.id] = channel
        self._write_record(channel)
        self._topics[topic] = _Topic(channel.id, name, qos_yaml, type_hash)

    def add_raw_topic(self, topic: str, *, schema_name: str, schema_encoding: str, schema_data: bytes,
                      message_encoding: str, metadata: dict[str, str]) -> None:
        """Declare a topic from another file's schema/channel as-is (used by ``recover``)."""
        self._check_open()
        if topic in self._topics:
            raise ValueError(f"topic: {topic!r} was already added")
        key = f"{schema_name}\0{schema_encoding}\0{schema_data!r}" if schema_name or schema_data else ""
        schema_id = 0
        if key:
            schema = self._schemas.get(key)
            if schema is None:
                schema = Schema(id=len(self._schemas) + 1, name=schema_name, encoding=schema_encoding,
                                data=schema_data)
                self._schemas[key] = schema
                self._write_record(schema)
            schema_id = schema.id
        channel = Channel(id=len(self._channels) + 1, topic=topic, message_encoding=message_encoding,
                          schema_id=schema_id, metadata=dict(metadata))
        self._channels[channel.id] = channel
        self._write_record(channel)
        self._topics[topic] = _Topic(channel.id, schema_name, metadata.get("offered_qos_profiles", ""),
                                     metadata.get("topic_type_hash", ""))

    def write(self, topic: str, stamp_ns: int, data: bytes | bytearray | memoryview,
              publish_time_ns: int | None = None, *, sequence: int | None = None) -> None:
        """Append CDR bytes on ``topic`` with log time ``stamp_ns`` (integer ns).

        ``sequence`` defaults to a per-topic counter starting at 0.
        """
        t = self._topics.get(topic)
        if t is None:
            self._check_open()
            raise ValueError(f"topic: {topic!r} was not added (call add_topic first)")
        if self._closed:
            self._check_open()
        if type(stamp_ns) is not int:
            stamp_ns = _as_ns("stamp_ns", stamp_ns)
        if not 0 <= stamp_ns < 2**64:
            raise ValueError(f"stamp_ns: {stamp_ns} is outside the uint64 range")
        publish = stamp_ns if publish_time_ns is None else _as_ns("publish_time_ns", publish_time_ns)
        cid = t.channel_id
        seq = t.sequence if sequence is None else sequence
        self._pieces.append(_MSG_HEAD.pack(Opcode.MESSAGE, 22 + len(data), cid, seq, stamp_ns, publish))
        self._pieces.append(data)
        index = self._index.get(cid)
        if index is None:
            index = self._index[cid] = []
        index.append((stamp_ns, self._chunk_len))
        self._chunk_len += _MSG_HEAD.size + len(data)
        t.sequence = (t.sequence + 1) & 0xFFFFFFFF
        t.count += 1
        if self._chunk_count == 0:
            self._chunk_start = self._chunk_end = stamp_ns
        elif stamp_ns < self._chunk_start:
            self._chunk_start = stamp_ns
        elif stamp_ns > self._chunk_end:
            self._chunk_end = stamp_ns
        self._chunk_count += 1
        if self._chunk_len >= self._chunk_size:
            self._finish_chunk()

    def write_message(self, topic: str, stamp_ns: int, msg: Any, publish_time_ns: int | None = None) -> None:
        """Serialise ``msg`` with the topic's type and write it."""
        t = self._topics.get(topic)
        if t is None:
            raise ValueError(f"topic: {topic!r} was not added (call add_topic first)")
        self.write(topic, stamp_ns, ts.serialize(msg, t.typename), publish_time_ns)

    def add_metadata(self, name: str, data: dict[str, str]) -> None:
        """Write a metadata record now (indexed in the summary at close)."""
        self._check_open()
        record = Metadata(name=name, metadata=_check_metadata("data", data))
        offset = self._offset
        length = self._write_record(record)
        self._metadata_indexes.append(MetadataIndex(offset=offset, length=length, name=name))
        self._stats.metadata_count += 1

    def flush(self) -> None:
        """Close the open chunk now (e.g. before an expected shutdown)."""
        self._check_open()
        self._finish_chunk()

    # -- closing ----------------------------------------------------------------------------
    def close(self) -> None:
        """Finish the last chunk, write the rosbag2 metadata record, summary and footer."""
        if self._closed:
            return
        self._finish_chunk()
        topics = [TopicRecord(n, t.typename, t.qos_yaml, t.type_hash, t.count) for n, t in self._topics.items()]
        self.add_metadata(ROSBAG2_METADATA_NAME, {ROSBAG2_METADATA_KEY: bag_metadata_yaml(
            file_name=self._bag_file_name, topics=topics, start_ns=self._stats.message_start_time,
            end_ns=self._stats.message_end_time, message_count=self._stats.message_count,
            compression=self._compression, custom_data=self._metadata)})
        data_crc = self._data_crc or 0
        self._data_crc = None  # the summary and footer are not part of the data section
        self._write_record(DataEnd(data_section_crc=data_crc))
        self._write_summary()
        self._closed = True
        self._file.close()
        self._crc_workers.close()

    def __enter__(self) -> McapRecorder:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    @property
    def message_count(self) -> int:
        """Messages written so far (including those in the open chunk)."""
        return self._stats.message_count + self._chunk_count

    # -- internals ---------------------------------------------------------------------------
    def _check_open(self) -> None:
        if self._closed:
            raise ValueError(f"recorder: {self.path} is already closed")

    def _write(self, data: bytes | memoryview, crc: int | None = None, *, hashed: bool = True) -> None:
        """Write ``data``; ``crc``: its CRC-32 when already known (combined in, not recomputed).

        ``hashed=False``: the caller adds these bytes to the data-section CRC itself.
        """
        if hashed:
            self._add_to_data_crc(data, crc)
        view = memoryview(data)
        try:
            while view:
                n = self._file.write(view)
                view = view[n:]
        except OSError as exc:
            if exc.filename is None:
                raise _with_path(exc, self.path) from exc
            raise
        self._offset += len(data)

    def _writev(self, pieces: list) -> None:
        """Gather-write (one syscall per 512 pieces) so big payloads are never copied.

        The caller adds the pieces to the data-section CRC.
        """
        fd = self._file.fileno()
        for i in range(0, len(pieces), 512):
            group = pieces[i:i + 512]
            want = sum(len(p) for p in group)
            try:
                done = os.writev(fd, group)
                if done < want:  # short write (rare on regular files): finish the rest plainly
                    self._file.write(b"".join(bytes(p) for p in group)[done:])
            except OSError as exc:
                if exc.filename is None:
                    raise _with_path(exc, self.path) from exc
                raise
            self._offset += want

    def _add_to_data_crc(self, data: bytes | memoryview, crc: int | None) -> None:
        if self._data_crc is None:
            return
        if crc is None and len(data) < _INLINE_CRC_BYTES:
            self._data_crc = crc32(data, self._data_crc)
            return
        if crc is None:  # a compressed chunk: hashed on the CRC threads
            crc = self._crc_workers.submit([data])()
        self._combine_into_data_crc(crc, len(data))

    def _combine_into_data_crc(self, crc: int, length: int) -> None:
        """Append ``length`` bytes whose CRC-32 is ``crc`` to the data-section CRC."""
        if self._data_crc is not None:
            self._data_crc = crc32_combine(self._data_crc, crc, length)

    def _chunk_mode(self) -> str:
        if self._compression != "auto":
            return self._compression
        if not self._auto_use_lz4:
            self._auto_countdown -= 1
            if self._auto_countdown > 0:
                return "none"
            self._auto_countdown = _AUTO_PROBE_EVERY
        return "lz4"

    def _write_record(self, record: McapRecord) -> int:
        builder = RecordBuilder()
        record.write(builder)
        data = builder.end()
        self._write(data)
        return len(data)

    def _reset_chunk(self) -> None:
        self._pieces: list[bytes | bytearray | memoryview] = []
        self._index: dict[int, list[tuple[int, int]]] = {}
        self._chunk_len = 0
        self._chunk_count = 0
        self._chunk_start = 0
        self._chunk_end = 0

    def _finish_chunk(self) -> None:
        if self._chunk_count == 0:
            return
        raw_len = self._chunk_len
        mode = self._chunk_mode()
        chunk_offset = self._offset
        if mode == "none":
            comp, data_len = self._write_plain_chunk()
        else:
            comp, data_len = self._write_compressed_chunk(mode)
        chunk_length = self._offset - chunk_offset
        builder = RecordBuilder()
        offsets = {}
        for cid, records in self._index.items():
            offsets[cid] = self._offset + builder.count
            MessageIndex(channel_id=cid, records=records).write(builder)
        index_bytes = builder.end()
        self._write(index_bytes)
        self._chunk_indexes.append(ChunkIndex(
            message_start_time=self._chunk_start, message_end_time=self._chunk_end,
            chunk_start_offset=chunk_offset, chunk_length=chunk_length, message_index_offsets=offsets,
            message_index_length=len(index_bytes), compression=comp.decode(), compressed_size=data_len,
            uncompressed_size=raw_len))
        st = self._stats
        if st.message_count == 0:
            st.message_start_time, st.message_end_time = self._chunk_start, self._chunk_end
        else:
            st.message_start_time = min(st.message_start_time, self._chunk_start)
            st.message_end_time = max(st.message_end_time, self._chunk_end)
        st.message_count += self._chunk_count
        st.chunk_count += 1
        for cid, records in self._index.items():
            st.channel_message_counts[cid] = st.channel_message_counts.get(cid, 0) + len(records)
        self._reset_chunk()

    def _chunk_head(self, comp: bytes, data_len: int, crc: int) -> bytes:
        body_len = 8 + 8 + 8 + 4 + 4 + len(comp) + 8 + data_len
        head = _CHUNK_HEAD.pack(Opcode.CHUNK, body_len, self._chunk_start, self._chunk_end, self._chunk_len, crc)
        return head + struct.pack("<I", len(comp)) + comp + struct.pack("<Q", data_len)

    def _write_plain_chunk(self) -> tuple[bytes, int]:
        """Store the message pieces as they are, hashing them on the CRC threads *while* they are written.

        The header goes out with CRC 0 ("not computed") and its CRC field is patched when the
        threads finish; a crash in between leaves a valid chunk that is read unchecked.
        """
        pieces, raw_len = self._pieces, self._chunk_len
        pending = self._crc_workers.submit(pieces, inline_share=False) if self._crc else None
        head_at = self._offset
        self._write(self._chunk_head(b"", raw_len, 0), hashed=False)
        self._writev(pieces)
        if pending is None:
            return b"", raw_len
        crc = pending()
        head = self._chunk_head(b"", raw_len, crc)
        try:
            os.pwrite(self._file.fileno(), head[_CHUNK_CRC_AT:_CHUNK_CRC_AT + 4], head_at + _CHUNK_CRC_AT)
        except OSError as exc:
            if exc.filename is None:
                raise _with_path(exc, self.path) from exc
            raise
        self._add_to_data_crc(head, None)
        self._combine_into_data_crc(crc, raw_len)
        return b"", raw_len

    def _write_compressed_chunk(self, mode: str) -> tuple[bytes, int]:
        """Compress the chunk (hashing the raw records on the CRC threads meanwhile) and write it.

        In ``auto`` mode an lz4 probe that does not pay stores the raw records instead.
        """
        raw_len = self._chunk_len
        raw = b"".join(self._pieces)
        pending = self._crc_workers.submit([raw], inline_share=False) if self._crc else None
        data = self._compress(raw)
        if self._compression == "auto" and mode == "lz4":
            self._auto_use_lz4 = len(data) <= _AUTO_MIN_GAIN * raw_len
            if not self._auto_use_lz4:
                data, mode = raw, "none"
                self._auto_countdown = _AUTO_PROBE_EVERY
        crc = pending() if pending is not None else 0
        comp = b"" if mode == "none" else mode.encode()
        self._write(self._chunk_head(comp, len(data), crc))
        self._write(data, crc if self._crc and mode == "none" else None)  # stored raw: its CRC is known
        return comp, len(data)

    def _write_summary(self) -> None:
        st = self._stats
        st.schema_count, st.channel_count = len(self._schemas), len(self._channels)
        summary_start = self._offset
        builder = RecordBuilder()
        offsets: list[SummaryOffset] = []
        groups: list[tuple[int, list[McapRecord]]] = [
            (Opcode.SCHEMA, list(self._schemas.values())), (Opcode.CHANNEL, list(self._channels.values())),
            (Opcode.STATISTICS, [st]), (Opcode.CHUNK_INDEX, list(self._chunk_indexes)),
            (Opcode.METADATA_INDEX, list(self._metadata_indexes)),
        ]
        for opcode, records in groups:
            if not records:
                continue
            start = builder.count
            for record in records:
                record.write(builder)
            offsets.append(SummaryOffset(group_opcode=opcode, group_start=summary_start + start,
                                         group_length=builder.count - start))
        summary_offset_start = summary_start + builder.count
        for offset in offsets:
            offset.write(builder)
        summary = builder.end()
        crc = crc32(summary)
        crc = crc32(struct.pack("<BQQQ", Opcode.FOOTER, 20, summary_start, summary_offset_start), crc)
        self._write(summary)
        self._write_record(Footer(summary_start=summary_start, summary_offset_start=summary_offset_start,
                                  summary_crc=crc))
        self._write(MAGIC)


def _compressor(compression: str, zstd_level: int):
    if compression == "lz4":
        import lz4.frame

        return lambda raw: lz4.frame.compress(raw, compression_level=0, store_size=True)
    if compression == "zstd":
        import zstandard

        cctx = zstandard.ZstdCompressor(level=zstd_level)
        return cctx.compress
    return lambda raw: raw


def _as_ns(field: str, value: Any) -> int:
    try:
        import numpy as np

        if isinstance(value, np.integer):
            return int(value)
    except ImportError:  # pragma: no cover - numpy is a hard dependency
        pass
    if isinstance(value, bool) or not isinstance(value, int):
        raise TypeError(f"{field}: expected integer nanoseconds, got {type(value).__name__} {value!r}")
    if not 0 <= value < 2**64:
        raise ValueError(f"{field}: {value} is outside the uint64 range")
    return value


def _check_metadata(field: str, data: dict[str, str]) -> dict[str, str]:
    if not isinstance(data, dict) or not all(isinstance(k, str) and isinstance(v, str) for k, v in data.items()):
        raise TypeError(f"{field}: expected a dict of str -> str")
    return dict(data)
