#!/bin/bash
# CTest fuzz_sh_args: scripts/fuzz.sh refuses bad arguments with exit 2 and a message naming
# them, before it builds anything (so this runs in a second).
fz="$1/scripts/fuzz.sh"
fail=0
check() { # EXPECTED_TEXT ENV... -- ARGS...
  local want="$1"; shift
  local envs=()
  while [ "$1" != "--" ]; do envs+=("$1"); shift; done
  shift
  out="$(env "${envs[@]}" "$fz" "$@" 2>&1)"; rc=$?
  if [ "$rc" -ne 2 ] || [[ "$out" != *"$want"* ]]; then
    echo "FAIL: ${envs[*]} fuzz.sh $*: exit $rc, output: $out (wanted exit 2 and '$want')"; fail=1
  else
    echo "ok: ${envs[*]} fuzz.sh $*: $out"
  fi
}
check "SECONDS must be a whole number, got 'ten'" -- ten
check "unknown harness 'yaml'" -- 1 yaml
check "FUZZ_RUNS must be a whole number, got '1e6'" FUZZ_RUNS=1e6 -- 1 policy
check "FUZZ_TIMEOUT must be a whole number of seconds > 0, got '0'" FUZZ_TIMEOUT=0 -- 1 policy
check "FUZZ_TIMEOUT must be a whole number of seconds > 0, got '1.5'" FUZZ_TIMEOUT=1.5 -- 1 policy
check "SECONDS 0 needs FUZZ_RUNS" -- 0 policy
exit $fail
