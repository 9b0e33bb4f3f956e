# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Errors raised by the recording reader and writer.

Why: callers must tell "this file is damaged" from "this channel uses an encoding we do
not decode" from "bad argument", and print a message naming the file, topic or field.
"""

from __future__ import annotations


class RecordingError(ValueError):
    """An MCAP file cannot be read (bad magic, not MCAP, no header)."""


class UnsupportedEncodingError(RecordingError):
    """A channel's message encoding (e.g. ``wrong_format``) is not CDR: its bytes are not decoded."""


class UnsupportedSchemaError(RecordingError):
    """A schema cannot be turned into a decoder (unknown schema encoding or unparsable text)."""
