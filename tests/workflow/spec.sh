#!/usr/bin/env bash
# CTest workflow_sweep_spec: expansion of the sweep specs (workflow/scripts/sweep.py prepare) and
# its errors. critic_loss.yaml: 2 losses x seeds 0-9 = 20 runs named sac_env2-critic_loss=<loss>_s<seed>,
# each with its two evals, resolved with --set (agent.critic_loss in the written config); the
# Table II specs keep the names the report and figures read; bad specs exit 2 naming file and key.
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
W=$(realpath -m "${1:?usage: spec.sh WORKDIR}")
BIN=${HUAUV_BIN:-$REPO/build/apps/huauv}
PY=/usr/bin/python3
S="$PY $REPO/workflow/scripts/sweep.py"
fail() { echo "sweep_spec: FAIL: $*"; exit 1; }
rm -rf "$W" && mkdir -p "$W"

$S prepare "$REPO/configs/sweeps/critic_loss.yaml" "$W/cl" --bin "$BIN" >/dev/null
M=$W/cl/manifest.csv
[ "$(grep -c '^train,' "$M")" = 20 ] || fail "critic_loss: $(grep -c '^train,' "$M") runs, expected 20"
grep -qx 'train,sac_env2-critic_loss=huber_s7,table2/sac_env2.yaml,agent.critic_loss=huber,7,train/sac_env2-critic_loss=huber_s7,configs/sac_env2-critic_loss=huber.yaml,eval/sac_env2-critic_loss=huber_s7_air_water.h5 eval/sac_env2-critic_loss=huber_s7_water_air.h5' "$M" \
  || { cat "$M"; fail "critic_loss manifest row"; }
for l in mse huber; do
  grep -q "critic_loss: $l" "$W/cl/configs/sac_env2-critic_loss=$l.yaml" || fail "configs/sac_env2-critic_loss=$l.yaml lacks critic_loss $l"
  # The written config is huauv's own resolution of the experiment with the override.
  "$BIN" config show "$REPO/configs/experiments/table2/sac_env2.yaml" --set agent.critic_loss=$l | grep -v '^#' \
    | cmp -s - "$W/cl/configs/sac_env2-critic_loss=$l.yaml" || fail "configs/sac_env2-critic_loss=$l.yaml is not config show --set"
done
# --seeds overrides the spec; a prepare that changes nothing rewrites nothing.
t=$(stat -c %Y.%y "$M")
sleep 1.1
$S prepare "$REPO/configs/sweeps/critic_loss.yaml" "$W/cl" --bin "$BIN" >/dev/null
[ "$(stat -c %Y.%y "$M")" = "$t" ] || fail "an unchanged prepare rewrote manifest.csv"
$S prepare "$REPO/configs/sweeps/table2.yaml" "$W/t2" --bin "$BIN" --seeds 3 >/dev/null
[ "$(grep -c '^train,' "$W/t2/manifest.csv")" = 12 ] && grep -q '^train,sac_env2_s2,table2/sac_env2.yaml,,2,train/sac_env2_s2,configs/sac_env2.yaml,eval/env2_air_water_sac_s2.h5 eval/env2_water_air_sac_s2.h5$' "$W/t2/manifest.csv" \
  || { cat "$W/t2/manifest.csv"; fail "table2 --seeds 3"; }

# Errors: exit 2, naming the file and the key.
bad() {  # bad 'YAML' 'expected message part'
  printf '%s\n' "$1" > "$W/bad.yaml"
  set +e; out=$($S prepare "$W/bad.yaml" "$W/bad" --bin "$BIN" 2>&1); rc=$?; set -e
  [ "$rc" = 2 ] && grep -qF -- "$2" <<<"$out" && grep -qF "$W/bad.yaml" <<<"$out" \
    || fail "spec '$1': rc=$rc, message '$out' (expected '$2')"
}
E='experiments: [{experiment: table2/quick/ddpg_env1.yaml}]'
bad "$E
seed: 3" "unknown key 'seed'"
bad 'experiments: [{experiment: table2/nope.yaml}]' "experiments[0]: experiment 'table2/nope.yaml': no file configs/experiments/table2/nope.yaml"
bad "$E
seeds: 0" "seeds must be at least 1"
bad "$E
seeds: [1, 1]" "repeat a seed"
bad "$E
run_name: '{name}_{nope}'" "unknown field 'nope'"
bad "$E
run_name: '{name}'
seeds: 2" "gives 'ddpg_env1' twice"
bad "$E
grid: {agent.critic_loss: []}" "grid.agent.critic_loss must be a non-empty list"
bad "$E
grid: {agent.nope: [1]}" "agent.nope"
bad "$E
trials: 0" "trials must be a positive integer"
echo "sweep_spec: PASS"
