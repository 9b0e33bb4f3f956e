#!/usr/bin/env bash
# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
#
# Sourced (not run) by scripts/test.sh, after scripts/setup_env.sh: puts a ROS 2 Jazzy on top of .venv.
#   1. A sourced Jazzy (a workstation's /opt/ros/jazzy, or any ROS_DISTRO=jazzy underlay) is used as is.
#   2. Else /opt/ros/jazzy/setup.bash, when it exists, is sourced.
#   3. Else the prebuilt core in shared/ros2 (beside the clone, or $TACTILE_SHARED/ros2) is unpacked once
#      into .ros2_core/<sha256 of the tarball> (git-ignored), its Python requirements go into .venv, and
#      its activate.sh is sourced.
#   4. Else nothing: the rclpy tests skip and say why.
# Every case exports loopback-only discovery and a per-run ROS_DOMAIN_ID, so test traffic never leaves
# this machine and two runs side by side do not see each other's nodes.
# Sets TACTILE_ROS2_SOURCE to what it used (for the tests' skip reasons).

_tf_repo="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
_tf_shared="${TACTILE_SHARED:-$_tf_repo/../shared}"
_tf_tarball="$_tf_shared/ros2/ros2-jazzy-core-bookworm-py311-x86_64.tar.zst"
export TACTILE_ROS2_SOURCE=none

if [ "${ROS_DISTRO:-}" = jazzy ] && python3 -c "import rclpy" >/dev/null 2>&1; then
  export TACTILE_ROS2_SOURCE="sourced ROS 2 ${ROS_DISTRO}"
elif [ -f /opt/ros/jazzy/setup.bash ]; then
  # shellcheck disable=SC1091
  set +u; . /opt/ros/jazzy/setup.bash; set -u
  export TACTILE_ROS2_SOURCE=/opt/ros/jazzy
elif [ -f "$_tf_tarball" ]; then
  _tf_sum="$(sha256sum "$_tf_tarball" | cut -d' ' -f1)"
  _tf_dir="$_tf_repo/.ros2_core/$_tf_sum"
  if [ ! -f "$_tf_dir/.complete" ]; then
    echo "[ros2] unpacking the ROS 2 Jazzy core into ${_tf_dir#"$_tf_repo"/}"
    rm -rf "$_tf_dir" && mkdir -p "$_tf_dir"
    tar --zstd -xf "$_tf_tarball" -C "$_tf_dir"
    touch "$_tf_dir/.complete"
  fi
  _tf_req="$_tf_shared/ros2/requirements-runtime.txt"
  _tf_stamp="$_tf_repo/.venv/.stamp-ros2-runtime"
  _tf_req_sum="$(sha256sum "$_tf_req" | cut -d' ' -f1)"
  if [ ! -f "$_tf_stamp" ] || [ "$(cat "$_tf_stamp")" != "$_tf_req_sum" ]; then
    echo "[ros2] installing the core's Python requirements into .venv"
    "$_tf_repo/.venv/bin/python" -m pip --disable-pip-version-check -q install -r "$_tf_req"
    echo "$_tf_req_sum" > "$_tf_stamp"
  fi
  set +u
  # shellcheck disable=SC1091
  . "$_tf_shared/ros2/activate.sh" "$_tf_dir/jazzy"
  set -u
  export TACTILE_ROS2_SOURCE="shared ROS 2 Jazzy core ($_tf_sum)"
fi

if [ "$TACTILE_ROS2_SOURCE" != none ]; then
  export ROS_AUTOMATIC_DISCOVERY_RANGE=LOCALHOST
  # A domain of this run's own (0-101 are valid for every participant count Cyclone allows by default).
  export ROS_DOMAIN_ID="${ROS_DOMAIN_ID:-$(( ($$ % 90) + 10 ))}"
  export ROS_LOG_DIR="${ROS_LOG_DIR:-${TMPDIR:-/tmp}/tactile_field_ros-ros-log-$$}"
  # The ros2 CLI daemon would outlive the run; the tests pass --no-daemon where a verb takes it.
  echo "[ros2] using $TACTILE_ROS2_SOURCE, ROS_DOMAIN_ID=$ROS_DOMAIN_ID, discovery LOCALHOST"
else
  echo "[ros2] no ROS 2 Jazzy found (no sourced Jazzy, /opt/ros/jazzy or $_tf_tarball): rclpy tests will skip"
fi
unset _tf_repo _tf_shared _tf_tarball _tf_sum _tf_dir _tf_req _tf_stamp _tf_req_sum
