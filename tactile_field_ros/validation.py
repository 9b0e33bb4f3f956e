# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Input checks shared by the core types.

Every core type validates itself on construction so that a bad message is refused where it enters,
with an error that names the field and the problem, instead of failing deep inside a planner.
"""

from __future__ import annotations

import dataclasses
import json
import math
import types
import typing
import zipfile
from collections.abc import Sequence

import numpy as np


class ValidationError(ValueError):
    """Data that a core type refuses: the message names the field and what is wrong with it."""


#: What ``np.load`` raises for a damaged ``.npz``: an empty file (EOFError), a cut-off or non-zip one
#: (BadZipFile), pickled or malformed arrays (ValueError), an unreadable one (OSError).
NPZ_READ_ERRORS: tuple[type[Exception], ...] = (OSError, ValueError, EOFError, zipfile.BadZipFile)


def as_array(
    value: object,
    field: str,
    *,
    shape: Sequence[int | None] | None = None,
    ndim: int | None = None,
    dtype: np.dtype | type | None = None,
) -> np.ndarray:
    """Convert to an ndarray and check its shape (``None`` entries match any size) and rank."""
    try:
        arr = np.asarray(value) if dtype is None else np.asarray(value, dtype=dtype)
    except (TypeError, ValueError) as exc:
        raise ValidationError(f"{field}: cannot convert to an array of {dtype}: {exc}") from exc
    if ndim is not None and arr.ndim != ndim:
        raise ValidationError(f"{field}: expected a {ndim}-D array, got shape {arr.shape}")
    if shape is not None:
        if arr.ndim != len(shape) or any(want is not None and got != want for got, want in zip(arr.shape, shape)):
            want_txt = "(" + ", ".join("N" if s is None else str(s) for s in shape) + ")"
            raise ValidationError(f"{field}: expected shape {want_txt}, got {arr.shape}")
    return arr


def as_finite_array(
    value: object,
    field: str,
    *,
    shape: Sequence[int | None] | None = None,
    ndim: int | None = None,
    dtype: np.dtype | type = np.float64,
) -> np.ndarray:
    """Like :func:`as_array` for floating data, and refuse NaN or infinite entries."""
    arr = as_array(value, field, shape=shape, ndim=ndim, dtype=dtype)
    if not np.all(np.isfinite(arr)):
        bad = int(np.count_nonzero(~np.isfinite(arr)))
        raise ValidationError(f"{field}: {bad} non-finite value(s) (NaN or inf)")
    return arr


def check_stamp(value: object, field: str = "stamp") -> int:
    """Return a stamp as a Python int of nanoseconds, refusing floats, negatives and non-integers.

    Floats are refused because a float of seconds silently loses nanoseconds past 2^53 ns (~104 days).
    """
    if isinstance(value, bool) or not isinstance(value, int | np.integer):
        raise ValidationError(f"{field}: expected integer nanoseconds, got {type(value).__name__} {value!r}")
    stamp = int(value)
    if stamp < 0:
        raise ValidationError(f"{field}: must be >= 0 ns, got {stamp}")
    return stamp


def check_frame_id(value: object, field: str = "frame_id") -> str:
    """Frames are non-empty strings without whitespace (tf2 refuses those too)."""
    if not isinstance(value, str) or not value or any(c.isspace() for c in value):
        raise ValidationError(f"{field}: expected a non-empty frame name without spaces, got {value!r}")
    return value


def check_range(value: np.ndarray, field: str, low: float, high: float) -> None:
    """Refuse values outside the closed interval [low, high]."""
    if value.size and (float(value.min()) < low or float(value.max()) > high):
        raise ValidationError(
            f"{field}: values must lie in [{low}, {high}], got [{float(value.min()):.6g}, {float(value.max()):.6g}]"
        )


def json_object(text: str, where: str) -> dict:
    """Parse JSON text that must hold an object; every way it can fail is a ValidationError naming ``where``.

    Text from a file is untrusted: invalid JSON, JSON nested past the parser's recursion limit, or a
    value that is not an object would otherwise surface as JSONDecodeError, RecursionError or a
    TypeError far from the file.
    """
    try:
        value = json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValidationError(f"{where}: not valid JSON: {exc}") from exc
    except RecursionError:  # the parser recurses once per nesting level
        raise ValidationError(f"{where}: not valid JSON: nested too deeply to parse") from None
    if not isinstance(value, dict):
        raise ValidationError(f"{where}: expected a JSON object, got {type(value).__name__}")
    return value


def check_field_types(instance: object, prefix: str) -> None:
    """Refuse dataclass fields whose values do not have their annotated types, naming the field.

    For configs read from files (YAML, JSON): a value of the wrong type there would otherwise
    surface far away as a TypeError. Understands the annotations configs use: ``int``, ``float``
    (an int is accepted; NaN and inf are not), ``bool``, ``str``, ``X | None``, ``list[X]``,
    ``tuple[X, ...]``, ``dict[K, V]`` (YAML gives lists for tuples) and ``Any``.
    """
    hints = typing.get_type_hints(type(instance))
    for f in dataclasses.fields(instance):  # type: ignore[arg-type]
        value = getattr(instance, f.name)
        hint = hints.get(f.name, typing.Any)
        if not _has_type(value, hint):
            shown = repr(value) if len(repr(value)) <= 80 else repr(value)[:77] + "..."
            raise ValidationError(f"{prefix} {f.name}: expected {_type_name(hint)}, got {shown}")


def _has_type(value: object, hint: object) -> bool:
    """Whether ``value`` fits the annotation ``hint`` (see :func:`check_field_types`)."""
    if hint is typing.Any:
        return True
    if hint is type(None):
        return value is None
    origin, args = typing.get_origin(hint), typing.get_args(hint)
    if origin in (typing.Union, types.UnionType):
        return any(_has_type(value, a) for a in args)
    if hint is float:
        return isinstance(value, int | float) and not isinstance(value, bool) and math.isfinite(value)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    if origin is list:
        return isinstance(value, list | tuple) and (not args or all(_has_type(v, args[0]) for v in value))
    if origin is tuple:
        if not isinstance(value, list | tuple):
            return False
        if len(args) == 2 and args[1] is Ellipsis:
            return all(_has_type(v, args[0]) for v in value)
        return not args or (len(value) == len(args) and all(_has_type(v, a) for v, a in zip(value, args)))
    if origin is dict:
        return isinstance(value, dict) and (not args or all(
            _has_type(k, args[0]) and _has_type(v, args[1]) for k, v in value.items()))
    if isinstance(hint, type):
        return isinstance(value, hint)
    return True  # an annotation this checker does not know is not checked


def _type_name(hint: object) -> str:
    if isinstance(hint, type) and typing.get_origin(hint) is None:
        return {"float": "a finite number", "int": "an integer", "str": "a string", "bool": "a bool"}.get(
            hint.__name__, hint.__name__)
    return str(hint).replace("typing.", "")
