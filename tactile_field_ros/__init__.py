# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Neural tactile fields, one package with its rooms as subpackages.

The core (geometry, sensors, fusion, model, planning, evaluation, synth) is ROS-free. Around it, with
imports pointing inwards only: ``msg_adapters`` (core types <-> ROS 2 messages, MCAP), ``nodes`` (the
node components, the local and rclpy hosts, the executables), ``jobs`` (offline work: capture,
fusion of recordings, datasets, evaluation, calibration, the demo) and ``cli`` (``tactile-field``).
Nothing else is installed at the top level, so no generic name (``nodes``) can clash with another
package's in a shared workspace. This file stays empty: every entry point imports it first.
"""
