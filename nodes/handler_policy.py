# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What both hosts do when a handler or timer raises: bad input is dropped, a bug is an error.

Why one module: a running node must survive bad input (DESIGN §3: log one line, count, drop, keep
going), but a programming error (AttributeError, TypeError from our code) is not bad input; counted
as a "dropped message" it would look like noisy data and hide the bug. So the exceptions that
mean "this message is bad" are listed here once, and both hosts classify with it: those are
dropped and counted by reason, everything else is logged with its traceback, counted as an error,
and makes the run fail at its end (the local host's ``close()``, the rclpy node's exit status).
"""

from __future__ import annotations

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_msg_adapters.recording.errors import RecordingError


class UndecodableMessage(ValidationError):
    """Serialized bytes that do not decode as the port's type (garbled CDR, or a topic of another type)."""


#: Exceptions that say the input was bad. The adapters and core types raise ValidationError for bad
#: message content; the recording reader raises RecordingError; hosts raise UndecodableMessage for
#: bytes that do not decode.
INPUT_ERRORS: tuple[type[BaseException], ...] = (ValidationError, RecordingError)


def is_input_error(exc: BaseException) -> bool:
    """Whether ``exc`` means "this message (or packet) is bad" rather than "this code is wrong"."""
    return isinstance(exc, INPUT_ERRORS)


def reason(exc: BaseException) -> str:
    """The key a drop or an error is counted under."""
    return type(exc).__name__


class HandlerErrors(RuntimeError):
    """Raised at the end of a run in which handlers failed with programming errors."""
