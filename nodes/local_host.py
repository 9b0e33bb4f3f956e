# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The local host: runs a set of components in one process, time-ordered and deterministic.

It stands in for the ROS graph on machines without ROS (DESIGN §1, §3). Messages from sources (an
MCAP replay, the synthetic world) and from the components themselves are delivered in timestamp
order through one priority queue, so a run is reproducible bit for bit. In-process messages stay
core objects (no copies); raw CDR from recordings is decoded once per message through
``msg_adapters``; with ``strict_cdr=True`` every in-process message also takes the CDR round trip a
real middleware would impose, which the tests use to show both paths agree.

A handler that raises on bad input (``tactile_field_ros_nodes.handler_policy``) has that message dropped, counted by
reason and logged in one line, and the host keeps going; any other exception is a bug: it is logged
with its traceback, counted in ``HostStats.errors``, and ``close()`` raises ``HandlerErrors`` once
everything is flushed, so a run (and a test) with a bug never passes silently. ``close()`` (also on
errors and Ctrl-C, via the context manager) shuts the components down and flushes every sink.
"""

from __future__ import annotations

import heapq
import itertools
import logging
from collections import Counter
from collections.abc import Callable, Iterable, Iterator, Mapping
from dataclasses import dataclass, field
from typing import Any, Protocol

from tactile_field_ros.validation import ValidationError
from tactile_field_ros_msg_adapters import registry, typestore
from tactile_field_ros_nodes.component import Component, In
from tactile_field_ros_nodes.handler_policy import HandlerErrors, UndecodableMessage, is_input_error, reason
from tactile_field_ros_nodes.names import (
    ROOT_NAMESPACE,
    Remap,
    node_identity,
    parse_remaps,
    recorded_topic_name,
    resolve_topic_name,
)

log = logging.getLogger("tactile_field_ros.local_host")


@dataclass(frozen=True)
class RawMessage:
    """A serialized message as read from a recording: CDR bytes with their ROS type name."""

    typename: str
    data: bytes


class Sink(Protocol):
    """Something that consumes messages (e.g. the MCAP recorder)."""

    def wants(self, topic: str) -> bool:
        """Whether this sink takes messages on ``topic``."""

    def write(self, topic: str, typename: str, stamp_ns: int, payload: Any) -> None:
        """Consume one message: ``payload`` is a core object or a :class:`RawMessage`."""

    def close(self) -> None:
        """Flush and release resources."""


@dataclass
class HostStats:
    """What a run did: messages delivered, dropped as bad input and failed by bugs.

    ``dropped`` and ``errors`` are keyed by (node, topic, exception type); a timer's topic is
    ``<timer>``.
    """

    delivered: Counter = field(default_factory=Counter)
    published: Counter = field(default_factory=Counter)
    dropped: Counter = field(default_factory=Counter)
    errors: Counter = field(default_factory=Counter)
    timer_calls: Counter = field(default_factory=Counter)

    @property
    def dropped_total(self) -> int:
        """All dropped messages."""
        return sum(self.dropped.values())

    @property
    def errors_total(self) -> int:
        """All handler and timer calls that failed with a programming error."""
        return sum(self.errors.values())


def message_stamp(msg: Any) -> int | None:
    """The stamp a core message carries, if any (PlannedPath carries one per waypoint)."""
    stamp = getattr(msg, "stamp", None)
    if stamp is None and getattr(msg, "stamps", None) is not None and len(msg.stamps):
        stamp = int(msg.stamps[0])
    return None if stamp is None else int(stamp)


@dataclass
class _Subscription:
    component: Component
    port: In
    handler: Callable[[Any], None]


class LocalHost:
    """Runs components in one process; see the module docstring."""

    def __init__(
        self,
        components: Iterable[Component],
        *,
        remap: Mapping[str, str] | Iterable[str | Remap] | None = None,
        strict_cdr: bool = False,
        fail_on_errors: bool = True,
    ) -> None:
        self.components = list(components)
        self.remap = parse_remaps(remap)  # ROS 2 rules: 'a:=b', 'node:a:=b', '__ns:=/robot'
        self.strict_cdr = strict_cdr
        self.fail_on_errors = fail_on_errors
        self.stats = HostStats()
        self.now_ns = 0
        self._queue: list[tuple[int, int, str, str, Any, Any]] = []
        self._seq = itertools.count()
        self._sources: list[Iterator[tuple[str, int, Any]]] = []
        self._live_sources = 0
        self._sinks: list[Sink] = []
        self._subs: dict[str, list[_Subscription]] = {}
        self._topic_types: dict[str, str] = {}
        self._topic_qos: dict[str, str] = {}
        self._closed = False
        self._started = False
        self._timers_scheduled = False
        names = [c.name for c in self.components]
        if len(set(names)) != len(names):
            raise ValueError(f"local host: node names must be unique, got {names}")
        for comp in self.components:
            self._wire(comp)

    # -- wiring ------------------------------------------------------------------------------

    def topic(self, name: str, node: str | None = None) -> str:
        """The fully qualified topic ``name`` resolves to, as rcl resolves it (``tactile_field_ros_nodes.names``).

        A port's name (``node`` given) resolves for that node: its namespace (``__ns:=`` rules), ``~``
        and the remapping rules. A recorded name (no node) is in the root namespace: rosbag2's
        ``/a/b`` stays, our older recordings' ``a/b`` becomes ``/a/b``, a name no ROS 2 topic can
        have stays as it is (no port can match it; sinks still get it).
        """
        if node is None:
            try:
                return recorded_topic_name(name)
            except ValidationError:
                return name
        ident = node_identity(node, ROOT_NAMESPACE, self.remap)
        return resolve_topic_name(name, ident.name, ident.namespace, self.remap)

    def _wire(self, comp: Component) -> None:
        for attr, port in comp.inputs().items():
            topic = self.topic(port.topic, comp.name)
            self._subs.setdefault(topic, []).append(_Subscription(comp, port, comp.handler(attr)))
            self._topic_types.setdefault(topic, port.ros_type or registry.default_typename(port.msg_type))
            self._topic_qos.setdefault(topic, port.qos)
        for attr, port in comp.outputs().items():
            topic = self.topic(port.topic, comp.name)
            typename = port.ros_type or registry.default_typename(port.msg_type)
            self._topic_types[topic] = typename
            self._topic_qos[topic] = port.qos
            comp.connect(attr, self._publisher(comp, topic, typename))

    def _publisher(self, comp: Component, topic: str, typename: str) -> Callable[[Any], None]:
        def publish(msg: Any) -> None:
            stamp = message_stamp(msg)
            # A message stamped in the past is delivered now: time never runs backwards in the queue.
            when = self.now_ns if stamp is None else max(stamp, self.now_ns)
            self.stats.published[topic] += 1
            self._push(when, topic, typename, msg, origin=comp.name)

        return publish

    def add_source(self, messages: Iterable[tuple[str, int, Any]]) -> None:
        """Add a time-ordered stream of ``(topic, stamp_ns, payload)``; payload is core or RawMessage."""
        it = iter(messages)
        self._sources.append(it)
        self._live_sources += 1
        self._pull(it)

    def add_sink(self, sink: Sink) -> None:
        """Add a consumer that sees every message on the topics it wants."""
        self._sinks.append(sink)

    def topic_types(self) -> dict[str, str]:
        """ROS type of each topic known so far (from ports and sources)."""
        return dict(self._topic_types)

    def topic_qos(self, topic: str, default: str = "reliable") -> str:
        """QoS class of a topic as its publishing (or subscribing) port declares it."""
        return self._topic_qos.get(topic, default)

    # -- the queue ---------------------------------------------------------------------------

    def _push(self, when: int, topic: str, typename: str, payload: Any, origin: Any) -> None:
        heapq.heappush(self._queue, (when, next(self._seq), topic, typename, payload, origin))

    def _pull(self, source: Iterator[tuple[str, int, Any]]) -> None:
        try:
            topic, stamp, payload = next(source)
        except StopIteration:
            self._live_sources -= 1
            return
        topic = self.topic(topic)
        if isinstance(payload, RawMessage):
            typename = payload.typename
        else:
            typename = self._topic_types.get(topic) or registry.typename_of(payload)
        self._topic_types.setdefault(topic, typename)
        self._push(int(stamp), topic, typename, payload, origin=source)

    def _schedule_timers(self, start_ns: int) -> None:
        for comp in self.components:
            if comp.timer_period_s:
                self._push(start_ns, "", "", None, origin=("timer", comp))

    # -- running -----------------------------------------------------------------------------

    def start(self) -> None:
        """Call every component's ``on_start`` (once)."""
        if not self._started:
            self._started = True
            for comp in self.components:
                comp.on_start()

    def run(self, *, until_ns: int | None = None, progress: Callable[[int], None] | None = None) -> HostStats:
        """Deliver queued messages in time order until the queue (and every source) is drained.

        Timers fire while a source still has messages (or up to ``until_ns``), so a run ends.
        """
        self.start()
        if not self._timers_scheduled:
            self._timers_scheduled = True
            self._schedule_timers(self._queue[0][0] if self._queue else self.now_ns)
        while self._queue:
            when, _, topic, typename, payload, origin = heapq.heappop(self._queue)
            if until_ns is not None and when > until_ns:
                heapq.heappush(self._queue, (when, next(self._seq), topic, typename, payload, origin))
                break
            is_timer = isinstance(origin, tuple) and bool(origin) and origin[0] == "timer"
            if is_timer and self._live_sources == 0 and until_ns is None:
                continue  # the traffic ended before this tick: the run is over for timers
            self.now_ns = max(self.now_ns, when)
            if is_timer:
                self._fire_timer(origin[1], until_ns)
                continue
            if isinstance(origin, Iterator):
                self._pull(origin)
            self._deliver(topic, typename, when, payload)
            if progress is not None:
                progress(1)
        return self.stats

    def _handler_failed(self, node: str, topic: str, stamp: int, exc: Exception) -> None:
        """Count and log a failed handler or timer call: a drop for bad input, an error for a bug."""
        key = (node, topic, reason(exc))
        if is_input_error(exc):
            self.stats.dropped[key] += 1
            log.warning("%s: dropped message on %s at %d ns: %s: %s", node, topic, stamp, reason(exc), exc)
        else:
            self.stats.errors[key] += 1
            log.error("%s: bug in the handler of %s at %d ns", node, topic, stamp, exc_info=exc)

    def _fire_timer(self, comp: Component, until_ns: int | None) -> None:
        self.stats.timer_calls[comp.name] += 1
        try:
            comp.on_timer(self.now_ns)
        except Exception as exc:  # noqa: BLE001 - classified: a failing timer must not stop the graph
            self._handler_failed(comp.name, "<timer>", self.now_ns, exc)
        period = int(round(comp.timer_period_s * 1e9))
        if self._live_sources > 0 or (until_ns is not None and self.now_ns + period <= until_ns):
            self._push(self.now_ns + period, "", "", None, origin=("timer", comp))

    def _deliver(self, topic: str, typename: str, stamp: int, payload: Any) -> None:
        for sink in self._sinks:
            if sink.wants(topic):
                sink.write(topic, typename, stamp, payload)
        subs = self._subs.get(topic, ())
        decoded: dict[type, Any] = {}
        for sub in subs:
            try:
                msg = self._as_core(payload, typename, sub.port.msg_type, decoded)
                sub.handler(msg)
            except Exception as exc:  # noqa: BLE001 - classified: dropped as bad input or counted as a bug
                self._handler_failed(sub.component.name, topic, stamp, exc)
                continue
            self.stats.delivered[topic] += 1

    def _as_core(self, payload: Any, typename: str, core_type: type, cache: dict[type, Any]) -> Any:
        if core_type in cache:
            return cache[core_type]
        if isinstance(payload, RawMessage):
            msg = _decode_recorded(payload, core_type)
        elif self.strict_cdr:
            msg = registry.decode(registry.encode(payload, typename), typename, core_type)
        else:
            msg = payload
        if not isinstance(msg, core_type):
            raise TypeError(f"expected {core_type.__name__}, got {type(msg).__name__}")
        cache[core_type] = msg
        return msg

    # -- shutdown ----------------------------------------------------------------------------

    def _raise_for_errors(self) -> None:
        if self.fail_on_errors and self.stats.errors:
            counts = ", ".join(f"{node} on {topic}: {n} x {kind}"
                               for (node, topic, kind), n in sorted(self.stats.errors.items()))
            raise HandlerErrors(f"local host: {self.stats.errors_total} handler call(s) failed with a "
                                f"programming error (tracebacks logged): {counts}")

    def close(self) -> None:
        """Shut components down and flush every sink (idempotent).

        Raises the first sink's failure as it was raised (a full disk stays an OSError), else
        ``HandlerErrors`` when handlers failed with programming errors.
        """
        if self._closed:
            return
        self._closed = True
        for comp in self.components:
            try:
                comp.on_shutdown()
            except Exception as exc:  # noqa: BLE001 - classified like a handler; the rest still shut down
                self._handler_failed(comp.name, "<shutdown>", self.now_ns, exc)
        # Messages published during shutdown (e.g. a final field) still reach the sinks.
        self.run()
        _close_all(self._sinks)
        self._raise_for_errors()

    def __enter__(self) -> LocalHost:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()


