#!/usr/bin/env bash
# The test command: installs dependencies (with the optional SLURM group, for the slurm test, and
# the fuzz group), builds, runs the whole suite through CTest, then each fuzz harness for 20 s
# under ASan and UBSan (scripts/fuzz.sh, docs/testing.md).
set -euo pipefail
cd "$(dirname "$0")/.."
# The free disk, at the start and at the end (a CI machine once ran out of it mid-suite).
df -h . /tmp
trap 'df -h . /tmp' EXIT
./scripts/install_deps.sh --slurm --fuzz
./scripts/build.sh
ctest --test-dir build --output-on-failure -j"$(nproc)" --timeout 600
./scripts/fuzz.sh 20
