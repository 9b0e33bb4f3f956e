# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The rclpy host's handler policy, over real DDS: subscriptions and timers share one guard.

A probe component runs as its own process through ``run_component`` (what every executable's
``main`` does). Its subscription gets real messages from this process; its timer refuses one tick
as bad input and, with ``with_bug``, fails another with a TypeError. Bad input is dropped and
counted and the node keeps running; a bug is logged with its traceback, the node keeps running,
and exits 1 at SIGINT so the run that hit it fails. Without the bug it exits 0. Either way its
``on_shutdown`` still publishes after SIGINT (the context is alive), as tactile_fusion's final field.
"""

from __future__ import annotations

import sys
import textwrap
import time
from pathlib import Path

import numpy as np

from tactile_field_ros.types import PressureMap
from tactile_field_ros_msg_adapters import registry

REPO_ROOT = Path(__file__).resolve().parents[1]

PROBE = textwrap.dedent('''
    import sys
    from dataclasses import dataclass

    import numpy as np

    from tactile_field_ros_nodes.component import Component, In, Out, param
    from tactile_field_ros_nodes.rclpy_host import run_component
    from tactile_field_ros.types import PressureMap
    from tactile_field_ros.validation import ValidationError


    @dataclass(frozen=True)
    class ProbeParams:
        with_bug: bool = param(False, "fail with a programming error on the third tick and on strong maps")


    class Probe(Component):
        name = "probe"
        Params = ProbeParams
        timer_period_s = 0.05
        pressure = In("probe/pressure", PressureMap)
        final = Out("probe/final", PressureMap, latched=True)

        def __init__(self, params=None, **kwargs):
            super().__init__(params, **kwargs)
            self.ticks = 0

        def on_timer(self, now_ns):
            self.ticks += 1
            if self.ticks == 2:
                raise ValidationError("a packet that does not decode")
            if self.ticks == 3 and self.params.with_bug:
                "ticks: " + self.ticks

        def on_pressure(self, pm):
            if not pm.values.any():
                raise ValidationError("an all-zero pressure map")
            if pm.values.max() > 0.9 and self.params.with_bug:
                pm.no_such_attribute
            self.log.info("handled %d" % pm.stamp)

        def on_shutdown(self):
            self.final.publish(PressureMap(99, "gelsight_skin", np.full((2, 2), 0.25, np.float32)))


    sys.exit(run_component(Probe))
''')


def run_probe(env: dict[str, str], tmp_path: Path, namespace: str, with_bug: bool):
    """Run the probe, send it three maps, stop it; (its exit and output, what it published at shutdown)."""
    import rclpy
    from rclpy.context import Context
    from rclpy.executors import SingleThreadedExecutor
    from ros2_support import RosProcess

    from tactile_field_ros_msg_adapters.typestore import msg_class
    from tactile_field_ros_nodes.rclpy_host import qos_profile

    script = tmp_path / "probe.py"
    script.write_text(PROBE)
    env = {**env, "PYTHONPATH": f"{REPO_ROOT}:{env.get('PYTHONPATH', '')}"}
    cmd = [sys.executable, str(script), "--ros-args", "-r", f"__ns:={namespace}", "-p",
           f"with_bug:={'true' if with_bug else 'false'}"]
    context = Context()
    rclpy.init(args=[], context=context)
    sender = rclpy.create_node("probe_sender", context=context)
    try:
        with RosProcess(cmd, env, cwd=REPO_ROOT, log_path=tmp_path / "probe.log") as probe:
            assert probe.wait_for_output("probe ready", 120), probe.output_so_far()[-3000:]
            image = msg_class(registry.default_typename(PressureMap))
            pub = sender.create_publisher(image, f"{namespace}/probe/pressure", qos_profile("reliable"))
            finals = []
            sub = sender.create_subscription(image, f"{namespace}/probe/final", finals.append, qos_profile("latched"))
            deadline = time.monotonic() + 90
            while pub.get_subscription_count() == 0 or sub.get_publisher_count() == 0:
                assert time.monotonic() < deadline, "the probe's subscription and publisher were never matched"
                time.sleep(0.1)
            for stamp, value in ((1, 0.0), (2, 0.95), (3, 0.5)):
                pub.publish(registry.to_msg(PressureMap(stamp, "gelsight_skin", np.full((4, 4), value, np.float32))))
                time.sleep(0.05)
            assert probe.wait_for_output("handled 3", 60), probe.output_so_far()[-3000:]
            result = probe.stop()
            executor = SingleThreadedExecutor(context=context)
            executor.add_node(sender)
            deadline = time.monotonic() + 20
            while not finals and time.monotonic() < deadline:
                executor.spin_once(timeout_sec=0.1)
            return result, [registry.from_msg(m, registry.default_typename(PressureMap), PressureMap) for m in finals]
    finally:
        sender.destroy_node()
        rclpy.shutdown(context=context)


def test_a_bug_in_a_handler_or_timer_is_logged_with_its_traceback_and_fails_the_run(ros2: dict[str, str],
                                                                                     tmp_path: Path) -> None:
    result, finals = run_probe(ros2, tmp_path, "/t_policy_bug", with_bug=True)
    out = result.output
    assert result.returncode == 1, out[-3000:]
    assert "handled 2" not in out and "handled 3" in out  # the node went on after the bug
    assert out.count("Traceback (most recent call last)") == 2, out[-3000:]
    assert "AttributeError" in out and "TypeError" in out
    assert "2 handler error(s)" in out and "dropped 2 message(s)" in out, out[-3000:]
    assert [m.stamp for m in finals] == [99]


def test_bad_input_alone_is_dropped_counted_and_the_node_exits_0(ros2: dict[str, str], tmp_path: Path) -> None:
    result, finals = run_probe(ros2, tmp_path, "/t_policy_input", with_bug=False)
    out = result.output
    assert result.returncode == 0, out[-3000:]
    assert "Traceback" not in out
    assert "handled 2" in out and "handled 3" in out
    assert "dropped 2 message(s)" in out and "0 handler error(s)" in out, out[-3000:]
    assert "dropped message on /t_policy_input/probe/pressure: ValidationError: an all-zero pressure map" in out
    assert "dropped message on <timer>: ValidationError: a packet that does not decode" in out
    assert [m.stamp for m in finals] == [99], "on_shutdown could not publish after SIGINT"
