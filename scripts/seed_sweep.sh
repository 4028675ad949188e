#!/usr/bin/env bash
# More training seeds for the DRL rows of the headline Table II (`results` preset), one training
# at a time, each followed by its two Table II evaluations (100 trials, seeds 1000-1099).
# Resumable: rerun the same command; a finished run is skipped (OUT/.done/NAME), an unfinished one
# resumes from its checkpoint. Kept checkpoints every 100 episodes, for the along-training view.
# A stop-gap until the Snakemake workflow of docs/cluster.md runs these sweeps.
#
# Usage: scripts/seed_sweep.sh OUT [METHOD:ENV:SEED ...]   (default: the queue below)
set -uo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
BIN="${HUAUV_BIN:-$ROOT/build/apps/huauv}"
OUT="${1:?usage: seed_sweep.sh OUT [METHOD:ENV:SEED ...]}"; shift
JOBS="${*:-ddpg:1:2 ddpg:2:3 ddpg:1:3 ddpg:2:4 ddpg:1:4 ddpg:2:5 ddpg:1:5 ddpg:2:6 ddpg:1:6 ddpg:2:7 ddpg:1:7 sac:1:2 sac:2:4 sac:1:3 sac:2:5 sac:1:4 sac:2:6 sac:1:5 sac:2:7 sac:1:6 sac:1:7}"
mkdir -p "$OUT"/{configs,train,eval,logs,.done}
for m in ddpg sac; do
  for env in 1 2; do  # a run directory keeps the configs it started with
    [ -e "$OUT/configs/${m}_env${env}.yaml" ] || cp "$ROOT/configs/experiments/table2/${m}_env${env}.yaml" "$OUT/configs/"
  done
done
for j in $JOBS; do
  IFS=: read -r m env seed <<<"$j"
  name=${m}_env${env}_s${seed}
  [ -e "$OUT/.done/$name" ] && continue
  dir=$OUT/train/$name; resume=(); [ -e "$dir/checkpoint.bin" ] && resume=(--resume)
  cfg=$OUT/configs/${m}_env${env}.yaml
  echo "$(date +%T) train $name ${resume[*]}"
  t0=$SECONDS
  "$BIN" train "$cfg" --out "$dir" --seed "$seed" --keep-checkpoints-every 100 "${resume[@]}" >> "$OUT/logs/train_$name.log" 2>&1 \
    || { echo "train $name failed (rc $?), see $OUT/logs/train_$name.log"; exit 1; }
  echo "$(date +%T) trained $name in $((SECONDS - t0)) s" | tee -a "$OUT/logs/times.txt"
  for t in air_water water_air; do
    "$BIN" eval "$cfg" --test "$t" --checkpoint "$dir/checkpoint.bin" --trials 100 --seed 1000 \
      --out "$OUT/eval/env${env}_${t}_${m}_s${seed}.h5" >> "$OUT/logs/eval_$name.log" 2>&1 \
      || { echo "eval $name $t failed, see $OUT/logs/eval_$name.log"; exit 1; }
  done
  grep -i success "$OUT/logs/eval_$name.log" | tail -2
  touch "$OUT/.done/$name"
done
echo "seed_sweep: done; huauv report $OUT"
