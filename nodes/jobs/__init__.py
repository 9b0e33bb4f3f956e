# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
"""Offline jobs: synthetic capture, fusing recordings, datasets, evaluation, GelSight calibration, the demo.

They run the node components in the local host and read and write recordings, so they sit above
``nodes`` and ``msg_adapters``; the ``tactile-field`` subcommands (``cli``) are thin wrappers around them.
"""
