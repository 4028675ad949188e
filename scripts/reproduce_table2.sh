#!/usr/bin/env bash
# Reproduces the paper's Table II and figures end to end:
#   training  DDPG and SAC on env 1 (1000 episodes) and env 2 (2500 episodes), per seed;
#   eval      the 12 Table II rows, 100 trials each (4 directions x DDPG, SAC, LEE);
#   report    OUT/table2.md, OUT/table2.csv, OUT/provenance.md;
#   figures   OUT/figures/*.png|pdf.
# Resumable: rerun the same command after an interruption. Finished steps are skipped (a step
# is finished when OUT/.done/<step> exists) and training resumes from its checkpoint.
#
# Usage: scripts/reproduce_table2.sh [--out DIR] [--seeds K] [--quick] [--preset results|mse|code|paper]
#   --preset  results (default): the configs behind results/, configs/experiments/table2/
#             {ddpg,sac}_env{1,2}.yaml;
#             mse: as results with the SAC's MSE critic loss, configs/experiments/ablations/
#             sac_mse_env{1,2}.yaml (results/sac_mse/); code: table2/code/; paper: table2/paper/
#             (the paper's 3x512 networks)
#   --quick   minutes-long smoke version (tiny networks, few episodes, 10 trials); CTest runs it
#   --seeds K repeats the DRL rows over K training seeds (0..K-1)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT="$ROOT/out/table2"
SEEDS=1
QUICK=0
PRESET=results
BIN="${HUAUV_BIN:-$ROOT/build/apps/huauv}"
PY=/usr/bin/python3
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="$2"; shift 2 ;;
    --seeds) SEEDS="$2"; shift 2 ;;
    --quick) QUICK=1; shift ;;
    --preset) PRESET="$2"; shift 2 ;;
    -h|--help) sed -n '2,17p' "$0"; exit 0 ;;
    *) echo "reproduce_table2: unknown argument $1" >&2; exit 2 ;;
  esac
done
# Config files under configs/experiments/ per method and env: CFG_<method>_<env>.
T=table2
case "$PRESET" in
  results) CFG_ddpg_1=$T/ddpg_env1; CFG_ddpg_2=$T/ddpg_env2; CFG_sac_1=$T/sac_env1; CFG_sac_2=$T/sac_env2 ;;
  mse) CFG_ddpg_1=$T/ddpg_env1; CFG_ddpg_2=$T/ddpg_env2; CFG_sac_1=ablations/sac_mse_env1; CFG_sac_2=ablations/sac_mse_env2 ;;
  code) CFG_ddpg_1=$T/code/ddpg_env1; CFG_ddpg_2=$T/code/ddpg_env2; CFG_sac_1=$T/code/sac_env1; CFG_sac_2=$T/code/sac_env2 ;;
  paper) CFG_ddpg_1=$T/paper/ddpg_env1; CFG_ddpg_2=$T/paper/ddpg_env2; CFG_sac_1=$T/paper/sac_env1; CFG_sac_2=$T/paper/sac_env2 ;;
  *) echo "--preset must be results, mse, code or paper" >&2; exit 2 ;;
esac
[ -x "$BIN" ] || { echo "reproduce_table2: $BIN not built (run scripts/build.sh)" >&2; exit 1; }
mkdir -p "$OUT"/{train,eval,logs,configs,.done}
OUT="$(cd "$OUT" && pwd)"
TRIALS=100

# Configs: the presets from configs/experiments/, resolved (`huauv config show`: a preset
# composes several files), or tiny quick variants written into OUT/configs.
for env in 1 2; do
  for m in ddpg sac; do
    dst="$OUT/configs/${m}_env${env}.yaml"
    src_var="CFG_${m}_${env}"; src="${!src_var}"
    new="$OUT/configs/.${m}_env${env}.yaml.new"
    if [ "$QUICK" = 1 ]; then
      eps=4; [ "$env" = 2 ] && eps=5
      cat > "$new" <<YAML
