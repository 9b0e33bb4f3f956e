# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Neural tactile fields: the ROS-free science (geometry, sensors, fusion, model, planning, evaluation, synth)."""
