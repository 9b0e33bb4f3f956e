# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Read MCAP recordings (ours, rosbag2's, other tools') as one bag, in log-time order.

Why one linear index instead of trusting the summary: a file cut off by a crash has no
summary, and files from other tools differ in where schemas/channels live. Indexing walks
every record once (cheap: message payloads are not copied), keeps per-file schema and
channel ids apart (ids are per file), and lists topics that have zero messages. A
directory of split files (rosbag2 ``_0.mcap``, ``_1.mcap`` ...) is one bag; messages are
ordered by (log_time, file index, storage order), as rosbag2's sequential reader does.
"""

from __future__ import annotations

import heapq
import logging
import os
import re
from bisect import bisect_left
from collections import OrderedDict
from collections.abc import Iterable, Iterator
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any, BinaryIO, NamedTuple

from mcap.opcode import Opcode
from mcap.records import Channel, Chunk, Header, Message, Metadata, Schema

from .bag_metadata import ROSBAG2_METADATA_KEY, ROSBAG2_METADATA_NAME, parse_bag_metadata
from .chunks import chunk_data, read_cut_chunk, salvage_cut_chunk
from .errors import RecordingError, UnsupportedEncodingError, UnsupportedSchemaError
from .lexer import RECORD_HEAD, LexResult, file_size, index_chunk, lex_file, message_at, parse_body, read_record_at
from .schemas import decoder_for
from .summary_chunks import chunks_after, read_indexed_chunk
from .topic_names import root_qualified, root_qualified_set

if TYPE_CHECKING:  # info imports this module
    from .info import BagInfo

_log = logging.getLogger(__name__)


class RecordedMessage(NamedTuple):
    """One message as stored: unpack as ``topic, typename, log_time_ns, data``."""

    topic: str
    typename: str
    log_time_ns: int
    data: bytes


class DecodedMessage(NamedTuple):
    """One deserialised message: ``topic, typename, log_time_ns, msg``."""

    topic: str
    typename: str
    log_time_ns: int
    msg: Any


@dataclass
class TopicSummary:
    """A topic across all files of the bag (``count`` may be 0)."""

    name: str
    type: str
    count: int
    serialization_format: str
    schema_encoding: str
    offered_qos_profiles: str = ""
    type_hash: str = ""
    size_bytes: int = 0  # serialized message data on this topic (record framing and compression not counted)


@dataclass
class FileIndex:
    """Everything learned from one linear walk of one file."""

    path: Path
    header: Header | None = None
    schemas: dict[int, Schema] = field(default_factory=dict)
    channels: dict[int, Channel] = field(default_factory=dict)
    metadata: list[Metadata] = field(default_factory=list)
    chunk_offsets: list[int] = field(default_factory=list)
    chunk_lengths: list[int] = field(default_factory=list)  # record body lengths as the walk read them
    # (log_time, chunk number or -1, offset (in chunk or file), channel id), in storage order
    entries: list[tuple[int, int, int, int]] = field(default_factory=list)
    payload_bytes: dict[int, int] = field(default_factory=dict)  # channel id -> sum of its messages' data sizes
    attachment_count: int = 0
    lex: LexResult = field(default_factory=LexResult)
    damaged_chunks: list[str] = field(default_factory=list)
    cut_chunk: int | None = None  # number of the chunk salvaged from a cut-off tail, if any
    cut_chunk_note: str = ""
    summary_notes: list[str] = field(default_factory=list)

    @property
    def complete(self) -> bool:
        """True when the file ends with a footer and magic (not cut off)."""
        return self.lex.complete


def index_file(path: Path) -> FileIndex:
    """Walk one file; tolerate a cut-off tail and corrupt chunks (reported, skipped).

    A chunk cut off by the end of the file gives up the complete messages it holds.
    """
    idx = FileIndex(path=path)
    with path.open("rb") as f:
        for lexed in lex_file(f, idx.lex, path=path):
            _take(idx, lexed.opcode, lexed.record, -1, lexed.offset, lexed.length)
        if not idx.lex.complete and idx.header is not None:
            _take_what_follows_the_damage(idx, f)
    if idx.header is None:
        raise RecordingError(f"{path}: no MCAP header record")
    # storage order is the order of the walk; the sort is stable
    idx.entries.sort(key=lambda e: e[0])
    return idx


def _take(idx: FileIndex, opcode: int, record: Any, chunk_no: int, offset: int, length: int = 0) -> None:
    if opcode == Opcode.MESSAGE:
        if isinstance(record, Message):
            channel, log_time, size = record.channel_id, record.log_time, len(record.data)
        else:  # header tuple from index_chunk
            channel, log_time, size = record[0], record[2], record[4]
        idx.entries.append((log_time, chunk_no, offset, channel))
        idx.payload_bytes[channel] = idx.payload_bytes.get(channel, 0) + size
    elif isinstance(record, Schema):
        idx.schemas.setdefault(record.id, record)
    elif isinstance(record, Channel):
        idx.channels.setdefault(record.id, record)
    elif isinstance(record, Chunk) and chunk_no < 0:  # (a chunk inside a chunk is not MCAP: ignored)
        try:
            data = chunk_data(record)
            inner = list(index_chunk(data))
        except RecordingError as exc:
            idx.damaged_chunks.append(f"chunk at offset {offset} skipped: {exc}")
            return
        _take_chunk_records(idx, offset, length, inner)
    elif isinstance(record, Header):
        idx.header = idx.header or record
    elif isinstance(record, Metadata):
        idx.metadata.append(record)
    elif opcode == Opcode.ATTACHMENT:
        idx.attachment_count += 1


def _take_chunk_records(idx: FileIndex, offset: int, length: int, inner: list) -> None:
    number = len(idx.chunk_offsets)
    idx.chunk_offsets.append(offset)
    idx.chunk_lengths.append(length)
    for op, inner_offset, rec in inner:
        _take(idx, op, rec, number, inner_offset)


def _take_what_follows_the_damage(idx: FileIndex, f: BinaryIO) -> None:
    """After a walk that stopped early: the chunks the summary indexes behind that point, else a cut-off chunk."""
    stop = idx.lex.cut_offset if idx.lex.cut_offset is not None else idx.lex.end_offset
    size = file_size(f)
    found = chunks_after(f, size, stop)
    read_whole = set()
    if found is not None:
        for schema in found.schemas:
            idx.schemas.setdefault(schema.id, schema)
        for channel in found.channels:
            idx.channels.setdefault(channel.id, channel)
        idx.summary_notes = list(found.problems)
        for index in found.chunk_indexes:
            try:
                chunk = read_indexed_chunk(f, size, index)
            except RecordingError as exc:
                idx.summary_notes.append(f"indexed chunk at offset {index.chunk_start_offset} skipped: {exc}")
                continue
            _take(idx, Opcode.CHUNK, chunk.chunk, -1, chunk.offset, chunk.length)
            read_whole.add(chunk.offset)
        if read_whole:
            idx.summary_notes.append(f"{len(read_whole)} chunks behind offset {stop} read at the offsets the "
                                     f"summary gives")
    if stop in read_whole:
        return  # the chunk where the walk stopped was read whole
    if idx.lex.cut_opcode == Opcode.CHUNK:
        _take_cut_chunk(idx, f)


def _take_cut_chunk(idx: FileIndex, f: BinaryIO) -> None:
    offset = idx.lex.cut_offset
    assert offset is not None
    body = read_cut_chunk(f, offset, file_size(f))
    try:
        _, records = salvage_cut_chunk(body)
        inner = list(index_chunk(records))
    except RecordingError as exc:
        idx.cut_chunk_note = f"cut-off chunk at offset {offset}: nothing kept ({exc})"
        return
    idx.cut_chunk = len(idx.chunk_offsets)
    _take_chunk_records(idx, offset, len(body), inner)
    kept = sum(1 for op, _, _ in inner if op == Opcode.MESSAGE)
    idx.cut_chunk_note = (f"cut-off chunk at offset {offset}: kept its {kept} complete messages "
                          f"(not CRC-checked: the CRC covers the whole chunk)")


def bag_files(path: str | os.PathLike[str]) -> list[Path]:
    """The storage files of a bag: the file itself, or a directory's ``.mcap`` files in order.

    Order: ``metadata.yaml``'s ``relative_file_paths`` when present, else natural sort (``_2`` < ``_10``).
    """
    p = Path(path)
    if p.is_file():
        return [p]
    if not p.is_dir():
        raise FileNotFoundError(f"path: {p} is neither an MCAP file nor a bag directory")
    meta = p / "metadata.yaml"
    if meta.is_file():
        rel = [p / r for r in _relative_file_paths(meta) if r.endswith(".mcap")]
        if rel and all(r.is_file() for r in rel):
            return rel
    files = sorted(p.glob("*.mcap"), key=lambda q: [int(t) if t.isdigit() else t for t in re.split(r"(\d+)", q.name)])
    if not files:
        raise FileNotFoundError(f"path: no .mcap files in {p}")
    return files


def _relative_file_paths(meta: Path) -> list[str]:
    """``relative_file_paths`` of a bag's ``metadata.yaml``; RecordingError naming the file when malformed."""
    try:
        info = parse_bag_metadata(meta.read_text(encoding="utf-8"))
    except ValueError as exc:  # bad YAML, not a mapping, not UTF-8
        raise RecordingError(f"{meta}: malformed bag metadata: {exc}") from exc
    if not isinstance(info, dict):
        raise RecordingError(f"{meta}: malformed bag metadata: rosbag2_bagfile_information is not a mapping")
    paths = info.get("relative_file_paths", [])
    if not isinstance(paths, list) or not all(isinstance(r, str) for r in paths):
        raise RecordingError(f"{meta}: malformed bag metadata: relative_file_paths must be a list of file names, "
                             f"got {paths!r:.80}")
    return paths


