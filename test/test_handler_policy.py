# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The local host's handler policy: bad input is dropped and counted by reason, a bug fails the run.

A handler or timer that raises the package's ValidationError (or gets bytes that do not decode)
has that message dropped and counted under its reason; an AttributeError or TypeError from the
component's code is a bug: logged with its traceback, counted in ``HostStats.errors``, and
``close()`` raises ``HandlerErrors`` after flushing, so a graph run with a bug never passes.
"""

from __future__ import annotations

import logging

import numpy as np
import pytest

from tactile_field_ros.types import PressureMap
from tactile_field_ros.validation import ValidationError
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_nodes.component import Component, In, Out
from tactile_field_ros_nodes.handler_policy import HandlerErrors
from tactile_field_ros_nodes.local_host import LocalHost, RawMessage

TOPIC = "gelsight/pressure"


def by_reason(counts) -> dict[tuple[str, str, str], int]:
    """Counts keyed (node, topic without a leading slash, reason): relative or fully qualified names alike."""
    return {(node, topic.lstrip("/"), why): n for (node, topic, why), n in counts.items()}


def pressure(stamp: int, value: float) -> PressureMap:
    return PressureMap(stamp, "gelsight_skin", np.full((4, 4), value, np.float32))


class Picky(Component):
    """Refuses all-zero maps as bad input; has a bug for maps above 0.9."""

    name = "picky"
    pressure = In(TOPIC, PressureMap)
    out = Out("picky/out", PressureMap)

    def __init__(self) -> None:
        super().__init__()
        self.seen: list[int] = []

    def on_pressure(self, pm: PressureMap) -> None:
        if not pm.values.any():
            raise ValidationError("an all-zero pressure map")
        if pm.values.max() > 0.9:
            pm.no_such_attribute  # noqa: B018 - the bug under test
        self.seen.append(pm.stamp)


class BuggyTimer(Component):
    """A timer that refuses its second tick as bad input and fails with a TypeError on its third."""

    name = "buggy_timer"
    timer_period_s = 0.01

    def __init__(self) -> None:
        super().__init__()
        self.ticks = 0

    def on_timer(self, now_ns: int) -> None:
        self.ticks += 1
        if self.ticks == 2:
            raise ValidationError("a packet that does not decode")
        if self.ticks == 3:
            _ = "ticks: " + self.ticks  # type: ignore[operator] - the bug under test


def test_bad_input_is_dropped_by_reason_and_a_bug_is_an_error_that_fails_the_run(caplog) -> None:
    picky = Picky()
    host = LocalHost([picky])
    host.add_source([(TOPIC, 1, pressure(1, 0.2)), (TOPIC, 2, pressure(2, 0.0)), (TOPIC, 3, pressure(3, 0.95)),
                     (TOPIC, 4, pressure(4, 0.3))])
    with caplog.at_level(logging.WARNING):
        stats = host.run()
    assert picky.seen == [1, 4]  # the host kept going after both
    assert by_reason(stats.dropped) == {("picky", TOPIC, "ValidationError"): 1}
    assert by_reason(stats.errors) == {("picky", TOPIC, "AttributeError"): 1}
    bug_logs = [r for r in caplog.records if r.levelno == logging.ERROR]
    assert len(bug_logs) == 1 and bug_logs[0].exc_info is not None  # the traceback is logged
    with pytest.raises(HandlerErrors, match=r"1 handler call\(s\) failed.*picky on /?gelsight/pressure: 1 x "
                                            r"AttributeError"):
        host.close()


def test_a_run_without_bugs_closes_quietly_and_errors_can_be_inspected_instead() -> None:
    host = LocalHost([Picky()])
    host.add_source([(TOPIC, 1, pressure(1, 0.0)), (TOPIC, 2, pressure(2, 0.5))])
    host.run()
    host.close()  # only bad input: no exception
    assert host.stats.dropped_total == 1 and host.stats.errors_total == 0
    host = LocalHost([Picky()], fail_on_errors=False)
    host.add_source([(TOPIC, 1, pressure(1, 0.99))])
    host.run()
    host.close()
    assert host.stats.errors_total == 1


def test_timers_get_the_same_guard(caplog) -> None:
    timer = BuggyTimer()
    host = LocalHost([timer])
    host.add_source([(TOPIC, t, pressure(t, 0.1)) for t in (0, 45_000_000)])
    with caplog.at_level(logging.WARNING):
        stats = host.run()
    assert timer.ticks >= 4  # still ticking after both failures
    assert by_reason(stats.dropped) == {("buggy_timer", "<timer>", "ValidationError"): 1}
    assert by_reason(stats.errors) == {("buggy_timer", "<timer>", "TypeError"): 1}
    with pytest.raises(HandlerErrors, match="buggy_timer on <timer>"):
        host.close()


def test_recorded_bytes_of_another_type_or_garbled_are_bad_input() -> None:
    picky = Picky()
    host = LocalHost([picky])
    info = registry.encode(registry.from_msg(registry.to_msg(pressure(1, 0.2)), "sensor_msgs/msg/Image", PressureMap))
    host.add_source([
        (TOPIC, 1, RawMessage("sensor_msgs/msg/CameraInfo", b"\x00\x01\x00\x00" + bytes(40))),  # not an Image
        (TOPIC, 2, RawMessage("sensor_msgs/msg/Image", b"\x00\x01\x00\x00\xff")),             # garbled CDR
        (TOPIC, 3, RawMessage("sensor_msgs/msg/Image", info)),
    ])
    stats = host.run()
    host.close()
    assert by_reason(stats.dropped) == {("picky", TOPIC, "UndecodableMessage"): 2} and not stats.errors
    assert picky.seen == [1]


class ShutdownFails(Component):
    """An on_shutdown that raises what it is told to."""

    name = "shutdown_fails"

    def __init__(self, exc: Exception) -> None:
        super().__init__()
        self.exc = exc

    def on_shutdown(self) -> None:
        raise self.exc


class ClosedSink:
    def __init__(self) -> None:
        self.closed = False

    def wants(self, topic: str) -> bool:
        return True

    def write(self, topic: str, typename: str, stamp_ns: int, payload) -> None:
        pass

    def close(self) -> None:
        self.closed = True


@pytest.mark.parametrize(("exc", "fails"), [(ValidationError("nothing to fuse"), False),
                                            (AttributeError("no such thing"), True)])
def test_on_shutdown_gets_the_same_policy_and_sinks_are_flushed_anyway(exc: Exception, fails: bool) -> None:
    host = LocalHost([ShutdownFails(exc)])
    sink = ClosedSink()
    host.add_sink(sink)
    if fails:
        with pytest.raises(HandlerErrors, match="shutdown_fails on <shutdown>: 1 x AttributeError"):
            host.close()
    else:
        host.close()
        assert host.stats.dropped == {("shutdown_fails", "<shutdown>", "ValidationError"): 1}
    assert sink.closed
