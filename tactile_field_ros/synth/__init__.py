# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""The synthetic world: procedural objects, renderer, GelSight Mini and mocap simulators."""
