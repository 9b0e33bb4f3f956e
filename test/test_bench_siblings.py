# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""bench/bench_siblings.py: one module per bench script, shared by the benches that score alike."""

from __future__ import annotations

import pytest


def test_a_bench_is_loaded_once_and_shared_with_the_benches_that_use_it(load_bench):
    scale = load_bench("learnability_scale")
    assert load_bench("learnability_scale") is scale
    progress = load_bench("training_progress")
    paired = load_bench("paired_checkpoints")
    # both score through this very module, so their figures cannot drift from a finished run's
    assert progress.load_sibling("learnability_scale") is scale is paired.load_sibling("learnability_scale")


def test_a_missing_bench_is_named(load_bench):
    with pytest.raises(FileNotFoundError, match="no_such_bench.py: no such bench"):
        load_bench("no_such_bench")
