#!/usr/bin/env bash
# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
# Quick start, command 2: set up (with test tools) and run the whole test suite. Extra args go to pytest.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup_env.sh --dev
# The venv's tools (pymcap-cli, colcon, ruff) are called by the tests as commands.
export PATH="$PWD/.venv/bin:$PATH"
# ROS 2 Jazzy for the rclpy, launch and rosbag2 tests (sourced, /opt/ros/jazzy or the shared core).
# shellcheck source=scripts/ros2_env.sh
. scripts/ros2_env.sh
exec .venv/bin/python -m pytest "$@"
