#!/usr/bin/env bash
# CTest: the --quick path of scripts/reproduce_table2.sh (the Snakemake workflow with
# configs/sweeps/table2_quick.yaml) from scratch, then a rerun that must find nothing to do,
# and checks of the outputs (12 Table II rows, manifest, figures).
set -euo pipefail
OUT="$1"
rm -rf "$OUT"
"$(dirname "$0")/../scripts/reproduce_table2.sh" --quick --out "$OUT"
rows=$(tail -n +2 "$OUT/table2.csv" | wc -l)
[ "$rows" = 12 ] || { echo "table2.csv has $rows rows, expected 12"; exit 1; }
# One row per evaluation file: 8 DRL rows of one seed and the 4 LEE rows, with the same success.
[ "$(tail -n +2 "$OUT/table2_seeds.csv" | wc -l)" = 12 ] || { echo "table2_seeds.csv rows"; cat "$OUT/table2_seeds.csv"; exit 1; }
grep -q '^2,Water-Air,LEE,env2_water_air_lee.h5,10,.*,0.00,lee$' "$OUT/table2_seeds.csv" \
  || { echo "table2_seeds.csv LEE row"; cat "$OUT/table2_seeds.csv"; exit 1; }
grep -q '^1,Air-Water,DDPG,env1_air_water_ddpg_s0.h5,10,.*,deterministic$' "$OUT/table2_seeds.csv" \
  || { echo "table2_seeds.csv DDPG row not deterministic"; cat "$OUT/table2_seeds.csv"; exit 1; }
if grep -q "Not the docs/model.md" "$OUT/table2.md"; then echo "table2.md flags a deterministic run"; exit 1; fi
for f in fig_rewards_env1 fig_rewards_env2 fig_cmd_env1_air_water fig_cmd_env2_water_air fig_traj_env1_air_water fig_traj_env2_water_air; do
  [ -s "$OUT/figures/$f.png" ] && [ -s "$OUT/figures/$f.pdf" ] || { echo "missing figure $f"; exit 1; }
done
# The LEE rows are the full Table II configs even in quick mode: the paper's 100, 100, 0, 0 %.
for row in 1,Air-Water,100.00 1,Water-Air,100.00 2,Air-Water,0.00 2,Water-Air,0.00; do
  IFS=, read -r env dir pct <<< "$row"
  grep -q "^$env,$dir,LEE,.*,$pct,,1,10," "$OUT/table2.csv" \
    || { echo "env $env $dir LEE row not $pct %"; grep LEE "$OUT/table2.csv"; exit 1; }
done
# The manifest lists the 4 trainings (each with its 2 evals) and the 4 LEE rows.
[ "$(grep -c '^train,' "$OUT/manifest.csv")" = 4 ] && [ "$(grep -c '^baseline,' "$OUT/manifest.csv")" = 4 ] \
  && grep -q '^train,sac_env2_s0,table2/quick/sac_env2.yaml,,0,train/sac_env2_s0,configs/sac_env2.yaml,eval/env2_air_water_sac_s0.h5 eval/env2_water_air_sac_s0.h5$' "$OUT/manifest.csv" \
  || { echo "manifest.csv"; cat "$OUT/manifest.csv"; exit 1; }
for r in ddpg_env1 sac_env1 ddpg_env2 sac_env2; do
  [ -s "$OUT/train/${r}_s0/done.json" ] || { echo "no done marker for $r"; exit 1; }
  # The spec's fill_cores (2) on this local run: the trainings share the 2 cores.
  grep -q "^== .* start threads 1 --fill-cores 2$" "$OUT/train/${r}_s0/train.log" \
    || { echo "train $r did not run with --fill-cores 2"; cat "$OUT/train/${r}_s0/train.log"; exit 1; }
done
# Snakemake's timing of every training and evaluation: one benchmark file a job (4 + 12), each a
# header and one row whose wall seconds are positive.
[ "$(ls "$OUT"/benchmarks/train/*.tsv | wc -l)" = 4 ] && [ "$(ls "$OUT"/benchmarks/eval/*.tsv | wc -l)" = 12 ] \
  || { echo "benchmarks"; ls -R "$OUT/benchmarks"; exit 1; }
awk 'FNR == 1 && $1 != "s" { bad = 1 } FNR == 2 && !($1 > 0) { bad = 1 } END { exit bad }' "$OUT"/benchmarks/*/*.tsv \
  || { echo "benchmark files"; head "$OUT"/benchmarks/*/*.tsv; exit 1; }
# Resumable: a second run finds every step up to date and runs nothing (Snakemake prints no job).
t0=$(stat -c %Y "$OUT/table2.csv")
"$(dirname "$0")/../scripts/reproduce_table2.sh" --quick --out "$OUT" > "$OUT/rerun.txt" 2>&1
grep -q "^Nothing to be done" "$OUT/rerun.txt" && ! grep -Eq "^(local)?rule " "$OUT/rerun.txt" \
  || { echo "rerun did something"; cat "$OUT/rerun.txt"; exit 1; }
[ "$(stat -c %Y "$OUT/table2.csv")" = "$t0" ] || { echo "rerun rewrote table2.csv"; exit 1; }
# A run directory belongs to one set of configs: the full preset into the quick directory is
# refused with exit 2 before anything runs, and the quick configs stay as they were.
before=$(cat "$OUT"/configs/*.yaml | md5sum)
set +e; "$(dirname "$0")/../scripts/reproduce_table2.sh" --out "$OUT" > "$OUT/mixed.txt" 2>&1; rc=$?; set -e
[ "$rc" = 2 ] && grep -q "differs from the config this run would use" "$OUT/mixed.txt" \
  || { echo "mixing presets in one run directory: rc=$rc"; cat "$OUT/mixed.txt"; exit 1; }
[ "$(cat "$OUT"/configs/*.yaml | md5sum)" = "$before" ] || { echo "configs changed by a refused run"; exit 1; }
echo "reproduce --quick ok"
