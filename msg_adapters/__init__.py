# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Conversions between core types and ROS 2 messages, CDR, and MCAP recordings."""
