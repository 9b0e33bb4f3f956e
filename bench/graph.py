# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The capture graph's speed in both hosts, and the cost of publishing one 100^3 field from Python.

1. A capture recording with the live rates (camera 30 Hz 640x480 rgb8, GelSight 25 Hz, mocap 120 Hz,
   all at once, as on the rig) is replayed through the capture graph's consumers (gelsight +
   tactile_fusion):
   - in the local host, as fast as it goes: speed as a multiple of real time;
   - as rclpy nodes over DDS loopback, each in its own process (and the ``recorder`` node recording
     every topic), fed by a player that publishes the recorded CDR bytes at their recorded times
     (1x real time, or ``--rate``).
   Each node's handler times (mean / p99) are measured by wrapping the component's handlers the same
   way in both hosts; every GelSight frame must be fused (the count is compared with the local host's).
2. A 100^3 field converted to PointCloud2 (16 MB) with the real rclpy message class and published,
   against a plain copy of the same bytes measured in the same run.

Goals: local host >= 5x real time on 2 cores; rclpy graph keeps up at 1x with no frame lost;
field conversion + publish <= 50 ms. Needs the ROS 2 environment for parts 1b and 2
(``. scripts/ros2_env.sh``); without it those parts say so and are skipped.

Usage: ``python bench/graph.py [--seconds 12] [--rate 1.0] [--keep DIR]``
"""

from __future__ import annotations

import argparse
import contextlib
import json
import os
import signal
import subprocess
import sys
import tempfile
import time
from collections.abc import Iterator
from pathlib import Path
from typing import Any

import numpy as np

REPO = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(REPO))

from tactile_field_ros.types import CameraIntrinsics, ImageFrame, VoxelGrid  # noqa: E402
from tactile_field_ros_msg_adapters import registry  # noqa: E402
from tactile_field_ros_msg_adapters.recording.reader import open_recording  # noqa: E402
from tactile_field_ros_nodes.component import Component  # noqa: E402
from tactile_field_ros_nodes.gelsight import GelSightNode, GelSightParams  # noqa: E402
from tactile_field_ros_nodes.jobs.capture import record_stream  # noqa: E402
from tactile_field_ros_nodes.local_host import LocalHost  # noqa: E402
from tactile_field_ros_nodes.recorder import RecorderSink  # noqa: E402
from tactile_field_ros_nodes.replay import replay_source  # noqa: E402
from tactile_field_ros_nodes.tactile_fusion import FusionParams, TactileFusionNode  # noqa: E402

CAMERA_HZ = 30.0
GOAL_LOCAL_X_REALTIME = 5.0
GOAL_FIELD_PUBLISH_MS = 50.0
NODE_CLASSES: dict[str, type[Component]] = {"gelsight": GelSightNode, "tactile_fusion": TactileFusionNode}


# -- the recording ------------------------------------------------------------------------------


def _capture_plan(seconds: float, seed: int) -> Any:
    from tactile_field_ros.synth.capture import CaptureConfig, plan_capture
    from tactile_field_ros.synth.objects import make_objects

    obj = make_objects(1, "plant", seed)[0]
    frames = max(25, int(round(seconds * 25)))
    cfg = CaptureConfig(seed=seed, views=8, gelsight_frames=frames, image_width=640, image_height=480)
    return plan_capture(obj, cfg)


def _live_stream(plan: Any) -> Iterator[tuple[str, int, Any]]:
    """The plan's GelSight and mocap streams with the rendered views cycled at 30 Hz over the same span.

    The synthetic capture films first and presses afterwards; a rig streams everything together.
    """
    from tactile_field_ros.synth.capture import capture_events

    events = list(capture_events(plan))
    cam_topics = {plan.config.topics["image"], plan.config.topics["camera_info"]}
    images = [m for t, _, m in events if t == plan.config.topics["image"]]
    info = next(m for t, _, m in events if t == plan.config.topics["camera_info"])
    gel_stamps = [s for t, s, _ in events if t == plan.config.topics["gelsight_image"]]
    start, end = gel_stamps[0] - 500_000_000, gel_stamps[-1] + 500_000_000
    rest = [(t, s, m) for t, s, m in events if t not in cam_topics and start <= s <= end]
    period = int(round(1e9 / CAMERA_HZ))
    camera = []
    for k, stamp in enumerate(range(start, end, period)):
        img = images[k % len(images)]
        camera.append((plan.config.topics["image"], stamp, ImageFrame(stamp, img.frame_id, img.encoding, img.data)))
        camera.append((plan.config.topics["camera_info"], stamp,
                       CameraIntrinsics(stamp, info.frame_id, info.width, info.height, info.k,
                                        info.distortion_model, info.d)))
    yield from sorted(rest + camera, key=lambda e: e[1])


def make_recording(out: Path, seconds: float, seed: int = 0) -> tuple[Path, Path]:
    """The live-rate capture recording and a GelSight calibration for it."""
    from tactile_field_ros_nodes.jobs.calibrate_gelsight import calibrate_from_recording, record_synthetic_ball_session

    plan = _capture_plan(seconds, seed)
    rec = out / "live_capture.mcap"
    record_stream(_live_stream(plan), rec, plan.metadata(), overwrite=True)
    calib = out / "gelsight_calibration.safetensors"
    ball, _ = record_synthetic_ball_session(out / "ball.mcap")
    calibrate_from_recording(ball, calib)
    return rec, calib


# -- timing both hosts the same way ----------------------------------------------------------------


def timed(cls: type[Component], times: dict[str, list[float]]) -> type[Component]:
    """``cls`` with every input handler timed into ``times[port]`` (seconds); nothing else changes."""

    class Timed(cls):  # type: ignore[misc, valid-type]
        def handler(self, port_name: str) -> Any:
            fn = super().handler(port_name)
            bucket = times.setdefault(port_name, [])

            def wrapped(msg: Any) -> None:
                t0 = time.perf_counter()
                try:
                    fn(msg)
                finally:
                    bucket.append(time.perf_counter() - t0)

            return wrapped

    Timed.__name__ = Timed.__qualname__ = cls.__name__
    return Timed


def summarize(times: dict[str, list[float]]) -> dict[str, Any]:
    """Per-port count, mean and p99 handler time in ms, plus the node's total busy seconds."""
    out: dict[str, Any] = {"busy_s": float(sum(sum(v) for v in times.values()))}
    for port, values in sorted(times.items()):
        a = np.asarray(values) * 1e3
        out[port] = {"n": int(a.size), "mean_ms": float(a.mean()) if a.size else 0.0,
                     "p99_ms": float(np.percentile(a, 99)) if a.size else 0.0}
    return out


def node_params(name: str, calibration: Path, clock_offset_ns: int) -> dict[str, Any]:
    """The parameters both hosts give a node (field only at the end: the per-frame path is measured)."""
    if name == "gelsight":
        return {"estimator": "classical", "calibration_file": str(calibration)}
    return {"grid_size": 100, "clock_offset_ns": clock_offset_ns}


def run_local(rec: Path, calibration: Path, clock_offset_ns: int, record_to: Path) -> dict[str, Any]:
    """Replay through gelsight + tactile_fusion + the recorder in the local host, as fast as it goes.

    The recorder records every topic, replayed and published, as the capture graph's recorder does.
    """
    times: dict[str, dict[str, list[float]]] = {n: {} for n in NODE_CLASSES}
    gel = timed(GelSightNode, times["gelsight"])(GelSightParams(**node_params("gelsight", calibration, 0)))
    fusion = timed(TactileFusionNode, times["tactile_fusion"])(
        FusionParams(**node_params("tactile_fusion", calibration, clock_offset_ns)))
    recording = open_recording(rec)
    host = LocalHost([gel, fusion])
    host.add_sink(RecorderSink(record_to, qos_of=host.topic_qos, overwrite=True))
    host.add_source(replay_source(recording))
    t0 = time.perf_counter()
    with host:
        host.run()
    wall = time.perf_counter() - t0
    start, end = recording.time_range()
    return {"wall_s": wall, "duration_s": (end - start) / 1e9, "frames_fused": fusion.frames_fused,
            "frames_dropped": dict(fusion.frames_dropped), "host_dropped": host.stats.dropped_total,
            "nodes": {n: summarize(t) for n, t in times.items()}}


# -- the rclpy graph -------------------------------------------------------------------------------


def node_process_main(name: str, params_json: str, report: str) -> int:
    """Child process: one timed component as an rclpy node, spun until SIGINT; writes its report."""
    import rclpy
    from rclpy.executors import ExternalShutdownException

    from tactile_field_ros_nodes.rclpy_host import make_node

    times: dict[str, list[float]] = {}
    params = json.loads(params_json)
    args = ["--ros-args"] + [a for k, v in params.items() for a in ("-p", f"{k}:={json.dumps(v)}")]
    rclpy.init(args=args)
    node = make_node(timed(NODE_CLASSES[name], times), name)
    with contextlib.suppress(KeyboardInterrupt, ExternalShutdownException):
        rclpy.spin(node)
    comp = node.component
    result: dict[str, Any] = {"nodes": summarize(times)}
    if isinstance(comp, TactileFusionNode):
        result.update(frames_fused=comp.frames_fused, frames_dropped=dict(comp.frames_dropped),
                      pending=len(comp._pending))
    Path(report).write_text(json.dumps(result))
    node.destroy_node()
    if rclpy.ok():
        rclpy.shutdown()
    return 0


def play(rec: Path, rate: float, subscribers: dict[str, int], timeout_s: float = 30.0) -> dict[str, Any]:
    """Publish the recording's CDR bytes at their recorded times (x ``rate``) over rclpy."""
    import rclpy

    from tactile_field_ros_msg_adapters.typestore import msg_class
    from tactile_field_ros_nodes.rclpy_host import qos_profile

    recording = open_recording(rec)
    qos_of = {t.name: ("sensor" if t.type in ("sensor_msgs/msg/Image", "sensor_msgs/msg/CameraInfo",
                                              "geometry_msgs/msg/PoseStamped") else "reliable")
              for t in recording.topics()}
    rclpy.init()
    node = rclpy.create_node("bench_player")
    pubs = {t.name: node.create_publisher(msg_class(t.type), t.name, qos_profile(qos_of[t.name]))
            for t in recording.topics()}
    deadline = time.monotonic() + timeout_s
    while any(pubs[t].get_subscription_count() < n for t, n in subscribers.items()):
        if time.monotonic() > deadline:
            raise RuntimeError("bench: the node processes never subscribed "
                               f"({ {t: pubs[t].get_subscription_count() for t in subscribers} })")
        rclpy.spin_once(node, timeout_sec=0.1)
    time.sleep(1.0)  # let discovery settle both ways (best-effort readers drop what comes before matching)
    sent: dict[str, int] = {}
    late = []
    t_first = None
    wall0 = time.perf_counter()
    for topic, _typename, log_time, data in recording.messages():
        if t_first is None:
            t_first = log_time
        due = wall0 + (log_time - t_first) / 1e9 / rate
        lag = due - time.perf_counter()
        if lag > 0:
            time.sleep(lag)
        else:
            late.append(-lag)
        pubs[topic].publish(bytes(data))
        sent[topic] = sent.get(topic, 0) + 1
    wall = time.perf_counter() - wall0
    node.destroy_node()
    rclpy.shutdown()
    return {"wall_s": wall, "sent": sent, "player_late_p99_ms": float(np.percentile(late, 99) * 1e3) if late else 0.0}


def run_rclpy(rec: Path, calibration: Path, clock_offset_ns: int, rate: float, work: Path) -> dict[str, Any]:
    """The same two nodes as rclpy processes over DDS loopback, fed by the player at ``rate``."""
    procs: dict[str, subprocess.Popen] = {}
    reports: dict[str, Path] = {}
    for name in NODE_CLASSES:
        reports[name] = work / f"{name}.json"
        params = node_params(name, calibration, clock_offset_ns)
        procs[name] = subprocess.Popen(
            [sys.executable, __file__, "--node", name, "--node-params", json.dumps(params),
             "--node-report", str(reports[name])],
            stdout=open(work / f"{name}.log", "w"), stderr=subprocess.STDOUT, start_new_session=True)
    recorded = work / "rclpy_recorded.mcap"
    recorded.unlink(missing_ok=True)
    procs["recorder"] = subprocess.Popen(
        [sys.executable, "-c", "import sys; from tactile_field_ros_nodes.recorder import main; sys.exit(main())",
         "--ros-args", "-p", f"path:={recorded}"],
        cwd=REPO, stdout=open(work / "recorder.log", "w"), stderr=subprocess.STDOUT, start_new_session=True)
    try:
        # the recorder subscribes to what it discovers (every second): every recorded topic needs 2 readers
        played = play(rec, rate, {"/gelsight/image_raw": 2, "/mocap/gelsight/pose": 2, "/mocap/object/pose": 2,
                                  "/camera/color/image_raw": 1})
        time.sleep(2.0)  # the last frames drain through gelsight -> fusion
    finally:
        for p in procs.values():
            with contextlib.suppress(ProcessLookupError):
                os.killpg(p.pid, signal.SIGINT)
        for name, p in procs.items():
            try:
                p.wait(timeout=60)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                raise RuntimeError(f"bench: {name} did not stop on SIGINT (see {work / (name + '.log')})") from None
    results = {}
    for name, path in reports.items():
        if name == "recorder":
            continue
        if not path.is_file():
            raise RuntimeError(f"bench: {name} wrote no report; its log:\n{(work / (name + '.log')).read_text()}")
        results[name] = json.loads(path.read_text())
    fusion = results["tactile_fusion"]
    rec_counts = {t.name: t.count for t in open_recording(recorded).topics()}
    return {"played": played, "recorded": rec_counts, "frames_fused": fusion["frames_fused"],
            "frames_dropped": fusion["frames_dropped"],
            "pending": fusion["pending"], "nodes": {n: r["nodes"] for n, r in results.items()}}


# -- publishing a field ----------------------------------------------------------------------------


def field_publish_cost(repeats: int = 5) -> dict[str, float]:
    """Median ms to convert a 100^3 VoxelGrid to PointCloud2 and publish it, beside a plain byte copy."""
    import rclpy

    from tactile_field_ros_msg_adapters.typestore import msg_class
    from tactile_field_ros_nodes.rclpy_host import qos_profile

    rng = np.random.default_rng(0)
    grid = VoxelGrid.unit_cube(rng.random((100, 100, 100), dtype=np.float32))
    typename = registry.default_typename(VoxelGrid)
    rclpy.init()
    node = rclpy.create_node("bench_field_publisher")
    pub = node.create_publisher(msg_class(typename), "bench/field", qos_profile("latched"))
    convert, publish, copy = [], [], []
    nbytes = 0
    for _ in range(repeats):
        t0 = time.perf_counter()
        msg = registry.to_msg(grid, typename)
        t1 = time.perf_counter()
        pub.publish(msg)
        t2 = time.perf_counter()
        convert.append(t1 - t0)
        publish.append(t2 - t1)
        payload = np.asarray(msg.data, dtype=np.uint8)
        nbytes = payload.nbytes
        t3 = time.perf_counter()
        _ = bytearray(payload.tobytes())
        copy.append(time.perf_counter() - t3)
    node.destroy_node()
    rclpy.shutdown()
    ms = {k: float(np.median(v) * 1e3) for k, v in (("convert", convert), ("publish", publish), ("copy", copy))}
    return {**ms, "mbytes": nbytes / 1e6, "total": ms["convert"] + ms["publish"]}


# -- report ----------------------------------------------------------------------------------------


def _node_lines(nodes: dict[str, Any]) -> list[str]:
    lines = []
    for name, ports in nodes.items():
        for port, s in ports.items():
            if port != "busy_s":
                lines.append(f"    {name}.{port}: n={s['n']} mean {s['mean_ms']:.2f} ms, p99 {s['p99_ms']:.2f} ms")
    return lines


def main(argv: list[str] | None = None) -> int:
    """Build the recording, time both hosts and the field publish, print figures against the goals."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--seconds", type=float, default=12.0, help="length of the press campaign (default 12 s)")
    ap.add_argument("--rate", type=float, default=1.0, help="rclpy player speed (x real time, default 1)")
    ap.add_argument("--keep", type=Path, help="keep the recording and logs in this directory")
    ap.add_argument("--node", help=argparse.SUPPRESS)
    ap.add_argument("--node-params", help=argparse.SUPPRESS)
    ap.add_argument("--node-report", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.node:
        return node_process_main(args.node, args.node_params, args.node_report)
    if not (args.seconds > 0 and args.rate > 0 and np.isfinite(args.seconds) and np.isfinite(args.rate)):
        ap.error("--seconds and --rate must be positive finite numbers")

    with tempfile.TemporaryDirectory(prefix="bench_graph_") as tmp:
        work = args.keep or Path(tmp)
        work.mkdir(parents=True, exist_ok=True)
        print(f"making a {args.seconds:g} s live-rate capture (camera 30 Hz 640x480, GelSight 25 Hz, mocap 120 Hz)",
              flush=True)
        rec, calib = make_recording(work, args.seconds)
        meta = json.loads(open_recording(rec).metadata()["tactile_field_ros"]["mocap"])
        offset = int(meta.get("clock_offset_ns", 0))
        r = open_recording(rec)
        counts = {t.name: t.count for t in r.topics()}
        size_mb = rec.stat().st_size / 1e6
        print(f"recording: {size_mb:.0f} MB, {sum(counts.values())} messages: "
              + ", ".join(f"{k} {v}" for k, v in sorted(counts.items())), flush=True)

        local = run_local(rec, calib, offset, work / "local_recorded.mcap")
        x_local = local["duration_s"] / local["wall_s"]
        print(f"\nlocal host: {local['duration_s']:.1f} s of data in {local['wall_s']:.2f} s = {x_local:.1f}x real "
              f"time (goal >= {GOAL_LOCAL_X_REALTIME:g}x: {'met' if x_local >= GOAL_LOCAL_X_REALTIME else 'NOT met'}); "
              f"{local['frames_fused']} frames fused, dropped {local['frames_dropped']}, host dropped "
              f"{local['host_dropped']}")
        print("\n".join(_node_lines(local["nodes"])))


        try:
            import rclpy  # noqa: F401
        except ImportError:
            print("\nrclpy graph and field publish: skipped (no ROS 2: source scripts/ros2_env.sh)")
            return 0
        graph = run_rclpy(rec, calib, offset, args.rate, work)
        played = graph["played"]
        data_s = local["duration_s"] / args.rate
        keeps_up = played["wall_s"] <= data_s * 1.05 and graph["frames_fused"] == local["frames_fused"]
        busiest = max(n["busy_s"] for n in graph["nodes"].values())
        print(f"\nrclpy graph (3 processes, DDS loopback) at {args.rate:g}x: played {data_s:.1f} s of data in "
              f"{played['wall_s']:.2f} s (player late p99 {played['player_late_p99_ms']:.1f} ms); "
              f"{graph['frames_fused']} of the local host's {local['frames_fused']} frames fused, dropped "
              f"{graph['frames_dropped']}, {graph['pending']} waiting; busiest node {busiest:.2f} s busy = "
              f"{local['duration_s'] / max(busiest, 1e-9):.1f}x real-time headroom; "
              f"goal (>= 1x, no frame lost): {'met' if keeps_up else 'NOT met'}")
        print("\n".join(_node_lines(graph["nodes"])))
        lost = {t: n - graph["recorded"].get(t, 0) for t, n in played["sent"].items()}
        print("    recorder (rclpy, raw subscriptions): recorded/sent " + ", ".join(
            f"{t} {graph['recorded'].get(t, 0)}/{n}" for t, n in sorted(played["sent"].items()))
              + f"; lost {sum(lost.values())}")

        cost = field_publish_cost()
        ok = cost["total"] <= GOAL_FIELD_PUBLISH_MS
        print(f"\nfield 100^3 as PointCloud2 ({cost['mbytes']:.1f} MB): convert {cost['convert']:.1f} ms + publish "
              f"{cost['publish']:.1f} ms = {cost['total']:.1f} ms (goal <= {GOAL_FIELD_PUBLISH_MS:g} ms: "
              f"{'met' if ok else 'NOT met'}); plain copy of the same bytes {cost['copy']:.1f} ms = "
              f"{cost['total'] / max(cost['copy'], 1e-9):.1f}x the copy")
    return 0


if __name__ == "__main__":
    sys.exit(main())
