#!/bin/bash
# Issue 33's quiet-machine measurement (docs/speed.md, BF16 updates), as run on 2026-12-24: stop
# every other process first (it measured with all of them under SIGSTOP). Writes beside itself.
set -euo pipefail
O="$(cd "$(dirname "$0")" && pwd)"
cd "$O/../../.."
B="${HUAUV_BIN:-build/apps/huauv}" C=configs/experiments/table2/paper/sac_env1.yaml
$B --version > $O/version.txt
{ date -u; uptime; } > $O/load_before.txt
for r in 1 2; do for t in 1 2; do
  $B bench $C --precision bf16 --threads $t --seconds 1 --json > $O/bench_bf16_t${t}_r$r.json
done; done
/usr/bin/python3 bench/torch_ratio.py --bin $B --precision bf16 --rounds 3 --seconds 1 > $O/torch_ratio_bf16.txt 2>&1
/usr/bin/python3 bench/torch_ratio.py --bin $B --precision fp32 --rounds 3 --seconds 1 > $O/torch_ratio_fp32.txt 2>&1
{ date -u; uptime; } > $O/load_after.txt
