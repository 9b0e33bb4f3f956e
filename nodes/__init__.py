# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Node components, the local and rclpy hosts, and the tactile-field command-line tool."""
