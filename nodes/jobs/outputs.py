# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Output files of the subcommands: refused before the work if they cannot be written, never left half-written.

A command that fails (bad input later on, a full disk, Ctrl-C) must not leave a file that looks
finished, so each output is written under a temporary name beside it and renamed into place only
when complete (a rename within one directory is atomic on POSIX).

A helper module (leading underscore: not a subcommand).
"""

from __future__ import annotations

import contextlib
import errno
import os
from collections.abc import Iterator
from pathlib import Path

#: Appended to an output's name while it is being written; no reader globs for it.
PARTIAL_SUFFIX = ".partial"


def check_output_file(path: str | os.PathLike[str]) -> Path:
    """``path`` as a Path if it can become a regular file; else the OSError that writing it would raise.

    Checked before a long job starts, so that a typo in ``--out`` costs nothing: a directory, a
    path under a regular file (ENOTDIR) or a symlink loop (ELOOP) are refused here.
    """
    path = Path(path)
    try:
        if path.is_dir():
            raise IsADirectoryError(errno.EISDIR, os.strerror(errno.EISDIR), str(path))
        path.stat()
    except FileNotFoundError:
        check_output_dir(path.parent)
    return path


def check_output_dir(path: str | os.PathLike[str]) -> Path:
    """``path`` as a Path if it is, or can be made, a directory; else the OSError that ``mkdir`` would raise."""
    path = Path(path)
    for parent in (path, *path.parents):
        try:
            if parent.is_dir():
                return path
            parent.stat()
        except FileNotFoundError:
            continue
        raise NotADirectoryError(errno.ENOTDIR, os.strerror(errno.ENOTDIR), str(parent))
    return path


def partial_path(path: Path) -> Path:
    """Where ``path`` is written until it is complete: same directory, same suffix, marked partial.

    The suffix is kept because some writers insist on it (safetensors files, ``np.savez``).
    """
    return path.with_name(f"{path.stem}{PARTIAL_SUFFIX}{path.suffix}")


@contextlib.contextmanager
def atomic_output(path: str | os.PathLike[str]) -> Iterator[Path]:
    """Yield a temporary path to write; rename it to ``path`` on success, delete it on any failure."""
    final = check_output_file(path)
    final.parent.mkdir(parents=True, exist_ok=True)
    temporary = partial_path(final)
    try:
        yield temporary
        os.replace(temporary, final)
    except OSError as exc:
        temporary.unlink(missing_ok=True)
        if exc.filename is None and exc.strerror:  # a failed write() names no file: name the output
            raise OSError(exc.errno, exc.strerror, str(final)) from exc
        raise
    except BaseException:
        temporary.unlink(missing_ok=True)
        raise
