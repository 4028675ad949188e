#!/usr/bin/env bash
# Installs exactly the Debian 12 packages huauv needs to build, test and plot.
# Skips packages that are already installed. Needs root (or sudo) only when something is missing.
set -euo pipefail
PKGS=(
  g++ cmake make pkg-config git
  libeigen3-dev libode-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-h5py python3-numpy python3-yaml
  pybind11-dev python3-pytest
  # examples/sac_cleanrl.py and its test only (the test is skipped without them)
  python3-torch libopenblas0-pthread
)
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PKGS[@]} packages present"
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