class McapRecording:
    """A bag (one file or a directory of split files) opened for reading.

    Messages come in log-time order; ``cursor()`` offers rosbag2's sequential-reader
    semantics (seek, filter set/reset mid-stream). Damage found while indexing (a cut-off
    tail, chunks skipped for a failed CRC) is in ``problems()`` and, unless
    ``log_problems=False`` (callers that print it themselves), logged as warnings.
    """

    def __init__(self, path: str | os.PathLike[str], *, chunk_cache: int = 4, log_problems: bool = True) -> None:
        self.path = Path(path)
        self.files = [index_file(f) for f in bag_files(path)]
        if log_problems:  # every reader of a damaged file says so (replay, fuse ...), once per problem
            for problem in self.problems():
                _log.warning("recording %s", problem)
        self._cache: OrderedDict[tuple[int, int], bytes] = OrderedDict()
        self._cache_size = chunk_cache
        self._decoders: dict[tuple[int, int], Any] = {}

    def __enter__(self) -> McapRecording:
        return self

    def __exit__(self, *exc: object) -> None:
        self._cache.clear()

    # -- description -----------------------------------------------------------------------
    @property
    def complete(self) -> bool:
        """All files end with a footer (none was cut off)."""
        return all(f.complete for f in self.files)

    def problems(self) -> list[str]:
        """Human-readable damage found while indexing (empty for clean files)."""
        out = []
        for f in self.files:
            if not f.complete:
                out.append(f"{f.path.name}: {f.lex.stop_reason}")
            if f.cut_chunk_note:
                out.append(f"{f.path.name}: {f.cut_chunk_note}")
            notes = [*f.lex.skipped, *f.damaged_chunks, *f.summary_notes,
                     *([f.lex.data_crc_problem] if f.lex.data_crc_problem else [])]
            out.extend(f"{f.path.name}: {note}" for note in notes)
        return out

    def header(self) -> Header:
        """The first file's MCAP header (profile, library)."""
        assert self.files[0].header is not None
        return self.files[0].header

    def topics(self) -> list[TopicSummary]:
        """Every declared topic, zero-message ones included, sorted by name."""
        out: dict[str, TopicSummary] = {}
        for f in self.files:
            counts: dict[int, int] = {}
            for entry in f.entries:
                counts[entry[3]] = counts.get(entry[3], 0) + 1
            for cid, ch in f.channels.items():
                schema = f.schemas.get(ch.schema_id)
                t = out.get(ch.topic)
                if t is None:
                    t = out[ch.topic] = TopicSummary(
                        name=ch.topic, type=schema.name if schema else "", count=0,
                        serialization_format=ch.message_encoding, schema_encoding=schema.encoding if schema else "",
                        offered_qos_profiles=ch.metadata.get("offered_qos_profiles", ""),
                        type_hash=ch.metadata.get("topic_type_hash", ""))
                t.count += counts.get(cid, 0)
                t.size_bytes += f.payload_bytes.get(cid, 0)
        return [out[k] for k in sorted(out)]

    def message_count(self) -> int:
        """Messages in all files."""
        return sum(len(f.entries) for f in self.files)

    def time_range(self) -> tuple[int, int] | None:
        """(first, last) log time in ns, or None for a bag without messages."""
        times = [(f.entries[0][0], f.entries[-1][0]) for f in self.files if f.entries]
        if not times:
            return None
        return min(t[0] for t in times), max(t[1] for t in times)

    def metadata(self) -> dict[str, dict[str, str]]:
        """Metadata records by name; for repeated names (rosbag2 writes twice) the last wins."""
        out: dict[str, dict[str, str]] = {}
        for f in self.files:
            for m in f.metadata:
                out[m.name] = dict(m.metadata)
        return out

    def rosbag2_metadata(self) -> dict[str, Any] | None:
        """The parsed ``rosbag2`` BagMetadata of the last file that has one."""
        text = self.metadata().get(ROSBAG2_METADATA_NAME, {}).get(ROSBAG2_METADATA_KEY)
        if not text:
            return None
        try:
            return parse_bag_metadata(text)
        except ValueError as exc:
            raise RecordingError(f"{self.path}: malformed rosbag2 metadata record: {exc}") from exc

    def info(self) -> BagInfo:
        """A :class:`~tactile_field_ros_msg_adapters.recording.info.BagInfo` (what ``ros2 bag info`` shows)."""
        from .info import bag_info

        return bag_info(self)

    # -- messages --------------------------------------------------------------------------
    def messages(self, topics: Iterable[str] | None = None, start: int | None = None,
                 end: int | None = None) -> Iterator[RecordedMessage]:
        """Messages with ``start <= log_time < end`` on ``topics`` (all if None), in log-time order."""
        wanted = None if topics is None else set([topics] if isinstance(topics, str) else topics)
        for fno, entry, channel, schema in self._merged(wanted, start, end):
            yield RecordedMessage(channel.topic, schema.name if schema else "", entry[0],
                                  self._payload(fno, entry).data)

    def message_records(self, topics: Iterable[str] | None = None, start: int | None = None,
                        end: int | None = None) -> Iterator[tuple[Channel, Schema | None, Message]]:
        """Like :meth:`messages` but with the raw mcap records (publish time, sequence, channel)."""
        wanted = None if topics is None else set([topics] if isinstance(topics, str) else topics)
        for fno, entry, channel, schema in self._merged(wanted, start, end):
            yield channel, schema, self._payload(fno, entry)

    def decoded(self, topics: Iterable[str] | None = None, start: int | None = None, end: int | None = None,
                *, skip_unsupported: bool = False) -> Iterator[DecodedMessage]:
        """Deserialised messages; non-CDR channels raise UnsupportedEncodingError unless skipped."""
        wanted = None if topics is None else set([topics] if isinstance(topics, str) else topics)
        for fno, entry, channel, schema in self._merged(wanted, start, end):
            try:
                decode = self._decoder(fno, channel, schema)
            except (UnsupportedEncodingError, UnsupportedSchemaError):
                if skip_unsupported:
                    continue
                raise
            msg = decode(self._payload(fno, entry).data)
            yield DecodedMessage(channel.topic, schema.name if schema else "", entry[0], msg)

    def cursor(self) -> BagCursor:
        """A rosbag2-style sequential reader over this bag."""
        return BagCursor(self)

    # -- internals ---------------------------------------------------------------------------
    def _merged(self, wanted: set[str] | None, start: int | None, end: int | None):
        streams = [self._file_stream(fno, f, wanted, start, end) for fno, f in enumerate(self.files)]
        # heapq.merge is stable: equal log times keep file order, then storage order.
        return heapq.merge(*streams, key=lambda item: item[1][0])

    def _file_stream(self, fno: int, f: FileIndex, wanted: set[str] | None, start: int | None, end: int | None):
        entries = f.entries
        i = 0 if start is None else bisect_left(entries, start, key=lambda e: e[0])
        # 'a/b' and '/a/b' name one topic: rosbag2 stores fully qualified names, older recordings relative ones.
        qualified = None if wanted is None else root_qualified_set(wanted)
        keep = None if qualified is None else {
            cid for cid, ch in f.channels.items() if root_qualified(ch.topic) in qualified}
        for entry in entries[i:]:
            if end is not None and entry[0] >= end:
                return
            if keep is not None and entry[3] not in keep:
                continue
            channel = f.channels.get(entry[3])
            if channel is None:
                continue  # message on an undeclared channel (damaged file): not attributable
            yield fno, entry, channel, f.schemas.get(channel.schema_id)

    def _payload(self, fno: int, entry: tuple[int, int, int, int]) -> Message:
        f = self.files[fno]
        _, chunk_no, offset, _ = entry
        if chunk_no < 0:
            with f.path.open("rb") as fh:
                opcode, body = read_record_at(fh, offset)
            record = parse_body(opcode, body)
            if not isinstance(record, Message):
                raise RecordingError(f"{f.path}: no message record at offset {offset} (file changed?)")
            return record
        return message_at(self._chunk(fno, chunk_no), offset)

    def _chunk(self, fno: int, chunk_no: int) -> bytes:
        key = (fno, chunk_no)
        data = self._cache.get(key)
        if data is not None:
            self._cache.move_to_end(key)
            return data
        f = self.files[fno]
        offset, length = f.chunk_offsets[chunk_no], f.chunk_lengths[chunk_no]
        with f.path.open("rb") as fh:
            fh.seek(offset + RECORD_HEAD.size)
            body = fh.read(length)  # the length the walk checked against the file
        if len(body) < length:
            raise RecordingError(f"{f.path}: chunk at offset {offset} is gone (file changed since it was opened)")
        if chunk_no == f.cut_chunk:
            data = salvage_cut_chunk(body)[1]
        else:
            record = parse_body(Opcode.CHUNK, body)
            assert isinstance(record, Chunk)
            data = chunk_data(record, validate_crc=False)  # validated while indexing
        self._cache[key] = data
        while len(self._cache) > self._cache_size:
            self._cache.popitem(last=False)
        return data

    def _decoder(self, fno: int, channel: Channel, schema: Schema | None):
        key = (fno, channel.id)
        decoder = self._decoders.get(key)
        if decoder is None:
            try:
                text = schema.data.decode() if schema else ""
            except UnicodeDecodeError as exc:
                raise UnsupportedSchemaError(f"schema {schema.name!r}: its definition is not UTF-8 text") from exc
            decoder = decoder_for(channel.topic, channel.message_encoding, schema.name if schema else "",
                                  schema.encoding if schema else "", text)
            self._decoders[key] = decoder
        return decoder


