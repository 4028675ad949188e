#!/usr/bin/env bash
# Builds the libFuzzer harnesses (fuzz/, docs/testing.md) with clang under ASan and UBSan into
# build-fuzz/ and runs each for SECONDS (default 60), one after the other:
#   scripts/fuzz.sh [SECONDS] [HARNESS ...]      HARNESS: config checkpoint policy h5 (default all)
#   FUZZ_RUNS=1000000 scripts/fuzz.sh 3600 config   at most that many executions (and SECONDS,
#                                                  unless 0)
#   FUZZ_TIMEOUT=600 ...                            an input's time limit in seconds (default 10):
#                     libFuzzer times it on the wall clock, so a campaign that may be paused
#                     (SIGSTOP, for a benchmark) needs a longer one, or it reports a false hang
# Each starts from its seeds (fuzz/corpus/HARNESS/) and past finds (tests/data/fuzz/HARNESS/);
# what it learns stays in build-fuzz/corpus/HARNESS/. A crash, a sanitizer report, a broken
# invariant or an input slower than 10 s (FUZZ_TIMEOUT) is saved under build-fuzz/artifacts/HARNESS/ and makes
# the script exit 1 (reproduce: build-fuzz/fuzz/fuzz_HARNESS FILE). Without clang and libFuzzer
# (scripts/install_deps.sh installs them) it says so and exits 0.
set -euo pipefail
cd "$(dirname "$0")/.."
SECONDS_EACH="${1:-60}"
shift || true
HARNESSES=("$@")
[ ${#HARNESSES[@]} -eq 0 ] && HARNESSES=(config checkpoint policy h5)
case "$SECONDS_EACH" in ''|*[!0-9]*) echo "fuzz.sh: SECONDS must be a whole number, got '$SECONDS_EACH'" >&2; exit 2;; esac
for h in "${HARNESSES[@]}"; do
  case "$h" in config|checkpoint|policy|h5) ;; *) echo "fuzz.sh: unknown harness '$h' (config, checkpoint, policy, h5)" >&2; exit 2;; esac
done
if [ -n "${FUZZ_RUNS:-}" ]; then
  case "$FUZZ_RUNS" in *[!0-9]*) echo "fuzz.sh: FUZZ_RUNS must be a whole number, got '$FUZZ_RUNS'" >&2; exit 2;; esac
fi
[ "$SECONDS_EACH" -eq 0 ] && [ -z "${FUZZ_RUNS:-}" ] && { echo "fuzz.sh: SECONDS 0 needs FUZZ_RUNS" >&2; exit 2; }
FUZZ_TIMEOUT="${FUZZ_TIMEOUT:-10}"
case "$FUZZ_TIMEOUT" in ''|0|*[!0-9]*) echo "fuzz.sh: FUZZ_TIMEOUT must be a whole number of seconds > 0, got '$FUZZ_TIMEOUT'" >&2; exit 2;; esac

CXX_FUZZ="${CXX_FUZZ:-clang++}"
CC_FUZZ="${CC_FUZZ:-clang}"
probe="$(mktemp -d)"
trap 'rm -rf "$probe"' EXIT
printf '#include <cstdint>\n#include <cstddef>\nextern "C" int LLVMFuzzerTestOneInput(const uint8_t*, size_t) { return 0; }\n' >"$probe/p.cpp"
if ! command -v "$CXX_FUZZ" >/dev/null || ! "$CXX_FUZZ" -fsanitize=fuzzer,address,undefined "$probe/p.cpp" -o "$probe/p" 2>"$probe/err"; then
  echo "fuzz.sh: SKIPPED: no $CXX_FUZZ with libFuzzer ($(head -c 200 "$probe/err" 2>/dev/null)); scripts/install_deps.sh installs clang and libfuzzer-14-dev"
  exit 0
fi

launcher=()
command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache -DCMAKE_C_COMPILER_LAUNCHER=ccache)
# Line tables only, not full debug information: the sanitizers' reports still name file and line,
# and build-fuzz/ takes less disk (a CI machine ran out of it).
CC="$CC_FUZZ" CXX="$CXX_FUZZ" cmake -S . -B build-fuzz -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHUAUV_FUZZ=ON \
  -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" -DCMAKE_C_FLAGS_RELWITHDEBINFO="-O2 -gline-tables-only -DNDEBUG" \
  -DBUILD_TESTING=OFF -DHUAUV_BENCH=OFF -DHUAUV_PYTHON=OFF "${launcher[@]}" >/dev/null
targets=()
for h in "${HARNESSES[@]}"; do targets+=(--target "fuzz_$h"); done
cmake --build build-fuzz -j"$(nproc)" "${targets[@]}"

# The harnesses' own allocations at exit (static configs, HDF5's free lists) are not leaks of an input.
# A 16 MB quarantine (default 256 MB): a use after free is still caught while the block is among
# the last 16 MB freed; the default's recycling and page faults cost fuzz_h5 a quarter of its CPU
# (its corpus replayed: 2.21 + 0.86 s user + sys -> 1.95 + 0.30 s).
export ASAN_OPTIONS="${ASAN_OPTIONS:-detect_leaks=1:quarantine_size_mb=16}"
export UBSAN_OPTIONS="${UBSAN_OPTIONS:-print_stacktrace=1}"
failed=()
for h in "${HARNESSES[@]}"; do
  work="build-fuzz/corpus/$h" art="build-fuzz/artifacts/$h/" log="build-fuzz/fuzz_$h.log"
  mkdir -p "$work" "$art"
  dirs=("$work" "fuzz/corpus/$h")
  [ -d "tests/data/fuzz/$h" ] && dirs+=("tests/data/fuzz/$h")
  limit=()
  [ "$SECONDS_EACH" -gt 0 ] && limit+=(-max_total_time="$SECONDS_EACH")
  [ -n "${FUZZ_RUNS:-}" ] && limit+=(-runs="$FUZZ_RUNS")
  dict=()
  [ -f "fuzz/$h.dict" ] && dict=(-dict="fuzz/$h.dict")
  echo "fuzz.sh: $h: ${limit[*]} (log $log)"
  rc=0
  "build-fuzz/fuzz/fuzz_$h" "${limit[@]}" "${dict[@]}" -timeout="$FUZZ_TIMEOUT" -rss_limit_mb=4096 -max_len=65536 \
    -print_final_stats=1 -close_fd_mask=1 -artifact_prefix="$art" "${dirs[@]}" >"$log" 2>&1 || rc=$?
  stats="$(grep -E '^#[0-9]+' "$log" | tail -1 | sed -E 's/^#([0-9]+)[[:space:]]+[A-Z]+[[:space:]]+/\1 execs, /' || true)"
  # A crashed harness leaves its scratch folder (fuzz/harness.cpp): remove those of dead
  # processes (another user's stays: kill -0 fails on it, and so does rm).
  for d in /dev/shm/huauv-fuzz-* "${TMPDIR:-/tmp}"/huauv-fuzz-*; do
    if [ -d "$d" ] && ! kill -0 "${d##*-}" 2>/dev/null; then rm -rf "$d" 2>/dev/null || true; fi
  done
  if [ "$rc" -ne 0 ]; then
    echo "fuzz.sh: $h: FOUND a failure (exit $rc): $(ls "$art" | head -3 | sed "s|^|$art|" | tr '\n' ' ')"
    grep -E "ERROR: |runtime error|HarnessFailure|what\(\)|SUMMARY" "$log" | head -5 | sed 's/^/  /'
    failed+=("$h")
  else
    echo "fuzz.sh: $h: ok: $stats"
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: failures in: ${failed[*]}"
  exit 1
fi
