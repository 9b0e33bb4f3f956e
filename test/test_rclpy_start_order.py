# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Under rclpy a component's subscriptions appear only once its ``on_start`` has returned.

Why it matters: publishers and ``ros2 bag play`` take a subscription in the graph as "the node is
listening". tactile_fusion compiles its field loops in ``on_start`` (seconds on a fresh install);
subscribed before that, the contact frames played meanwhile queued past their sensor-QoS depth and
were lost. A probe whose ``on_start`` takes two seconds shows the order over real DDS.
"""

from __future__ import annotations

import sys
import textwrap
import time
from pathlib import Path

from ros2_support import RosProcess

from tactile_field_ros.types import PressureMap
from tactile_field_ros_msg_adapters import registry

REPO_ROOT = Path(__file__).resolve().parents[1]
START_TIMEOUT_S = 120  # rclpy and torch start-up on a loaded 2-core machine

SLOW_START = textwrap.dedent('''
    import sys
    import time

    from tactile_field_ros_nodes.component import Component, In
    from tactile_field_ros_nodes.rclpy_host import run_component
    from tactile_field_ros.types import PressureMap


    class SlowStart(Component):
        name = "slow_start"
        pressure = In("slow_start/pressure", PressureMap)

        def on_start(self):
            print("starting", flush=True)
            time.sleep(2.0)
            print("started", flush=True)

        def on_pressure(self, pm):
            pass


    sys.exit(run_component(SlowStart))
''')


def test_subscriptions_appear_after_on_start(ros2: dict[str, str], tmp_path: Path) -> None:
    import rclpy
    from rclpy.context import Context

    from tactile_field_ros_msg_adapters.typestore import msg_class
    from tactile_field_ros_nodes.rclpy_host import qos_profile

    script = tmp_path / "slow_start.py"
    script.write_text(SLOW_START)
    env = {**ros2, "PYTHONPATH": f"{REPO_ROOT}:{ros2.get('PYTHONPATH', '')}"}
    context = Context()
    rclpy.init(args=[], context=context)
    watcher = rclpy.create_node("start_order_watcher", context=context)
    try:
        pub = watcher.create_publisher(msg_class(registry.default_typename(PressureMap)), "/slow_start/pressure",
                                       qos_profile("reliable"))  # matches a sensor or reliable subscription
        with RosProcess([sys.executable, str(script)], env, cwd=REPO_ROOT, log_path=tmp_path / "probe.log") as probe:
            assert probe.wait_for_output("starting", START_TIMEOUT_S), probe.output_so_far()[-3000:]
            deadline = time.monotonic() + START_TIMEOUT_S
            while pub.get_subscription_count() == 0:
                assert time.monotonic() < deadline, f"never subscribed:\n{probe.output_so_far()[-3000:]}"
                assert probe.proc.poll() is None, probe.output_so_far()[-3000:]
                time.sleep(0.05)
            output_when_subscribed = probe.output_so_far()
            result = probe.stop()
    finally:
        watcher.destroy_node()
        rclpy.shutdown(context=context)
    assert "started" in output_when_subscribed, output_when_subscribed[-3000:]
    assert result.returncode == 0, result.output[-3000:]