# quick smoke variant of configs/experiments/${src}.yaml
scenario: env${env}
method: ${m}
agent: {actor_hidden: [32, 32], critic_hidden: [32, 32], batch_size: 32, buffer_size: 5000, warmup: 64}
task: {max_steps: 60, train_arrival_radius: 0.5, progress_reward: 10.0}
train: {episodes: ${eps}, checkpoint_every: 2}
YAML
    else
      "$BIN" config show "$ROOT/configs/experiments/${src}.yaml" > "$new"
    fi
    # A run directory belongs to one set of configs: a changed config would mix results of two
    # experiments (or fail the checkpoint's config check on resume), so refuse it.
    # (A directory made before configs composed holds the preset file itself: it is the same
    # experiment when it resolves to the same config.)
    if [ -e "$dst" ] && ! cmp -s "$new" "$dst" && [ "$QUICK" = 0 ] && "$BIN" config show "$dst" 2>/dev/null | cmp -s - "$new"; then
      cp "$dst" "$new"
    fi
    if [ -e "$dst" ] && ! cmp -s "$new" "$dst"; then
      rm -f "$new"
      echo "reproduce_table2: $dst differs from the config this run would use now" \
        "(configs/experiments/${src}.yaml, --preset $PRESET, --quick $QUICK); use a new --out, or delete $OUT to start over" >&2
      exit 2
    fi
    mv "$new" "$dst"
  done
done
[ "$QUICK" = 1 ] && TRIALS=10

status() { printf '%s %-44s %s\n' "$(date +%H:%M:%S)" "$1" "$2"; }
# step NAME CMD...: runs CMD unless NAME is done; output to OUT/logs/NAME.log.
step() {
  local name="$1"; shift
  if [ -e "$OUT/.done/$name" ]; then status "$name" "skipped (done)"; return 0; fi
  local t0=$SECONDS
  if "$@" > "$OUT/logs/$name.log" 2>&1; then
    touch "$OUT/.done/$name"
    status "$name" "ok ($((SECONDS - t0)) s)"
  else
    local rc=$?
    status "$name" "FAILED rc=$rc (see $OUT/logs/$name.log)"
    exit "$rc"
  fi
}
train() {  # train CONFIG DIR SEED: resumes when a checkpoint exists
  local resume=()
  [ -e "$2/checkpoint.bin" ] && resume=(--resume)
  "$BIN" train "$1" --out "$2" --seed "$3" "${resume[@]}"
}

for seed in $(seq 0 $((SEEDS - 1))); do
  for env in 1 2; do
    for m in ddpg sac; do
      step "train_${m}_env${env}_s${seed}" train "$OUT/configs/${m}_env${env}.yaml" "$OUT/train/${m}_env${env}_s${seed}" "$seed"
    done
  done
done
# The LEE rows take a second and read configs/experiments/table2/lee_*.yaml directly: always
# rerun them, so a run directory never keeps LEE rows from an older version of those configs.
# The test poses are the scenario's named tests (configs/scenarios/), flown with --test.
rm -f "$OUT"/.done/eval_env*_lee
for env in 1 2; do
  for dir in air_water water_air; do
    step "eval_env${env}_${dir}_lee" "$BIN" eval "$ROOT/configs/experiments/table2/lee_env${env}_${dir}.yaml" --trials "$TRIALS" --seed 1000 \
      --out "$OUT/eval/env${env}_${dir}_lee.h5"
    for seed in $(seq 0 $((SEEDS - 1))); do
      for m in ddpg sac; do
        step "eval_env${env}_${dir}_${m}_s${seed}" "$BIN" eval "$OUT/configs/${m}_env${env}.yaml" --test "$dir" \
          --checkpoint "$OUT/train/${m}_env${env}_s${seed}/checkpoint.bin" --trials "$TRIALS" --seed 1000 \
          --out "$OUT/eval/env${env}_${dir}_${m}_s${seed}.h5"
      done
    done
  done
done
rm -f "$OUT/.done/report" "$OUT/.done/figures"   # cheap: always regenerate from the HDF5 files
step report "$BIN" report "$OUT"
step figures "$PY" "$ROOT/scripts/plot_figures.py" "$OUT"
status "all done" "$OUT/table2.md, $OUT/figures/"
