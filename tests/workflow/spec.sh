#!/usr/bin/env bash
# CTest workflow_sweep_spec: expansion of the sweep specs (workflow/scripts/sweep.py prepare) and
# its errors. critic_loss.yaml: 2 losses x seeds 0-9 = 20 runs named sac_env2-critic_loss=<loss>_s<seed>,
# each with its two evals, resolved with --set (agent.critic_loss in the written config); the
# Table II specs keep the names the report and figures read (table2_seeds: 32 runs); the mirror
# sweep flies four tests and trains table2/sac_env2.yaml plus the augmentation only; the
# trainings' threads and fill_cores come from resources or the experiment (default 1, 0); bad
# specs exit 2 naming file and key; every committed spec prepares.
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
# The 8-seed sweep: 4 trainings x seeds 0-7, Table II names, kept checkpoints every 100 episodes.
$S prepare "$REPO/configs/sweeps/table2_seeds.yaml" "$W/t8" --bin "$BIN" >/dev/null
[ "$(grep -c '^train,' "$W/t8/manifest.csv")" = 32 ] && grep -q '^train,ddpg_env1_s7,table2/ddpg_env1.yaml,,7,train/ddpg_env1_s7,configs/ddpg_env1.yaml,eval/env1_air_water_ddpg_s7.h5 eval/env1_water_air_ddpg_s7.h5$' "$W/t8/manifest.csv" \
  || { cat "$W/t8/manifest.csv"; fail "table2_seeds"; }
# The mirror sweep: augmented env-2 SAC, 4 seeds, each on both tests and their mirror images;
# the plain config for unaugmented seeds trains exactly table2/sac_env2.yaml (tests aside).
$S prepare "$REPO/configs/sweeps/mirror_sac_env2.yaml" "$W/mi" --bin "$BIN" >/dev/null
[ "$(grep -c '^train,' "$W/mi/manifest.csv")" = 4 ] && grep -q '^train,sac_mirror_env2_s3,.*eval/env2_water_air_mirror_sac_s3.h5$' "$W/mi/manifest.csv" \
  && grep -q 'mirror_augmentation: true' "$W/mi/configs/sac_mirror_env2.yaml" \
  && grep -q 'water_air_mirror: {start: \[3.6, 2.4, -1.0\], target: \[0.0, 0.0, 2.5\]}' "$W/mi/configs/sac_mirror_env2.yaml" \
  || { cat "$W/mi/manifest.csv"; fail "mirror_sac_env2"; }
for c in table2/sac_env2 mirror/sac_env2_plain mirror/sac_env2; do
  "$BIN" config show "$REPO/configs/experiments/$c.yaml" > "$W/$(basename "$(dirname "$c")")_$(basename "$c").yaml"
done
"$PY" - "$W/table2_sac_env2.yaml" "$W/mirror_sac_env2_plain.yaml" "$W/mirror_sac_env2.yaml" <<'EOF' || fail "mirror configs"
import sys, yaml
def train_part(p):
    d = yaml.safe_load(open(p)); d["scenario"].pop("tests"); return d
t2, plain, aug = (train_part(p) for p in sys.argv[1:])
assert plain == t2, "mirror/sac_env2_plain.yaml trains differently from table2/sac_env2.yaml"
aug["agent"]["mirror_augmentation"] = False
assert aug == t2, "mirror/sac_env2.yaml differs from table2/sac_env2.yaml in more than the augmentation"
EOF

# Threads of the trainings: resources.threads for all, an experiment's threads: for its own, else 1.
cat > "$W/threads.yaml" <<'YAML'
resources: {threads: 2, fill_cores: 4}
experiments:
  - {name: a, experiment: table2/quick/ddpg_env1.yaml}
  - {name: b, experiment: table2/quick/sac_env1.yaml, threads: 3, fill_cores: 0}
YAML
printf 'experiments: [{experiment: table2/quick/ddpg_env1.yaml}]\n' > "$W/threads1.yaml"
"$PY" - "$REPO/workflow/scripts" "$W" "$BIN" <<'EOF' || fail "threads of the trainings"
import sys
sys.path.insert(0, sys.argv[1])
import sweep
runs = sweep.expand(f"{sys.argv[2]}/threads.yaml", sys.argv[3])["runs"]
assert {r: (v["threads"], v["fill_cores"]) for r, v in runs.items()} == {"a_s0": (2, 4), "b_s0": (3, 0)}, runs
runs = sweep.expand(f"{sys.argv[2]}/threads1.yaml", sys.argv[3])["runs"]
assert [(v["threads"], v["fill_cores"]) for v in runs.values()] == [(1, 0)], runs
EOF

