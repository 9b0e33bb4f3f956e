#!/usr/bin/env bash
# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
# Quick start, command 1: set up and run the whole pipeline on the synthetic world, writing under OUT.
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/setup_env.sh
exec .venv/bin/tactile-field demo --out "${1:-demo_out}"
