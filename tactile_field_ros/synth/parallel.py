# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Ordered, bounded parallel map for the capture script (renders and GelSight frames on several cores).

Results come back in input order and at most ``window`` tasks are in flight, so a slow consumer (an
MCAP writer) never makes the workers pile up gigabytes of images. Workers are spawned, not forked,
so a parent that has started threads (torch, BLAS) cannot deadlock them. With ``workers <= 1`` the
map runs in-process, which is what the tests use.

A worker stops within :data:`PARENT_POLL_S` once its parent is gone: a parent killed by a signal never
shuts its pool down, and orphaned workers would otherwise finish (and write) work nobody collects, after
the user stopped the job.
"""

from __future__ import annotations

import multiprocessing
import os
import threading
import time
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from concurrent.futures import Future, ProcessPoolExecutor
from typing import Any

_STATE: dict[str, Any] = {}
#: How often a worker checks that the process that started it still exists.
PARENT_POLL_S = 0.5


def _exit_with_parent(parent: int) -> None:
    while True:
        time.sleep(PARENT_POLL_S)
        if os.getppid() != parent:
            os._exit(1)


def _init(state: dict[str, Any], parent: int) -> None:
    _STATE.clear()
    _STATE.update(state)
    threading.Thread(target=_exit_with_parent, args=(parent,), daemon=True, name="exit-with-parent").start()


def _apply(fn: Callable[[dict[str, Any], Any], Any], item: Any) -> Any:
    return fn(_STATE, item)


def ordered_map(fn: Callable[[dict[str, Any], Any], Any], items: Iterable[Any], state: dict[str, Any], workers: int,
                window: int | None = None) -> Iterator[Any]:
    """Yield ``fn(state, item)`` for each item, in order.

    ``state`` holds the inputs shared by all items (sent once to each worker); ``fn`` must be a
    module-level function so that it can be sent to a worker.
    """
    if workers <= 1:
        for item in items:
            yield fn(state, item)
        return
    window = window or 2 * workers
    ctx = multiprocessing.get_context("spawn")
    with ProcessPoolExecutor(max_workers=workers, mp_context=ctx, initializer=_init,
                             initargs=(state, os.getpid())) as pool:
        pending: deque[Future] = deque()
        for item in items:
            pending.append(pool.submit(_apply, fn, item))
            if len(pending) >= window:
                yield pending.popleft().result()
        while pending:
            yield pending.popleft().result()
