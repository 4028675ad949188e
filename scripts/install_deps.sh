#!/usr/bin/env bash
# Installs exactly the Debian 12 packages huauv needs to build, test and plot.
# Skips packages that are already installed. Needs root (or sudo) only when something is missing.
#   install_deps.sh           what building, quickstart and the suite without SLURM need
#   install_deps.sh --slurm   also munge, SLURM 22.05 and Snakemake 7.21 for the workflow and for
#                             the private one-node cluster of tests/slurm (docs/cluster.md)
#   install_deps.sh --fuzz    also clang 14 and libFuzzer for scripts/fuzz.sh (docs/testing.md)
# The test command (scripts/test.sh) takes both groups.
set -euo pipefail
PKGS=(
  g++ cmake make pkg-config git
  libeigen3-dev libode-dev libyaml-cpp-dev libcli11-dev libspdlog-dev libfmt-dev libhdf5-dev
  libgtest-dev libgmock-dev libbenchmark-dev
  python3 python3-matplotlib python3-h5py python3-numpy python3-yaml python3-scipy
  pybind11-dev python3-pytest
  # examples/sac_cleanrl.py and its test only (the test is skipped without them)
  python3-torch libopenblas0-pthread
)
# huauv view (docs/viewer.md): Debian's chromium for its browser test, and Debian's nodejs and
# npm for the page's build, unless a node with its own npm is installed (Debian's npm would
# conflict with it).
PKGS+=(chromium)
command -v node >/dev/null || PKGS+=(nodejs)
command -v npm >/dev/null || PKGS+=(npm)
# The page's npm packages (viewer/package-lock.json), whenever the lock file is newer than the
# install: the build bundles from them with no network.
viewer_npm() {
  local v
  v="$(cd "$(dirname "$0")/.." && pwd)/viewer"
  if [ ! -f "$v/node_modules/.package-lock.json" ] || [ "$v/package-lock.json" -nt "$v/node_modules/.package-lock.json" ]; then
    echo "install_deps: npm ci in viewer/"
    (cd "$v" && npm ci --no-audit --no-fund --loglevel=error)
  fi
}
# Optional groups: the Snakemake workflow and the SLURM test (scripts/cluster/slurm_local.sh);
# the fuzz harnesses (clang's ASan/UBSan runtimes come with clang, libFuzzer's driver with
# libfuzzer-14-dev).
for opt in "$@"; do
  case "$opt" in
    --slurm) PKGS+=(munge slurm-wlm snakemake procps) ;;
    --fuzz) PKGS+=(clang libfuzzer-14-dev) ;;
    *) echo "install_deps: unknown option '$opt' (--slurm, --fuzz)" >&2; exit 2 ;;
  esac
done
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install_deps: all ${#PKGS[@]} packages present"
  viewer_npm
  exit 0
fi
echo "install_deps: installing ${missing[*]}"
SUDO=""
[ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
viewer_npm