# The paper-preset ablation (paper_ddpg_ablation.yaml): 13 arms, each one factor away from its end,
# the paper preset (paper_*) or the results preset (results_*), and that factor is the other end's
# value (relabelling aside, which neither end has).
$S prepare "$REPO/configs/sweeps/paper_ddpg_ablation.yaml" "$W/pa" --bin "$BIN" >/dev/null
[ "$(grep -c '^train,' "$W/pa/manifest.csv")" = 13 ] || { cat "$W/pa/manifest.csv"; fail "paper_ddpg_ablation runs"; }
"$BIN" config show "$REPO/configs/experiments/table2/paper/ddpg_env1.yaml" | grep -v '^#' > "$W/pa/paper_end.yaml"
"$BIN" config show "$REPO/configs/experiments/table2/ddpg_env1.yaml" | grep -v '^#' > "$W/pa/results_end.yaml"
"$PY" - "$W/pa" <<'EOF' || fail "paper_ddpg_ablation arms"
import sys, yaml
W = sys.argv[1]
def leaves(d, p=""):
    out = {}
    for k, v in d.items():
        out.update(leaves(v, f"{p}{k}.") if isinstance(v, dict) else {f"{p}{k}": v})
    return out
ends = {e: leaves(yaml.safe_load(open(f"{W}/{e}_end.yaml"))) for e in ("paper", "results")}
factor = {"progress": {"task.progress_reward"}, "sparse": {"task.progress_reward"},
          "r05": {"task.train_arrival_radius"}, "r025": {"task.train_arrival_radius"},
          "tau005": {"agent.tau"}, "tau0001": {"agent.tau"},
          "lr3e4": {"agent.actor_lr", "agent.critic_lr"}, "lr1e3": {"agent.actor_lr", "agent.critic_lr"},
          "2x256": {"agent.actor_hidden", "agent.critic_hidden"},
          "3x512": {"agent.actor_hidden", "agent.critic_hidden"},
          "noise": {"agent.noise_decay", "agent.noise_sigma_min"}, "her": {"agent.her.strategy"}}
seen = set()
for row in open(f"{W}/manifest.csv").read().splitlines()[1:]:
    f = row.split(",")
    if f[0] != "train":
        continue
    end, arm = f[1].split("_")[:2]
    cfg = leaves(yaml.safe_load(open(f"{W}/{f[6]}")))
    other = ends["results" if end == "paper" else "paper"]
    diff = {k for k in cfg if cfg[k] != ends[end].get(k)} - {"seed"}
    assert diff == factor[arm], (f[1], diff)
    if arm != "her":
        assert all(cfg[k] == other[k] for k in diff), (f[1], {k: (cfg[k], other[k]) for k in diff})
    seen.add((end, arm))
assert len(seen) == 13, seen
EOF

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
bad 'experiments: [{experiment: table2/quick/ddpg_env1.yaml, threads: 0}]' "experiments[0]: threads must be a positive integer, not 0"
bad "$E
resources: {threads: 257}" "threads must be in [1, 256]"
for v in -1 257 1.5 true '"all"'; do
  bad "experiments: [{experiment: table2/quick/ddpg_env1.yaml, fill_cores: $v}]" "experiments[0]: fill_cores must be an integer in [0, 256]"
done
bad "$E
resources: {fill_cores: 300}" "experiments[0]: fill_cores must be an integer in [0, 256]"
bad "$E
select: {pairs: 5, nope: 1}" "select takes pairs (per direction), seed and edge_fraction"
for v in -0.1 1.5 true '"half"'; do
  bad "$E
select: {pairs: 5, edge_fraction: $v}" "select: edge_fraction must be a number in [0, 1]"
done
# Every committed spec prepares: each of its experiments resolves with this binary and its
# names expand (a spec users run, such as navigator_env2.yaml's TD3 arm, cannot rot unseen).
# The specs prepared and checked above are not prepared again.
for f in "$REPO"/configs/sweeps/*.yaml; do
  n=$(basename "$f" .yaml)
  case $n in critic_loss | table2 | table2_seeds | mirror_sac_env2 | paper_ddpg_ablation) continue ;; esac
  $S prepare "$f" "$W/all/$n" --bin "$BIN" >/dev/null || fail "$f does not prepare"
  [ "$(grep -c '^train,' "$W/all/$n/manifest.csv")" -gt 0 ] || fail "$f: no training in its manifest"
done
echo "sweep_spec: PASS"
