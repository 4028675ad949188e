#!/usr/bin/env bash
# CTest: the --quick path of scripts/reproduce_table2.sh from scratch, then a rerun that must
# skip every finished step, and checks of the outputs (12 Table II rows, figures).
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
# Resumable: a second run skips every training and DRL eval step (the LEE rows always rerun).
"$(dirname "$0")/../scripts/reproduce_table2.sh" --quick --out "$OUT" > "$OUT/rerun.txt"
skipped=$(grep -c "skipped (done)" "$OUT/rerun.txt")
[ "$skipped" = 12 ] || { echo "rerun skipped $skipped steps, expected 12"; cat "$OUT/rerun.txt"; exit 1; }
# A run directory belongs to one set of configs: the full preset into the quick directory is
# refused with exit 2 before anything runs, and the quick configs stay as they were.
before=$(cat "$OUT"/configs/*.yaml | md5sum)
set +e; "$(dirname "$0")/../scripts/reproduce_table2.sh" --out "$OUT" > "$OUT/mixed.txt" 2>&1; rc=$?; set -e
[ "$rc" = 2 ] && grep -q "differs from the config this run would use" "$OUT/mixed.txt" \
  || { echo "mixing presets in one run directory: rc=$rc"; cat "$OUT/mixed.txt"; exit 1; }
[ "$(cat "$OUT"/configs/*.yaml | md5sum)" = "$before" ] || { echo "configs changed by a refused run"; exit 1; }
echo "reproduce --quick ok"
