#!/usr/bin/env bash
# Quickstart: installs packages, builds, and runs the main job on the embedded configs:
#   1. the Lee baseline (embedded `default`: env 1, air -> water, 0.25 m/s trajectory), 100 Table II trials;
#   2. a quick DDPG training (embedded `quick`, 30 episodes) and its 20-trial evaluation.
# Outputs go to out/quickstart/.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh
./scripts/build.sh
OUT=out/quickstart
mkdir -p "$OUT"
rm -rf "$OUT/quick_train"
build/apps/huauv eval default --trials 100 --out "$OUT/lee_default.h5"
build/apps/huauv train quick --out "$OUT/quick_train"
build/apps/huauv eval quick --checkpoint "$OUT/quick_train/checkpoint.bin" --out "$OUT/quick_eval.h5"
echo "quickstart: results in $OUT (see docs/hdf5_schema.md; scripts/read_h5_example.py prints them)"
