#!/bin/bash
# Issue 33: the quiet-machine measurements (every other process SIGSTOPped by the caller).
cd /work/wt-me
B=build/apps/huauv C=configs/experiments/table2/paper/sac_env1.yaml O=/work/runs/bench33
$B --version > $O/version.txt
{ date -u; uptime; } > $O/load_before.txt
for r in 1 2; do for t in 1 2; do
  /usr/bin/time -f "%e s wall" $B bench $C --precision bf16 --threads $t --seconds 1 --json > $O/bench_bf16_t${t}_r$r.json 2>> $O/bench_time.txt
done; done
/usr/bin/python3 bench/torch_ratio.py --bin $B --precision bf16 --rounds 3 --seconds 1 > $O/torch_ratio_bf16.txt 2>&1
/usr/bin/python3 bench/torch_ratio.py --bin $B --precision fp32 --rounds 3 --seconds 1 > $O/torch_ratio_fp32.txt 2>&1
{ date -u; uptime; } > $O/load_after.txt
