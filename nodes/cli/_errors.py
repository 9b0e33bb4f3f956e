# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The command-line tool's error policy: which failures are the input's or the machine's, and their one line.

An expected failure (a bad or unreadable file, a full disk, no memory, a device that is not there)
is the user's to fix, so it becomes one line naming the problem and exit status 1. Anything else is
a bug in the package: it keeps its traceback, followed by a line saying so, and exit status 70
(``EX_SOFTWARE`` of sysexits.h) so scripts can tell the two apart.

A helper module (leading underscore: not a subcommand).
"""

from __future__ import annotations

import importlib.util
import json
import os
import re
import sys
import zipfile
import zlib

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_nodes.share import PYTHON_PACKAGES

#: Exit status of an expected failure (bad input, unreadable or unwritable file, no memory or device).
EXIT_FAILURE = 1
#: Exit status of a bug (sysexits.h ``EX_SOFTWARE``).
EXIT_INTERNAL_ERROR = 70
#: Exit status after Ctrl-C (128 + SIGINT), as shells report it.
EXIT_INTERRUPTED = 130

#: Always expected: the package's ValidationError (RecordingError is a ValueError raised by the
#: package), text and JSON decoding; OSError covers missing, unreadable, is-a-directory, permission
#: and disk-full.
_EXPECTED: tuple[type[BaseException], ...] = (
    ValidationError, UnicodeDecodeError, json.JSONDecodeError, OSError, MemoryError, EOFError, zipfile.BadZipFile,
    zlib.error,
)

#: Where the package's code lives: a plain ValueError raised there is a refusal of its input; one
#: raised inside numpy, torch or another library (a shape mismatch, say) is a bug of the caller.
_PACKAGE_DIRS = tuple(
    os.path.join(location, "")
    for name in PYTHON_PACKAGES
    for spec in (importlib.util.find_spec(name),) if spec is not None
    for location in spec.submodule_search_locations or ()
)

#: torch raises a wrong or absent device as a plain RuntimeError/AssertionError; these are its messages.
_TORCH_DEVICE_MESSAGE = re.compile(
    r"^(Expected one of .* device type at start of device string"
    r"|Invalid device string"
    r"|Torch not compiled with \w+ enabled"
    r"|No CUDA GPUs are available"
    r"|Found no NVIDIA driver"
    r"|CUDA error"
    r"|Could not run '[^']+' with arguments from the '(?!CPU)\w+' backend)"
)


#: Python before 3.13 reports a symlink loop met by ``Path.resolve(strict=True)`` as this RuntimeError
#: (3.13 raises OSError ELOOP): a bad path, not a bug.
_SYMLINK_LOOP_MESSAGE = re.compile(r"^Symlink loop from ")


def _library_errors() -> tuple[type[BaseException], ...]:
    """Error classes of the recording layer and heavy libraries, looked up only if something imported them."""
    found: list[type[BaseException]] = []
    for module, names in (("tactile_field_ros_msg_adapters.recording.errors", ("RecordingError",)),
                          ("yaml", ("YAMLError",)),
                          ("safetensors", ("SafetensorError",)),
                          ("torch", ("OutOfMemoryError", "AcceleratorError"))):
        loaded = sys.modules.get(module)
        for name in names:
            cls = getattr(loaded, name, None) if loaded is not None else None
            if isinstance(cls, type) and issubclass(cls, BaseException):
                found.append(cls)
    return tuple(found)


def is_expected(exc: BaseException) -> bool:
    """True for a failure of the input, the files or the machine; False for a bug."""
    if isinstance(exc, _EXPECTED + _library_errors()):
        return True
    if isinstance(exc, ValueError):
        return _raised_by_the_package(exc)
    if type(exc) is RuntimeError and _SYMLINK_LOOP_MESSAGE.match(str(exc)):
        return True
    return ("torch" in sys.modules and isinstance(exc, RuntimeError | AssertionError)
            and bool(_TORCH_DEVICE_MESSAGE.match(str(exc))))


def _raised_by_the_package(exc: BaseException) -> bool:
    """Whether the innermost frame of ``exc``'s traceback is the package's own code (its ``raise``)."""
    tb = exc.__traceback__
    if tb is None:
        return True  # never raised (built and handed over): nothing says it is a library's
    while tb.tb_next is not None:
        tb = tb.tb_next
    return tb.tb_frame.f_code.co_filename.startswith(_PACKAGE_DIRS)


def _describe(exc: BaseException) -> str:
    """The message of an expected failure, for people: what went wrong, on which file."""
    if isinstance(exc, OSError) and exc.strerror:
        names = [str(n) for n in (exc.filename, exc.filename2) if n is not None]
        return ": ".join([*names, exc.strerror]) if names else exc.strerror
    text = str(exc)
    if isinstance(exc, MemoryError):
        return f"out of memory{': ' + text if text else ''}"
    if isinstance(exc, EOFError):
        return f"unexpected end of input{': ' + text if text else ''}"
    return text or type(exc).__name__


def one_line(text: str) -> str:
    """``text`` with its line breaks (YAML and torch write several) folded into one line."""
    return re.sub(r"\s*\n\s*", " ", text.strip())


def error_line(command: str, exc: BaseException) -> str:
    """The one line printed for an expected failure of ``command``."""
    return f"tactile-field {command}: error: {one_line(_describe(exc))}"


def internal_error_line(command: str, exc: BaseException) -> str:
    """The line printed after the traceback of a bug."""
    return (f"tactile-field {command}: internal error (a bug, not your input): please report it with the "
            f"traceback above: {type(exc).__name__}: {one_line(str(exc))}")
