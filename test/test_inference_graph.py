# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The inference graph of params/synthetic_inference.yaml: camera -> field_predictor -> planner.

Runs the shipped checkpoint through the local host exactly as `tactile-field run` does, with CDR
round trips on every message, and checks the latched field and the path that come out.
"""

from __future__ import annotations

import numpy as np

from tactile_field_ros.types import VoxelGrid
from tactile_field_ros_nodes.camera import CameraNode, CameraParams
from tactile_field_ros_nodes.field_predictor import DEFAULT_CHECKPOINT, FieldPredictorNode, PredictorParams
from tactile_field_ros_nodes.graph_runner import run_graph
from tactile_field_ros_nodes.local_host import LocalHost
from tactile_field_ros_nodes.planner import PlannerNode, PlannerParams


def test_shipped_checkpoint_exists_and_is_small() -> None:
    weights = DEFAULT_CHECKPOINT.with_name(DEFAULT_CHECKPOINT.name + ".safetensors")
    assert weights.is_file() and DEFAULT_CHECKPOINT.with_name(DEFAULT_CHECKPOINT.name + ".json").is_file()
    assert weights.stat().st_size <= 20 * 2**20


def test_camera_predictor_planner_graph_in_the_local_host() -> None:
    camera = CameraNode(CameraParams(source="synthetic", synthetic_kind="heavy", width=128, height=96, rate_hz=2.0,
                                     max_frames=1))
    predictor = FieldPredictorNode(PredictorParams(grid_size=32))
    planner = PlannerNode(PlannerParams(tau=0.09, time_limit=0.5))
    host = LocalHost([camera, predictor, planner], strict_cdr=True)
    with host:
        host.run(until_ns=int(0.4e9))
    assert predictor.predictions == 1
    field = predictor.last_field
    assert isinstance(field, VoxelGrid) and field.shape == (32, 32, 32) and field.frame_id == "tactile_field_view"
    assert np.all(field.values >= 0) and np.isfinite(field.values).all()
    assert planner.last_path is not None or planner.failures == 1
    if planner.last_path is not None:
        assert np.all(field.sample_nearest(planner.last_path.points) <= 0.09)


def test_run_command_library_on_the_parameter_file(repo_root) -> None:
    result = run_graph(repo_root / "params" / "synthetic_inference.yaml", duration_ns=int(0.6e9), progress=False,
                       overrides={"field_predictor": {"grid_size": 24}, "camera": {"width": 96, "height": 72}})
    names = [c.name for c in result.components]
    assert names == ["camera", "field_predictor", "planner"]
    assert result.stats.published["/tactile/predicted_field"] == 2  # 2 Hz for 0.6 s: the frames at 0 and 0.5 s
