# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The installed field_predictor segments a scene camera under rclpy, as in the local host.

``ros2 run`` of the camera (synthetic object on its table) and the predictor (``segmentation: grabcut``
with the object's box) from one parameter file, over DDS on loopback. The latched field a late subscriber
takes must be view-aligned (so the image met its pose and was segmented, not dropped) and equal to the
field the local host predicts from the same frame with the same file.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import yaml
from ros2_support import RosProcess
from rosbag2_support import take_latched, wait_subscribed

from tactile_field_ros.synth.objects import make_object
from tactile_field_ros.types import VoxelGrid
from tactile_field_ros_msg_adapters import registry
from tactile_field_ros_nodes.graph_runner import build_components
from tactile_field_ros_nodes.local_host import LocalHost

KIND, SEED, FRAMES = "heavy", 205, 3
FIELD_TOPIC, FIELD_TYPE = "/tactile/predicted_field", "sensor_msgs/msg/PointCloud2"
#: torch and the checkpoint load first on a loaded 2-core machine; a healthy run takes ~20 s.
TIMEOUT_S = 240


class _Fields:
    """A local-host sink keeping every field the predictor publishes."""

    def __init__(self) -> None:
        self.fields: list[VoxelGrid] = []

    def wants(self, topic: str) -> bool:
        return topic == FIELD_TOPIC

    def write(self, topic: str, typename: str, stamp_ns: int, payload: VoxelGrid) -> None:
        self.fields.append(payload)

    def close(self) -> None:
        """Nothing to flush."""


def _params(path: Path) -> Path:
    lo, hi = make_object(KIND, SEED).bbox
    doc = {"camera": {"ros__parameters": {"source": "synthetic", "synthetic_kind": KIND, "synthetic_seed": SEED,
                                          "synthetic_background": "scene", "width": 160, "height": 120,
                                          "rate_hz": 2.0, "max_frames": FRAMES}},
           "field_predictor": {"ros__parameters": {"grid_size": 16, "segmentation": "grabcut",
                                                   "object_bbox_min": lo.tolist(), "object_bbox_max": hi.tolist()}}}
    path.write_text(yaml.safe_dump(doc))
    return path


def test_installed_predictor_segments_the_scene_camera(ros2_install: dict[str, str], tmp_path: Path) -> None:
    params = _params(tmp_path / "scene_inference.yaml")
    sink = _Fields()
    with LocalHost(build_components(params)) as host:
        host.add_sink(sink)
        host.run(until_ns=int((FRAMES - 0.5) * 0.5e9))
    procs: list[RosProcess] = []
    try:
        procs.append(RosProcess(["ros2", "run", "tactile_field_ros", "field_predictor", "--ros-args",
                                 "--params-file", str(params)], ros2_install, log_path=tmp_path / "predictor.log"))
        wait_subscribed(ros2_install, {"/camera/color/image_raw": 1, "/camera/pose_in_object": 1}, TIMEOUT_S)
        procs.append(RosProcess(["ros2", "run", "tactile_field_ros", "camera", "--ros-args", "--params-file",
                                 str(params)], ros2_install, log_path=tmp_path / "camera.log"))
        cdr = take_latched(ros2_install, FIELD_TOPIC, FIELD_TYPE, tmp_path / "field.cdr", TIMEOUT_S)
    finally:
        done = [p.stop() for p in procs]
    field = registry.decode(cdr, FIELD_TYPE, VoxelGrid)
    assert field.frame_id == "object" and field.shape == (16, 16, 16)
    assert all(d.returncode == 0 for d in done), [d.output[-1500:] for d in done]
    assert "dropped image" not in done[0].output
    assert sink.fields, "the local host published no field"
    gaps = [float(np.abs(f.values - field.values).max()) for f in sink.fields]
    assert min(gaps) < 1e-4, gaps
