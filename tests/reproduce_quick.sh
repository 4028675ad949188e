#!/usr/bin/env bash
# CTest: the --quick path of scripts/reproduce_table2.sh from scratch, then a rerun that must
# skip every finished step, and checks of the outputs (12 Table II rows, figures).
set -euo pipefail
OUT="$1"
rm -rf "$OUT"
"$(dirname "$0")/../scripts/reproduce_table2.sh" --quick --out "$OUT"
rows=$(tail -n +2 "$OUT/table2.csv" | wc -l)
[ "$rows" = 12 ] || { echo "table2.csv has $rows rows, expected 12"; exit 1; }
for f in fig_rewards_env1 fig_rewards_env2 fig_cmd_env1_air_water fig_cmd_env2_water_air fig_traj_env1_air_water fig_traj_env2_water_air; do
  [ -s "$OUT/figures/$f.png" ] && [ -s "$OUT/figures/$f.pdf" ] || { echo "missing figure $f"; exit 1; }
done
# LEE rows are evaluated even in quick mode: env 2 is 0 % (riser), env 1 water -> air 100 %.
grep -q '^2,Air-Water,LEE,.*,0.00,,1,10,' "$OUT/table2.csv" || { echo "env 2 LEE row not 0 %"; grep LEE "$OUT/table2.csv"; exit 1; }
grep -q '^1,Water-Air,LEE,.*,100.00,,1,10,' "$OUT/table2.csv" || { echo "env 1 water-air LEE row not 100 %"; grep LEE "$OUT/table2.csv"; exit 1; }
# Resumable: a second run skips every training and eval step.
"$(dirname "$0")/../scripts/reproduce_table2.sh" --quick --out "$OUT" > "$OUT/rerun.txt"
skipped=$(grep -c "skipped (done)" "$OUT/rerun.txt")
[ "$skipped" = 16 ] || { echo "rerun skipped $skipped steps, expected 16"; cat "$OUT/rerun.txt"; exit 1; }
# A run directory belongs to one set of configs: the full preset into the quick directory is
# refused with exit 2 before anything runs, and the quick configs stay as they were.
before=$(cat "$OUT"/configs/*.yaml | md5sum)
set +e; "$(dirname "$0")/../scripts/reproduce_table2.sh" --out "$OUT" > "$OUT/mixed.txt" 2>&1; rc=$?; set -e
[ "$rc" = 2 ] && grep -q "differs from the config this run would use" "$OUT/mixed.txt" \
  || { echo "mixing presets in one run directory: rc=$rc"; cat "$OUT/mixed.txt"; exit 1; }
[ "$(cat "$OUT"/configs/*.yaml | md5sum)" = "$before" ] || { echo "configs changed by a refused run"; exit 1; }
echo "reproduce --quick ok"
