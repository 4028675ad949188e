#!/usr/bin/env bash
# CTest: scripts/analysis/eval_kept_checkpoints.py on a tiny SAC run with a checkpoint kept every
# episode. Its CSV must hold one row per kept checkpoint and direction, each equal to a direct
# `huauv eval` of that checkpoint, and a rerun must evaluate nothing again.
set -euo pipefail
OUT="$1"
BIN="${HUAUV_BIN:?}"
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
rm -rf "$OUT"; mkdir -p "$OUT"
cat > "$OUT/sac.yaml" <<YAML
scenario: env1
method: sac
agent: {actor_hidden: [32, 32], critic_hidden: [32, 32], batch_size: 32, buffer_size: 5000, warmup: 64}
task: {max_steps: 60, train_arrival_radius: 0.5, progress_reward: 10.0}
train: {episodes: 3, eval_every: 0, keep_checkpoints_every: 1}
YAML
"$BIN" train "$OUT/sac.yaml" --out "$OUT/run" > "$OUT/train.log"
/usr/bin/python3 "$ROOT/scripts/analysis/eval_kept_checkpoints.py" "$OUT/run" --trials 3 --paper 72 75 > "$OUT/kept.txt"
CSV="$OUT/run/kept_eval/kept_checkpoints.csv"
[ "$(tail -n +2 "$CSV" | wc -l)" = 6 ] || { echo "expected 6 rows"; cat "$CSV"; exit 1; }
[ -s "$OUT/run/kept_eval/kept_checkpoints.png" ] && [ -s "$OUT/run/kept_eval/kept_checkpoints.pdf" ] || { echo "no figure"; exit 1; }
# Episode 2, water -> air from START, evaluated directly with TRIALS trials: same success and
# times as its row in CSV.
direct_equals_row() {  # START TRIALS CSV NAME
  "$BIN" eval "$OUT/run/config.yaml" --checkpoint "$OUT/run/checkpoints/ep00002.bin" --start "$1" --target 0,0,2.5 \
    --trials "$2" --seed 1000 --no-trajectories --out "$OUT/$4.h5" > "$OUT/$4.txt"
  /usr/bin/python3 - "$OUT/$4.h5" "$3" "$1" <<'PY'
import csv, sys, h5py, numpy as np
f = h5py.File(sys.argv[1], "r")
assert list(f.attrs["start"]) == [float(v) for v in sys.argv[3].split(",")], f.attrs["start"]
g = f["eval"]
row = [r for r in csv.DictReader(open(sys.argv[2])) if r["episode"] == "2" and r["direction"] == "water_air"][0]
want = {"success_pct": np.mean(g["success"][:]) * 100, "t_air_mean": g["t_air"][:].mean(), "t_under_std": g["t_under"][:].std()}
for k, v in want.items():
    assert f"{v:.2f}" == row[k], (k, v, row[k])
PY
}
direct_equals_row 2,3,-1 3 "$CSV" direct
grep -q "(6 evaluations run, 0 reused)" "$OUT/kept.txt" || { echo "first run"; cat "$OUT/kept.txt"; exit 1; }
# Resumable: a rerun evaluates nothing again and writes the same CSV.
cp "$CSV" "$OUT/first.csv"
/usr/bin/python3 "$ROOT/scripts/analysis/eval_kept_checkpoints.py" "$OUT/run" --trials 3 > "$OUT/rerun.txt"
grep -q "(0 evaluations run, 6 reused)" "$OUT/rerun.txt" || { echo "rerun"; cat "$OUT/rerun.txt"; exit 1; }
cmp -s "$CSV" "$OUT/first.csv" || { echo "rerun changed the CSV"; exit 1; }
# More trials than a file holds: that file is evaluated again.
/usr/bin/python3 "$ROOT/scripts/analysis/eval_kept_checkpoints.py" "$OUT/run" --trials 4 > "$OUT/more.txt"
grep -q "(6 evaluations run, 0 reused)" "$OUT/more.txt" || { echo "--trials 4"; cat "$OUT/more.txt"; exit 1; }
# --mirror: the reflected tests (y -> -y) into their own files and CSV; episode 2, water -> air
# equals a direct evaluation from (2, -3, -1), and the unreflected CSV is left as it was.
cp "$CSV" "$OUT/before_mirror.csv"
/usr/bin/python3 "$ROOT/scripts/analysis/eval_kept_checkpoints.py" "$OUT/run" --trials 4 --mirror > "$OUT/mirror.txt"
grep -q "(6 evaluations run, 0 reused)" "$OUT/mirror.txt" || { echo "--mirror"; cat "$OUT/mirror.txt"; exit 1; }
MCSV="$OUT/run/kept_eval/kept_checkpoints_mirror.csv"
[ "$(tail -n +2 "$MCSV" | wc -l)" = 6 ] && [ -s "$OUT/run/kept_eval/kept_checkpoints_mirror.png" ] || { echo "mirror outputs"; exit 1; }
cmp -s "$CSV" "$OUT/before_mirror.csv" || { echo "--mirror changed the unreflected CSV"; exit 1; }
direct_equals_row 2,-3,-1 4 "$MCSV" direct_mirror
# A run without kept checkpoints is a clear error.
set +e; /usr/bin/python3 "$ROOT/scripts/analysis/eval_kept_checkpoints.py" "$OUT" > "$OUT/err.txt" 2>&1; rc=$?; set -e
[ "$rc" != 0 ] && grep -q "keep_checkpoints_every" "$OUT/err.txt" || { echo "missing checkpoints: rc=$rc"; cat "$OUT/err.txt"; exit 1; }
echo "eval_kept_checkpoints ok"