class BagCursor:
    """rosbag2 SequentialReader semantics: ``has_next``/``read_next``, ``seek``, topic filters.

    Changing the filter continues from the current position; ``seek(t)`` restarts at the
    first message with log_time >= t.
    """

    def __init__(self, recording: McapRecording) -> None:
        self._rec = recording
        self._filter: set[str] | None = None
        self._seek(None)

    def _seek(self, start: int | None) -> None:
        self._it = self._rec._merged(None, start, None)
        self._peeked = None

    def seek(self, timestamp_ns: int) -> None:
        """Next message read is the first with log_time >= ``timestamp_ns``."""
        self._seek(timestamp_ns)

    def set_filter(self, topics: Iterable[str]) -> None:
        """Only yield these topics from now on."""
        self._filter = root_qualified_set([topics] if isinstance(topics, str) else topics)
        if self._peeked is not None and root_qualified(self._peeked[2].topic) not in self._filter:
            self._peeked = None

    def reset_filter(self) -> None:
        """Yield every topic from now on."""
        self._filter = None

    def _advance(self):
        if self._peeked is None:
            for item in self._it:
                if self._filter is None or root_qualified(item[2].topic) in self._filter:
                    self._peeked = item
                    break
        return self._peeked

    def has_next(self) -> bool:
        """Whether another (filtered) message follows."""
        return self._advance() is not None

    def read_next(self) -> RecordedMessage:
        """The next (filtered) message; StopIteration at the end."""
        item = self._advance()
        if item is None:
            raise StopIteration("no more messages")
        self._peeked = None
        fno, entry, channel, schema = item
        return RecordedMessage(channel.topic, schema.name if schema else "", entry[0],
                               self._rec._payload(fno, entry).data)


def open_recording(path: str | os.PathLike[str], *, log_problems: bool = True) -> McapRecording:
    """Open an MCAP file or bag directory for reading."""
    return McapRecording(path, log_problems=log_problems)
