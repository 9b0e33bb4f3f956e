# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""RRT* planning over superlevel sets of tactile fields, and planning trials."""
