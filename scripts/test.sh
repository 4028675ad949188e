#!/usr/bin/env bash
# The test command: installs dependencies (with the optional SLURM group, for the slurm test),
# builds, and runs the whole suite through CTest.
set -euo pipefail
cd "$(dirname "$0")/.."
./scripts/install_deps.sh --slurm
./scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
