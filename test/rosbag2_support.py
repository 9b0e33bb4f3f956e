# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""What the rosbag2 and cross-host tests share.

A bag written by the real ``ros2 bag record``, the ``ros2 bag info`` / ``tactile-field info``
figures side by side, and the files a replay graph needs.

Run as a script it is a small rclpy process of the test's own, in the test's ROS environment:
``publish`` offers one topic per port QoS class of the package with exactly the profiles the rclpy
host gives those classes (so what rosbag2 records from it is what it records from our nodes);
``wait-subscribed TOPIC=N ...`` returns once each topic has N subscriptions; ``take TOPIC TYPE QOS OUT``
writes the first message of a topic (subscribed with one of the package's QoS classes) to OUT as CDR;
``rig ...`` stands in for the capture rig's hardware (GelSight images, NatNet mocap over UDP).
"""

from __future__ import annotations

import re
import sys
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

REPO_ROOT = Path(__file__).resolve().parents[1]
if str(REPO_ROOT) not in sys.path:
    sys.path.insert(0, str(REPO_ROOT))

#: (topic, type, the package's QoS class) of the reference publisher: one topic per class.
REFERENCE_TOPICS: tuple[tuple[str, str, str], ...] = (
    ("/gelsight/image_raw", "sensor_msgs/msg/Image", "sensor"),
    ("/mocap/gelsight/pose", "geometry_msgs/msg/PoseStamped", "reliable"),
    ("/tactile/field", "sensor_msgs/msg/PointCloud2", "latched"),
)
#: custom_data given to ``ros2 bag record --custom-data`` and to our recorder: a number-like, an
#: empty and a JSON value, the kinds our capture metadata holds.
REFERENCE_CUSTOM_DATA = {"seed": "3", "empty": "", "parts": '{"a": [1, 2]}'}
PUBLISH_RATE_HZ = 20.0
#: How long to wait for DDS discovery and process start on a loaded machine (seconds).
START_TIMEOUT_S = 60.0


def _publish_forever() -> None:  # pragma: no cover - runs in its own process
    """Publish one message per reference topic at PUBLISH_RATE_HZ until SIGINT."""
    import rclpy
    from geometry_msgs.msg import PoseStamped
    from rclpy.executors import ExternalShutdownException
    from sensor_msgs.msg import Image, PointCloud2

    from tactile_field_ros_nodes.rclpy_host import qos_profile

    classes = {"sensor_msgs/msg/Image": Image, "geometry_msgs/msg/PoseStamped": PoseStamped,
               "sensor_msgs/msg/PointCloud2": PointCloud2}
    rclpy.init()
    node = rclpy.create_node("rosbag2_reference_publisher")
    pubs = [(node.create_publisher(classes[t], name, qos_profile(q)), classes[t]) for name, t, q in REFERENCE_TOPICS]

    def tick() -> None:
        for pub, cls in pubs:
            msg = cls()
            msg.header.stamp = node.get_clock().now().to_msg()
            msg.header.frame_id = "object"
            pub.publish(msg)

    node.create_timer(1.0 / PUBLISH_RATE_HZ, tick)
    print("publishing", flush=True)
    try:
        rclpy.spin(node)
    except (KeyboardInterrupt, ExternalShutdownException):
        pass


def record_reference_bag(out: Path, env: dict[str, str], record_s: float = 2.0) -> Path:
    """A bag directory ``ros2 bag record -s mcap`` wrote from the reference publisher; returns its .mcap."""
    from ros2_support import RosProcess

    bag_dir = out / "reference"
    custom = [f"{k}={v}" for k, v in REFERENCE_CUSTOM_DATA.items()]
    with RosProcess([sys.executable, __file__, "publish"], env, log_path=out / "publisher.log") as pub:
        assert pub.wait_for_output("publishing", START_TIMEOUT_S), pub.output_so_far()
        cmd = ["ros2", "bag", "record", "-s", "mcap", "-o", str(bag_dir), "--custom-data", *custom, "--",
               *(t for t, _, _ in REFERENCE_TOPICS)]
        with RosProcess(cmd, env, log_path=out / "record.log") as rec:
            assert rec.wait_for_output("All requested topics are subscribed", START_TIMEOUT_S), rec.output_so_far()
            time.sleep(record_s)
            done = rec.stop()
        assert done.returncode == 0, done.output
    files = sorted(bag_dir.glob("*.mcap"))
    assert len(files) == 1 and (bag_dir / "metadata.yaml").is_file(), list(bag_dir.iterdir())
    return files[0]


@dataclass
class InfoFigures:
    """What both ``info`` tools print that must agree: topics with type and count, messages, time span."""

    topics: dict[str, tuple[str, int]]
    message_count: int
    duration: str
    start: str
    end: str


_TOPIC_LINE = re.compile(r"Topic: (\S+) \| Type: (\S+) \| Count: (\d+) \|")


def info_figures(text: str) -> InfoFigures:
    """Parse the text of ``ros2 bag info`` or ``tactile-field info`` (the same layout)."""
    topics = {m[1]: (m[2], int(m[3])) for m in _TOPIC_LINE.finditer(text)}
    messages = re.search(r"^Messages:\s+(\d+)", text, re.M)
    duration = re.search(r"^Duration:\s+(\S+)", text, re.M)
    # the calendar text differs between the tools; the epoch seconds in brackets are the figure
    start = re.search(r"^Start:.*\((\d+\.\d+)\)", text, re.M)
    end = re.search(r"^End:.*\((\d+\.\d+)\)", text, re.M)
    assert messages and duration and start and end, text
    return InfoFigures(topics, int(messages[1]), duration[1], start[1], end[1])


def capture_plan(kind: str = "heavy", seed: int = 3, gelsight_frames: int = 40) -> Any:
    """The plan of a short synthetic capture (one object, two views, few presses, tiny camera images)."""
    from tactile_field_ros.synth.capture import CaptureConfig, plan_capture
    from tactile_field_ros.synth.objects import make_object

    cfg = CaptureConfig(seed=seed, views=2, gelsight_frames=gelsight_frames, image_width=64, image_height=48)
    return plan_capture(make_object(kind, seed), cfg)


def small_capture(out: Path, kind: str = "heavy", seed: int = 3, gelsight_frames: int = 40) -> Path:
    """A short synthetic capture recording, as ``tactile-field synth`` writes one."""
    from tactile_field_ros.synth.capture import capture_events
    from tactile_field_ros_nodes.jobs.capture import record_stream

    plan = capture_plan(kind, seed, gelsight_frames)
    path = out / f"{plan.obj.name}.mcap"
    record_stream(capture_events(plan), path, plan.metadata(), overwrite=True)
    return path


def replay_files(out: Path, capture: Path, grid_size: int = 24) -> tuple[Path, Path]:
    """The two files a replay graph needs: a GelSight calibration and the object's density grid (.npz).

    The calibration comes from ball presses, as ``tactile-field calibrate-gelsight`` makes it.
    """
    import contextlib
    import io

    from tactile_field_ros.fusion.density import DensityGrid, save_density_grid
    from tactile_field_ros_nodes.cli import main as cli
    from tactile_field_ros_nodes.jobs.fuse import recording_metadata, synthetic_density

    calibration = out / "gelsight_calibration.safetensors"
    with contextlib.redirect_stdout(io.StringIO()):
        status = cli(["calibrate-gelsight", "--synthetic-ball", str(out / "ball.mcap"), "--out", str(calibration),
                      "--presses", "12", "--overwrite"])
    assert status == 0
    meta = recording_metadata(capture)
    sigma, (lo, hi) = synthetic_density(meta, grid_size)
    n = 2 * grid_size
    axes = [lo[i] + (np.arange(n) + 0.5) * (hi[i] - lo[i]) / n for i in range(3)]
    centres = np.stack(np.meshgrid(*axes, indexing="ij"), axis=-1).reshape(-1, 3)
    density = save_density_grid(out / "object_density.npz",
                                DensityGrid(sigma(centres).reshape(n, n, n), np.asarray(lo), np.asarray(hi)))
    return calibration, density


def _wait_subscribed(wanted: dict[str, int]) -> None:  # pragma: no cover - runs in its own process
    """Return once every topic has at least its number of subscriptions (the caller bounds the time)."""
    import rclpy

    rclpy.init()
    node = rclpy.create_node("rosbag2_test_graph_watch")
    while any(node.count_subscribers(t) < n for t, n in wanted.items()):
        time.sleep(0.1)
    print("subscribed", flush=True)


def _take(topic: str, typename: str, qos: str, out: Path) -> None:  # pragma: no cover - own process
    """Write the first message of a topic as CDR (the caller bounds the time)."""
    import rclpy
    from rclpy.serialization import serialize_message
    from rosidl_runtime_py.utilities import get_message

    from tactile_field_ros_nodes.rclpy_host import qos_profile

    rclpy.init()
    node = rclpy.create_node("rosbag2_test_take")
    got: list[bytes] = []
    node.create_subscription(get_message(typename), topic, lambda m: got.append(serialize_message(m)),
                             qos_profile(qos))
    print("taking", flush=True)
    while not got:
        rclpy.spin_once(node, timeout_sec=0.1)
    out.write_bytes(got[0])
    print("took", flush=True)


def _rig(port: int, kind: str, seed: int, gelsight_frames: int, trigger: Path) -> None:  # pragma: no cover
    """The capture's hardware: GelSight images as the sensor's driver publishes them, NatNet over UDP.

    Everything is prepared first; once two subscriptions (the gelsight node and the recorder) have
    matched the image publisher it prints "ready", and when ``trigger`` exists it plays both streams
    at their recorded pace.
    """
    import socket

    import rclpy
    from sensor_msgs.msg import Image

    from tactile_field_ros.synth.capture import capture_events
    from tactile_field_ros.synth.natnet import mocap_packets
    from tactile_field_ros_msg_adapters import registry
    from tactile_field_ros_nodes.rclpy_host import qos_profile

    plan = capture_plan(kind, seed, gelsight_frames)
    topic = plan.config.topics["gelsight_image"]
    items: list[tuple[int, int, Any]] = [(t, 0, registry.to_msg(m, "sensor_msgs/msg/Image"))
                                         for name, t, m in capture_events(plan) if name == topic]
    images = len(items)
    items += [(t, 1, packet) for t, packet in mocap_packets(plan.mocap)]
    items.sort(key=lambda item: item[:2])
    rclpy.init()
    node = rclpy.create_node("synthetic_rig")
    pub = node.create_publisher(Image, topic, qos_profile("sensor"))
    sock = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    while pub.get_subscription_count() < 2:
        time.sleep(0.05)
    print("ready", flush=True)
    while not trigger.exists():
        time.sleep(0.02)
    t0, w0 = items[0][0], time.monotonic_ns()
    for t, what, payload in items:
        ahead = (t - t0) - (time.monotonic_ns() - w0)
        if ahead > 0:
            time.sleep(ahead / 1e9)
        if what == 0:
            pub.publish(payload)
        else:
            sock.sendto(payload, ("127.0.0.1", port))
    print(f"sent {images} images and {len(items) - images} NatNet frames", flush=True)


def start_rig(env: dict[str, str], port: int, kind: str, seed: int, gelsight_frames: int, trigger: Path,
              log: Path) -> Any:
    """The :func:`_rig` process (``wait_for_output("ready")``, then create ``trigger``, then ``wait``)."""
    from ros2_support import RosProcess

    args = [str(port), kind, str(seed), str(gelsight_frames), str(trigger)]
    return RosProcess([sys.executable, __file__, "rig", *args], env, log_path=log)


def wait_subscribed(env: dict[str, str], wanted: dict[str, int], timeout_s: float = START_TIMEOUT_S) -> None:
    """Wait until each (fully qualified) topic has its number of subscriptions in the running graph."""
    from ros2_support import RosProcess

    args = [f"{t}={n}" for t, n in wanted.items()]
    done = RosProcess([sys.executable, __file__, "wait-subscribed", *args], env).wait(timeout_s)
    assert done.returncode == 0 and "subscribed" in done.output, f"subscriptions {wanted} not seen: {done.output}"


def start_taking(env: dict[str, str], topic: str, typename: str, qos: str, out: Path) -> Any:
    """A process that writes the first message on ``topic`` to ``out``: ``.wait(timeout_s)`` it."""
    from ros2_support import RosProcess

    return RosProcess([sys.executable, __file__, "take", topic, typename, qos, str(out)], env)


def take_latched(env: dict[str, str], topic: str, typename: str, out: Path, timeout_s: float) -> bytes:
    """The CDR bytes of the message a latched topic holds (what a late subscriber gets)."""
    done = start_taking(env, topic, typename, "latched", out).wait(timeout_s)
    assert done.returncode == 0 and out.is_file(), f"no message on {topic} within {timeout_s} s: {done.output}"
    return out.read_bytes()


if __name__ == "__main__":
    if sys.argv[1:] == ["publish"]:
        _publish_forever()
    elif sys.argv[1:2] == ["wait-subscribed"]:
        _wait_subscribed({t: int(n) for t, n in (a.rsplit("=", 1) for a in sys.argv[2:])})
    elif sys.argv[1:2] == ["rig"] and len(sys.argv) == 7:
        _rig(int(sys.argv[2]), sys.argv[3], int(sys.argv[4]), int(sys.argv[5]), Path(sys.argv[6]))
    elif sys.argv[1:2] == ["take"] and len(sys.argv) == 6:
        _take(sys.argv[2], sys.argv[3], sys.argv[4], Path(sys.argv[5]))
    else:
        sys.exit(f"usage: {sys.argv[0]} publish | wait-subscribed TOPIC=N... | take TOPIC TYPE QOS OUT | "
                 "rig PORT KIND SEED GELSIGHT_FRAMES TRIGGER")
