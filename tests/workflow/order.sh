#!/usr/bin/env bash
# CTest workflow_longest_first: on one core the workflow starts the trainings in the order of
# their spec's cost, longest first (workflow/scripts/longest_first.py), and a --prioritize
# target still goes before all of them. Four quick experiments, two seeds each. Their costs
# run against their names and their config sizes (the input size the greedy scheduler would
# break ties by). Without the hook Snakemake's ILP scheduler picks any order of these 8 jobs;
# a random order is non-increasing in cost with probability 2^4/8! = 0.04 %.
# A selection.yaml target, which this spec (no select) has no rule for, is refused by name.
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
W=$(realpath -m "${1:?usage: order.sh WORKDIR}")
BIN=${HUAUV_BIN:-$REPO/build/apps/huauv}
fail() { echo "longest_first: FAIL: $*"; exit 1; }
rm -rf "$W" && mkdir -p "$W"
cat > "$W/spec.yaml" <<'YAML'
seeds: 2
experiments:
  - {name: ddpg_env1, experiment: table2/quick/ddpg_env1.yaml, cost: 30}
  - {name: ddpg_env2, experiment: table2/quick/ddpg_env2.yaml, cost: 10}
  - {name: sac_env1, experiment: table2/quick/sac_env1.yaml, cost: 40.5}
  - {name: sac_env2, experiment: table2/quick/sac_env2.yaml, runtime: 20}
YAML
# Each experiment's cost as sweep.py expands the spec (sac_env2: its runtime, 20).
declare -A COST
while read -r e c; do COST[$e]=$c; done < <(/usr/bin/python3 - "$REPO/workflow/scripts" "$W/spec.yaml" "$BIN" <<'EOF'
import sys
sys.path.insert(0, sys.argv[1])
import sweep
for run, r in sweep.expand(sys.argv[2], sys.argv[3])["runs"].items():
    if run.endswith("_s0"):
        print(run[:-3], r["cost"])
EOF
)
[ "${COST[sac_env1]}:${COST[sac_env2]}" = "40.5:20" ] || fail "costs as expanded: ${!COST[*]} = ${COST[*]}"
targets=()
for e in "${!COST[@]}"; do for s in 0 1; do targets+=("train/${e}_s$s/done.json"); done; done

run() {  # run OUT [snakemake args]: the runs in the order their jobs started
  local out=$1; shift
  HUAUV_BIN=$BIN "$REPO/scripts/workflow.sh" "$W/spec.yaml" "$out" -- --cores 1 "${targets[@]}" "$@" \
    > "$out.log" 2>&1 || { tail -30 "$out.log"; fail "workflow $out"; }
  sed -n 's/^ *wildcards: run=\(.*\)_s[01]$/\1/p' "$out.log"
}

mapfile -t order < <(run "$W/a")
[ ${#order[@]} = 8 ] || fail "started ${#order[@]} trainings, expected 8: ${order[*]}"
prev=1e9
for e in "${order[@]}"; do
  awk -v a="${COST[$e]}" -v b="$prev" 'BEGIN { exit !(a <= b) }' \
    || fail "started in the order ${order[*]}, not longest first (costs ${COST[*]} for ${!COST[*]})"
  prev=${COST[$e]}
done
echo "longest_first: started ${order[*]}"

# --prioritize keeps the highest level: the cheapest run goes first, the rest by cost.
mapfile -t order < <(run "$W/b" --prioritize train/ddpg_env2_s1/done.json)
want="ddpg_env2 sac_env1 sac_env1 ddpg_env1 ddpg_env1 sac_env2 sac_env2 ddpg_env2"
[ "${order[*]}" = "$want" ] || fail "with --prioritize ddpg_env2_s1: ${order[*]}, expected $want"
grep -q 'wildcards: run=ddpg_env2_s1$' <(grep 'wildcards: run=' "$W/b.log" | head -1) \
  || fail "the prioritized run ddpg_env2_s1 did not start first"
# Bad costs exit 2, naming the key.
for c in 0 -5 '"long"' .nan true; do
  sed "s/cost: 10}/cost: $c}/" "$W/spec.yaml" > "$W/bad.yaml"
  set +e; msg=$(/usr/bin/python3 "$REPO/workflow/scripts/sweep.py" prepare "$W/bad.yaml" "$W/bad" --bin "$BIN" 2>&1); rc=$?; set -e
  [ $rc = 2 ] && grep -q "experiments\[1\]: cost must be a positive number" <<< "$msg" || fail "cost: $c gave rc $rc: $msg"
done
# This spec has no select: a selection.yaml target is refused by name before any job runs,
# not formatted into a failing select job.
set +e; msg=$(HUAUV_BIN=$BIN "$REPO/scripts/workflow.sh" "$W/spec.yaml" "$W/a" -- --cores 1 train/ddpg_env1_s0/selection.yaml 2>&1); rc=$?; set -e
[ $rc != 0 ] && grep -q "No rule to produce train/ddpg_env1_s0/selection.yaml" <<< "$msg" && ! grep -q "rule select" <<< "$msg" \
  || fail "selection.yaml without select in the spec gave rc $rc: $msg"
echo "longest_first: OK"