def _close_all(sinks: Iterable[Sink]) -> None:
    """Close every sink, then raise the first failure as it was raised.

    Its type is kept so that the caller can tell a full disk (OSError: one line) from a bug in a
    sink (traceback); a later sink's failure is added to it as a note.
    """
    first: Exception | None = None
    for sink in sinks:
        try:
            sink.close()
        except Exception as exc:  # noqa: BLE001 - the others still flush; the first is re-raised below
            if first is None:
                first = exc
            else:
                first.add_note(f"closing {type(sink).__name__} also failed: {type(exc).__name__}: {exc}")
    if first is not None:
        raise first


def _decode_recorded(payload: RawMessage, core_type: type) -> Any:
    """A recorded message as ``core_type``; bytes or a type name that do not fit are bad input.

    Only the two steps that judge the recording are caught (which converter its type name selects,
    and whether its bytes parse as CDR); the converter itself raises ValidationError on bad content,
    and anything else it raises is a bug that must surface.
    """
    try:
        conv = registry.conversion(core_type, payload.typename)
    except TypeError as exc:
        raise UndecodableMessage(f"recorded type {payload.typename!r}: {exc}") from exc
    try:
        msg = typestore.deserialize(payload.data, conv.typename)
    except ValueError as exc:
        raise UndecodableMessage(str(exc)) from exc
    return conv.from_msg(msg)
