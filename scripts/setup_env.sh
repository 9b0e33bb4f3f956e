#!/usr/bin/env bash
# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
#
# Idempotent environment setup for a plain Debian machine with Python 3.11 (no ROS needed):
# a .venv with pinned dependencies, torch==2.13.0 (CPU build), and this package installed editable.
# A second run only checks stamps and returns in about a second.
set -euo pipefail
cd "$(dirname "$0")/.."
PY=${PYTHON:-python3.11}
command -v "$PY" >/dev/null 2>&1 || PY=python3
VENV=.venv
WITH_DEV=${1:-}

if [ ! -x "$VENV/bin/python" ]; then
  echo "[setup] creating $VENV with $($PY --version)"
  "$PY" -m venv "$VENV"
fi
PIP=("$VENV/bin/python" -m pip --disable-pip-version-check -q)

if ! "$VENV/bin/python" -c "import importlib.metadata as m, sys; sys.exit(0 if m.version('torch').startswith('2.13.0') else 1)" 2>/dev/null; then
  echo "[setup] installing torch==2.13.0 (CPU build)"
  "${PIP[@]}" install torch==2.13.0
fi

want=requirements.txt
[ "$WITH_DEV" = "--dev" ] && want=requirements-dev.txt
stamp="$VENV/.stamp-$(basename "$want")"
digest=$(cat requirements.txt "$want" setup.py | sha256sum | cut -d' ' -f1)
if [ ! -f "$stamp" ] || [ "$(cat "$stamp")" != "$digest" ]; then
  echo "[setup] installing $want"
  "${PIP[@]}" install -r "$want"
  "${PIP[@]}" install --no-deps --no-build-isolation -e .
  echo "$digest" > "$stamp"
fi

if [ "$WITH_DEV" = "--dev" ] && [ ! -d /usr/lib/python3/dist-packages/ament_package ]; then
  # ament_package (pure Python) is what colcon's ament_python build needs; Debian ships it.
  if command -v apt-get >/dev/null 2>&1 && [ "$(id -u)" = 0 ]; then
    echo "[setup] installing Debian's python3-ament-package for the colcon build test"
    (apt-get install -y -q python3-ament-package >/dev/null 2>&1 || { apt-get update -q >/dev/null 2>&1 && apt-get install -y -q python3-ament-package >/dev/null; }) \
      || echo "[setup] warning: could not install python3-ament-package; the colcon build test will skip"
  else
    echo "[setup] note: python3-ament-package not installed (needs root apt); the colcon build test will skip"
  fi
fi
