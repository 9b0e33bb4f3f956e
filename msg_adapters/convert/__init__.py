# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Core types <-> ROS 2 Jazzy messages, one module per message family.

Every converter builds messages through :func:`tactile_field_ros_msg_adapters.convert._backend.make`, so the same code
produces rosbags dataclasses (no ROS install) or rclpy messages (on a robot). Layouts and rules are
written down in ``docs/messages.md``.
"""
