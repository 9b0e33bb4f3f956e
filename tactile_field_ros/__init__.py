# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Neural tactile fields: the ROS-free core (geometry, sensors, fusion, model, planning, evaluation, synth).

It never imports ROS, message types or the rooms around it: ``msg_adapters/`` (core types <-> ROS 2
messages, MCAP; installed as ``tactile_field_ros_msg_adapters``) and ``nodes/`` (components, hosts,
executables, offline jobs and the ``tactile-field`` CLI; installed as ``tactile_field_ros_nodes``).
This file stays empty: every entry point imports it first.
"""
