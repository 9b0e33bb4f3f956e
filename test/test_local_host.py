# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The component interface and the local host: ports, parameters, ordering, drops, sinks, shutdown."""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pytest

from tactile_field_ros.types import ImageFrame, PressureMap, ValidationError
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_msg_adapters.recording.reader import open_recording
from tactile_field_ros_nodes.component import Component, In, Out, param, params_from_mapping
from tactile_field_ros_nodes.graph import load_parameter_file
from tactile_field_ros_nodes.jobs.capture import record_stream
from tactile_field_ros_nodes.local_host import LocalHost, RawMessage
from tactile_field_ros_nodes.recorder import RecorderSink
from tactile_field_ros_nodes.replay import replay_source


@dataclass(frozen=True)
class ScaleParams:
    gain: float = param(0.5, "factor applied to every pressure", low=0.0, high=1.0)
    label: str = param("half", "a name", choices=("half", "other"))


class Scaler(Component):
    name = "scaler"
    Params = ScaleParams
    pressure = In("gelsight/pressure", PressureMap, qos="sensor")
    scaled = Out("scaled", PressureMap)

    def __init__(self, params=None) -> None:
        super().__init__(params)
        self.seen: list[int] = []

    def on_pressure(self, pm: PressureMap) -> None:
        self.seen.append(pm.stamp)
        self.scaled.publish(PressureMap(pm.stamp, pm.frame_id, pm.values * self.params.gain))


class Collector(Component):
    name = "collector"
    scaled = In("scaled", PressureMap)
    image = In("camera/color/image_raw", ImageFrame)

    def __init__(self) -> None:
        super().__init__()
        self.order: list[tuple[str, int]] = []
        self.values: list[np.ndarray] = []

    def on_scaled(self, pm: PressureMap) -> None:
        self.order.append(("scaled", pm.stamp))
        self.values.append(pm.values)

    def on_image(self, img: ImageFrame) -> None:
        self.order.append(("image", img.stamp))


class Ticker(Component):
    name = "ticker"
    timer_period_s = 0.01
    out = Out("ticks", PressureMap)

    def on_timer(self, now_ns: int) -> None:
        self.out.publish(PressureMap(now_ns, "gelsight_skin", np.zeros((2, 2))))


def pressure(stamp: int, value: float) -> PressureMap:
    return PressureMap(stamp, "gelsight_skin", np.full((24, 32), value, np.float32))


def image(stamp: int) -> ImageFrame:
    return ImageFrame(stamp, "camera_color_optical_frame", "rgb8", np.full((4, 6, 3), stamp % 255, np.uint8))


def test_ports_and_handlers_are_discovered() -> None:
    assert set(Scaler.inputs()) == {"pressure"} and set(Scaler.outputs()) == {"scaled"}
    assert Scaler.inputs()["pressure"].qos == "sensor"
    assert Out("tactile/field", PressureMap, latched=True).qos == "latched"
    with pytest.raises(ValueError, match="qos"):
        In("x", PressureMap, qos="fast")


def test_params_are_validated_with_the_parameter_named() -> None:
    assert params_from_mapping(ScaleParams, {"gain": 1}).gain == 1.0  # YAML int for a float is fine
    with pytest.raises(ValidationError, match=r"'gain'.*outside \[0.0, 1.0\]"):
        params_from_mapping(ScaleParams, {"gain": 3.0})
    with pytest.raises(ValidationError, match=r"unknown parameter\(s\) \['gian'\]"):
        params_from_mapping(ScaleParams, {"gian": 0.2})
    with pytest.raises(ValidationError, match="'label'.*not one of"):
        params_from_mapping(ScaleParams, {"label": "third"})
    with pytest.raises(ValidationError, match="'gain'.*expected a number"):
        params_from_mapping(ScaleParams, {"gain": "high"})


