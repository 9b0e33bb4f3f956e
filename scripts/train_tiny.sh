#!/usr/bin/env bash
# Copyright 2026 The tactile_field_ros Authors
# SPDX-License-Identifier: Apache-2.0
#
# The run that made the shipped tiny checkpoints, end to end, on 2 CPU cores:
#   synth (40 objects, 2 processes) -> calibrate-gelsight -> build-dataset (32 train / 8 held out, 120 rendered
#   views of 64x64, 100^3 ground truth) -> train photometric-only (24 min, one core), then
#   ours = that checkpoint fine-tuned with the full loss (6 min, one core) -> evaluate (8 held-out objects x
#   EVAL_VIEWS views) -> copy checkpoints + report to tactile_field_ros/model/weights/.
# Idempotent: every stage is skipped when its output exists (delete it to redo that stage).
# Environment: DATA (default <repo>/data), RUNS (default <repo>/runs), EVAL_VIEWS (default 60: 120 takes ~25 min on 2 cores),
#              OBJECTS (default 40), GELSIGHT_FRAMES (default 2000), VIEWS (default 120), SHIP (default 1).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
cd "$ROOT"
[ -f .venv/bin/activate ] && source .venv/bin/activate
DATA="${DATA:-$ROOT/data}"
RUNS="${RUNS:-$ROOT/runs}"
OBJECTS="${OBJECTS:-40}"
GELSIGHT_FRAMES="${GELSIGHT_FRAMES:-2000}"
VIEWS="${VIEWS:-120}"
EVAL_VIEWS="${EVAL_VIEWS:-60}"
SHIP="${SHIP:-1}"
REC="$DATA/recordings"
DATASET="$DATA/dataset"
CAL="$DATA/gelsight_calibration.safetensors"
WEIGHTS="$ROOT/tactile_field_ros/model/weights"
CONFIGS="$ROOT/tactile_field_ros/model/configs"
stamp() { echo "[$(date +%H:%M:%S)] $*"; }
mkdir -p "$REC" "$RUNS"

# 1. captures: half the objects per process (object i has seed i; names are unique)
half=$((OBJECTS / 2))
if [ "$(ls "$REC"/*.mcap 2>/dev/null | wc -l)" -lt "$OBJECTS" ]; then
  stamp "synth: $OBJECTS objects, $GELSIGHT_FRAMES GelSight frames each, 40 views of 128x96"
  tactile-field synth --objects "$half" --kind all --seed 0 --out "$REC" --views 40 \
      --gelsight-frames "$GELSIGHT_FRAMES" --width 128 --height 96 --no-sheet > "$DATA/synth_a.log" 2>&1 &
  a=$!
  tactile-field synth --objects $((OBJECTS - half)) --kind all --seed "$half" --out "$REC" --views 40 \
      --gelsight-frames "$GELSIGHT_FRAMES" --width 128 --height 96 --no-sheet > "$DATA/synth_b.log" 2>&1 &
  b=$!
  wait "$a" "$b"
fi
# light-lantern-13's presses never register a contact (no frame can be fused; build-dataset skips it with a
# warning), so one more light object keeps the set at 40 usable objects (32 train / 8 held out)
if [ ! -f "$REC/light-mug-41.mcap" ]; then
  tactile-field synth --objects 1 --kind light --seed 41 --out "$REC" --views 40 \
      --gelsight-frames "$GELSIGHT_FRAMES" --width 128 --height 96 --no-sheet > "$DATA/synth_c.log" 2>&1
fi

# 2. GelSight calibration from a simulated ball-press session
if [ ! -f "$CAL" ]; then
  stamp "calibrate-gelsight"
  tactile-field calibrate-gelsight --synthetic-ball "$DATA/calibration_ball.mcap" --out "$CAL" --overwrite
fi

# 3. dataset: fusion of every recording + rendered views, split by object
if [ ! -f "$DATASET/manifest.json" ]; then
  stamp "build-dataset"
  tactile-field build-dataset "$REC"/*.mcap --out "$DATASET" --views "$VIEWS" --calibration "$CAL" \
      --test-objects 8 --workers 2 --quiet
fi
# the configs name <repo>/data/dataset; point it at DATASET when DATA lives elsewhere
if [ "$DATASET" != "$ROOT/data/dataset" ] && [ ! -e "$ROOT/data/dataset" ]; then
  mkdir -p "$ROOT/data" && ln -s "$DATASET" "$ROOT/data/dataset"
fi

# 4. photometric-only from scratch (24 min, one core: the baseline), then ours = that checkpoint fine-tuned with
#    the full loss (6 min, one core), as the paper fine-tunes a pretrained LRM:
#    30 min of wall time for ours in all
BASE="$RUNS/tiny_photometric_only"
if [ ! -f "$BASE/tiny_photometric_only.safetensors" ]; then
  stamp "train tiny_photometric_only"
  tactile-field train "$CONFIGS/tiny_photometric_only.yaml" --out-dir "$BASE" --no-progress > "$RUNS/tiny_photometric_only.log" 2>&1
fi
if [ ! -f "$RUNS/tiny_tactile/tiny_tactile.safetensors" ]; then
  stamp "train tiny_tactile (from $BASE/tiny_photometric_only)"
  tactile-field train "$CONFIGS/tiny_tactile.yaml" --out-dir "$RUNS/tiny_tactile" --init "$BASE/tiny_photometric_only" \
      --no-progress > "$RUNS/tiny_tactile.log" 2>&1
fi

# 5. evaluation on the held-out objects
EVAL="$RUNS/evaluation"
if [ ! -f "$EVAL/metrics.json" ]; then
  stamp "evaluate ($EVAL_VIEWS views per held-out object)"
  tactile-field evaluate "$RUNS/tiny_tactile/tiny_tactile" "$DATASET" --baseline "$RUNS/tiny_photometric_only/tiny_photometric_only" \
      --out "$EVAL" --views "$EVAL_VIEWS" --workers 2 --quiet | tee "$RUNS/evaluation.log"
fi

# 6. ship: checkpoints (weights + JSON config), the configs that made them, the evaluation figures
if [ "$SHIP" = "1" ]; then
  mkdir -p "$WEIGHTS/evaluation"
  for name in tiny_photometric_only tiny_tactile; do
    cp "$RUNS/$name/$name.safetensors" "$RUNS/$name/$name.json" "$WEIGHTS/"
    cp "$RUNS/$name/metrics.jsonl" "$WEIGHTS/evaluation/${name}_train_log.jsonl"
  done
  cp "$EVAL/metrics.json" "$EVAL/metrics_vs_tau.png" "$EVAL/qualitative.png" "$WEIGHTS/evaluation/"
  # the numbers part of EVALUATION.md (below its "<!-- generated -->" line) is rewritten from these files
  python bench/train_tiny.py --runs "$RUNS" --dataset "$DATASET" --markdown "$WEIGHTS/EVALUATION.md"
  stamp "shipped to $WEIGHTS ($(du -ch "$WEIGHTS"/*.safetensors | tail -1 | cut -f1))"
fi
stamp "done"
