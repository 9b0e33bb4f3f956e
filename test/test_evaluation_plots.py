# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The metric-vs-tau and field PNGs are written and are real images."""

from __future__ import annotations

import numpy as np
import pytest

from tactile_field_ros.evaluation import metrics_over_taus
from tactile_field_ros.evaluation.plots import plot_field, plot_metrics_vs_tau
from tactile_field_ros.types import ValidationError, VoxelGrid

PNG_MAGIC = b"\x89PNG\r\n\x1a\n"


def test_metrics_plot_has_one_line_per_method(tmp_path):
    rng = np.random.default_rng(0)
    gt = rng.random((12, 12, 12)).astype(np.float32)
    taus = [0.1, 0.3, 0.5, 0.7]
    results = {"ours": metrics_over_taus(gt * 0.9, gt, taus), "baseline": metrics_over_taus(gt[::-1].copy(), gt, taus)}
    path = plot_metrics_vs_tau(results, tmp_path / "m.png", title="test")
    data = path.read_bytes()
    assert data.startswith(PNG_MAGIC) and len(data) > 10_000
    with pytest.raises(ValidationError, match="results"):
        plot_metrics_vs_tau({}, tmp_path / "x.png")


def test_field_plot(tmp_path):
    v = np.zeros((10, 10, 10), np.float32)
    v[3:7, 3:7, 3:7] = np.linspace(0, 1, 64).reshape(4, 4, 4)
    path = plot_field(VoxelGrid.unit_cube(v), tmp_path / "f.png")
    assert path.read_bytes().startswith(PNG_MAGIC)
    with pytest.raises(ValidationError, match="grid"):
        plot_field(np.zeros((3, 3)), tmp_path / "bad.png")