def test_delivery_is_in_timestamp_order_across_sources_and_publishers() -> None:
    scaler, collector = Scaler(), Collector()
    host = LocalHost([scaler, collector])
    host.add_source([("gelsight/pressure", t, pressure(t, 0.2)) for t in (10, 30, 50)])
    host.add_source([("camera/color/image_raw", t, image(t)) for t in (5, 20, 40, 60)])
    host.run()
    host.close()
    stamps = [s for _, s in collector.order]
    assert stamps == sorted(stamps) == [5, 10, 20, 30, 40, 50, 60]
    assert scaler.seen == [10, 30, 50]
    assert np.allclose(collector.values[0], 0.1)


def test_bad_messages_are_dropped_counted_logged_and_the_host_keeps_going(caplog) -> None:
    scaler, collector = Scaler(), Collector()
    host = LocalHost([scaler, collector])
    good = registry.encode(pressure(1, 0.4))
    bad_encoding = registry.encode(image(2))  # an rgb8 image where a 32FC1 pressure map is expected
    host.add_source([
        ("gelsight/pressure", 1, RawMessage("sensor_msgs/msg/Image", good)),
        ("gelsight/pressure", 2, RawMessage("sensor_msgs/msg/Image", bad_encoding)),
        ("gelsight/pressure", 3, RawMessage("sensor_msgs/msg/Image", b"\x00\x01\x00\x00garbage")),
        ("gelsight/pressure", 4, RawMessage("sensor_msgs/msg/Image", good)),
    ])
    with caplog.at_level(logging.WARNING):
        stats = host.run()
    host.close()
    assert scaler.seen == [1, 1]  # stamps come from the message, both good ones got through
    assert stats.dropped_total == 2
    assert stats.delivered["/gelsight/pressure"] == 2
    lines = [r.getMessage() for r in caplog.records if "dropped" in r.getMessage()]
    assert len(lines) == 2 and all("scaler" in line and "gelsight/pressure" in line for line in lines)


def test_strict_cdr_round_trip_gives_the_same_results() -> None:
    results = []
    for strict in (False, True):
        collector = Collector()
        host = LocalHost([Scaler(), collector], strict_cdr=strict)
        host.add_source([("gelsight/pressure", t, pressure(t, t / 100)) for t in range(1, 6)])
        host.run()
        host.close()
        results.append(np.stack(collector.values))
    assert np.array_equal(results[0], results[1])


def test_timers_fire_on_the_simulated_clock_and_stop_with_the_traffic() -> None:
    collector = Collector()
    host = LocalHost([Ticker(), collector], remap={"ticks": "scaled"})
    host.add_source([("camera/color/image_raw", t, image(t)) for t in (0, 25_000_000)])
    stats = host.run()
    host.close()
    tick_stamps = [s for kind, s in collector.order if kind == "scaled"]
    assert tick_stamps[:3] == [0, 10_000_000, 20_000_000]
    assert stats.timer_calls["ticker"] == 3


def test_record_replay_and_sink_flush_on_close(tmp_path) -> None:
    src = tmp_path / "in.mcap"
    record_stream([("gelsight/pressure", t, pressure(t, 0.3)) for t in range(1, 4)], src, {"kind": "plant"})
    out = tmp_path / "out.mcap"
    host = LocalHost([Scaler()])
    host.add_sink(RecorderSink(out, qos_of=host.topic_qos))
    host.add_source(replay_source(src))
    with host:
        host.run()
    rec = open_recording(out)
    counts = {t.name: t.count for t in rec.topics()}
    assert counts == {"/gelsight/pressure": 3, "/scaled": 3}
    decoded = [registry.decode(m.data, m.typename, PressureMap) for m in rec.messages(topics=["/scaled"])]
    assert np.allclose(decoded[0].values, 0.15)
    assert "kind" in open_recording(src).metadata()["tactile_field_ros"]


def test_parameter_file_merges_wildcard_and_refuses_malformed(tmp_path) -> None:
    good = tmp_path / "p.yaml"
    good.write_text("/**:\n  ros__parameters:\n    shared: 1\nscaler:\n  ros__parameters:\n    gain: 0.25\n")
    assert load_parameter_file(good) == {"scaler": {"shared": 1, "gain": 0.25}}
    bad = tmp_path / "bad.yaml"
    bad.write_text("scaler:\n  gain: 0.25\n")
    with pytest.raises(ValidationError, match="no 'ros__parameters'"):
        load_parameter_file(bad)
