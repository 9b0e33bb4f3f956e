# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Pose sync, tactile point clouds and the ground-truth tactile field S(x) (paper eq. 5)."""
