# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Turn an MCAP schema into a CDR decoder, including rosbag2's service-event schemas.

Why: files carry their own definitions, which may differ from Jazzy's (older rosbag2
versions) or be absent from it (test_msgs). Decoders are keyed by the schema's *content*
(name, encoding, text), never by its id, because ids are per file (the wbag trap).
rosbag2 Jazzy stores the raw ``.srv`` text for ``*_Event`` channels; the event message is
synthesised here as ``service_msgs/ServiceEventInfo info; Request[<=1] request;
Response[<=1] response``, the layout rclcpp's service introspection publishes.
"""

from __future__ import annotations

import re
from collections.abc import Callable
from functools import lru_cache
from typing import Any

from rosbags.typesys import Stores, get_typestore
from rosbags.typesys.store import Typestore

from .. import typestore as ts
from .errors import UnsupportedEncodingError, UnsupportedSchemaError

Decoder = Callable[[bytes], Any]

_SEPARATOR = re.compile(r"^={3,}\s*$", re.MULTILINE)
_SRV_SPLIT = re.compile(r"^---\s*$", re.MULTILINE)


def is_service_event_schema(name: str, text: str) -> bool:
    """A rosbag2 service-event schema: ``pkg/srv/X_Event`` whose text is ``.srv`` (has ``---``)."""
    first = _SEPARATOR.split(text, maxsplit=1)[0]
    return "/srv/" in name and name.endswith("_Event") and bool(_SRV_SPLIT.search(first))


def service_event_definitions(name: str, text: str) -> tuple[str, dict[str, Any]]:
    """Rosbags type trees for ``X_Event``, ``X_Request`` and ``X_Response`` from a ``.srv`` schema.

    Returns (internal event typename, types). rosbags only names ``pkg/msg/T`` types, so the
    ``srv`` namespace is mapped to ``pkg/msg/X_Event`` inside the private decoding store.
    """
    base = name[: -len("_Event")].replace("/srv/", "/msg/")
    blocks = _SEPARATOR.split(text)
    request_text, response_text = _SRV_SPLIT.split(blocks[0], maxsplit=1)
    deps = "".join("=" * 80 + b for b in blocks[1:])
    types: dict[str, Any] = {}
    types.update(ts.parse_definition(f"{base}_Request", request_text + deps))
    types.update(ts.parse_definition(f"{base}_Response", response_text + deps))
    event_text = (
        "service_msgs/msg/ServiceEventInfo info\n"
        f"{base}_Request[<=1] request\n"
        f"{base}_Response[<=1] response\n"
    )
    types.update(ts.parse_definition(f"{base}_Event", event_text))
    return f"{base}_Event", types


def _private_store(types: dict[str, Any]) -> Typestore:
    """A store holding exactly the file's definitions, plus Jazzy types they reference."""
    store = get_typestore(Stores.EMPTY)
    needed = dict(types)
    pending = list(types.values())
    while pending:
        _, fields = pending.pop()
        for _, (_, spec) in fields:
            for ref in _type_refs(spec):
                if ref not in needed and ref in ts.TYPESTORE.fielddefs:
                    needed[ref] = ts.TYPESTORE.fielddefs[ref]
                    pending.append(needed[ref])
    store.register(needed)
    return store


def _type_refs(spec: Any) -> list[str]:
    if isinstance(spec, str):
        return [spec]
    if isinstance(spec, tuple):
        return [r for item in spec for r in _type_refs(item)]
    return []


def _is_jazzy_type(typename: str) -> bool:
    """Whether the Jazzy store knows ``typename``.

    A name that is no type name at all (a garbled schema, or ``''`` for a missing one) is not known.
    """
    try:
        return ts.has_type(typename)
    except ValueError:  # normalize_typename's refusal of a malformed name
        return False


@lru_cache(maxsize=256)
def _decoder(name: str, encoding: str, text: str) -> tuple[Typestore, str]:
    typename = ts.normalize_typename(name) if name.count("/") == 1 else name
    if encoding in ("", "unknown") or (not text.strip() and _is_jazzy_type(typename)):
        if _is_jazzy_type(typename):
            return ts.TYPESTORE, ts.normalize_typename(typename)
        raise UnsupportedSchemaError(f"schema {name!r}: no definition in the file and not a Jazzy type")
    if encoding == "ros2msg" and not text.strip():
        # An empty .msg (e.g. test_msgs/Empty) is a valid definition: a struct with no fields.
        return _private_store({typename: ([], [])}), typename
    if encoding != "ros2msg":
        raise UnsupportedSchemaError(f"schema {name!r}: schema encoding {encoding!r} is not supported (ros2msg only)")
    try:
        if is_service_event_schema(typename, text):
            typename, types = service_event_definitions(typename, text)
        else:
            types = ts.parse_definition(typename, text)
        return _private_store(types), typename
    except Exception as exc:
        raise UnsupportedSchemaError(f"schema {name!r}: cannot build a decoder: {exc}") from exc


def decoder_for(topic: str, message_encoding: str, schema_name: str, schema_encoding: str,
                schema_text: str) -> Decoder:
    """Return ``bytes -> message`` for one channel, or raise a clean Unsupported* error."""
    if message_encoding != "cdr":
        raise UnsupportedEncodingError(
            f"topic {topic!r}: message encoding {message_encoding!r} is not supported (cdr only)"
        )
    store, typename = _decoder(schema_name, schema_encoding, schema_text)

    def decode(data: bytes) -> Any:
        try:
            return store.deserialize_cdr(data, typename)
        except Exception as exc:
            raise UnsupportedSchemaError(f"topic {topic!r}: cannot decode {len(data)} bytes as {typename}: {exc}") \
                from exc

    return decode
