#!/usr/bin/env bash
# CTest workflow_adopt: run directories trained outside the workflow are adopted into a sweep's
# OUT only when their resolved config and seed match a run and their training finished; the
# workflow then trains only the rest, and the adopted run's evaluation equals one of a run the
# workflow trained itself. A later change of the workflow's code redoes nothing.
# Usage: adopt.sh WORKDIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
W=$(realpath -m "${1:?usage: adopt.sh WORKDIR}")
BIN=${HUAUV_BIN:-$REPO/build/apps/huauv}
PY=/usr/bin/python3
fail() { echo "adopt: FAIL: $*"; exit 1; }
rm -rf "$W" && mkdir -p "$W/src"
cat > "$W/sweep.yaml" <<'YAML'
seeds: [0, 1]
tests: [air_water]
trials: 2
experiments:
  - {name: ddpg, experiment: table2/quick/ddpg_env1.yaml}
grid:
  train.episodes: [6]
YAML
Q=$REPO/configs/experiments/table2/quick/ddpg_env1.yaml
# Finished and matching seed 1; finished but seed 7 (no run of the sweep); seed 0 with 4
# episodes where the sweep asks for 6 (train.episodes is part of the config).
"$BIN" train "$Q" --set train.episodes=6 --seed 1 --out "$W/src/s1" >/dev/null
"$BIN" train "$Q" --set train.episodes=6 --seed 7 --out "$W/src/s7" >/dev/null
"$BIN" train "$Q" --set train.episodes=4 --seed 0 --out "$W/src/s0_short" >/dev/null
# Seed 0 as an older binary stored its config.yaml: the sentinels tau -1 and critic_loss auto,
# lee.reference_speed at its old default 0, no named tests. The same training: adopted.
"$BIN" train "$Q" --set train.episodes=6 --seed 0 --out "$W/old/s0" >/dev/null
$PY - "$W/old/s0/config.yaml" <<'PYEOF'
import sys, yaml
p = sys.argv[1]
d = yaml.safe_load(open(p))
d["agent"]["tau"], d["agent"]["critic_loss"], d["lee"]["reference_speed"] = -1.0, "auto", 0.0
d["scenario"].pop("tests"), d["scenario"].pop("test")
open(p, "w").write(yaml.safe_dump(d, sort_keys=False))
PYEOF
before=$(cd "$W/src" && find . -type f -exec md5sum {} + | sort)
"$REPO/workflow/scripts/adopt_runs.py" --sweep "$W/sweep.yaml" --into "$W/out" --link \
  "$W/src/s1" "$W/src/s7" "$W/src/s0_short" > "$W/adopt.txt" 2>&1 || { cat "$W/adopt.txt"; fail "adopt_runs.py failed"; }
cat "$W/adopt.txt"
grep -q "adopt: ddpg-episodes=6_s1 <- $W/src/s1" "$W/adopt.txt" || fail "s1 not adopted"
grep -q "s7: its config and seed 7 match no run" "$W/adopt.txt" || fail "s7 not refused"
grep -q "s0_short: its config and seed 0 match no run" "$W/adopt.txt" || fail "s0_short (4 episodes) not refused"
grep -q "^adopt: 1 run(s) adopted" "$W/adopt.txt" || fail "adopted count"
"$REPO/workflow/scripts/adopt_runs.py" --sweep "$W/sweep.yaml" --into "$W/old_out" "$W/old/s0" > "$W/adopt_old.txt" 2>&1 || { cat "$W/adopt_old.txt"; fail "adopt_runs.py failed on old/s0"; }
grep -q "adopt: ddpg-episodes=6_s0 <- $W/old/s0" "$W/adopt_old.txt" || { cat "$W/adopt_old.txt"; fail "old/s0 (an older binary's config.yaml) not adopted"; }
[ -L "$W/out/train/ddpg-episodes=6_s1/checkpoint.bin" ] || fail "--link did not symlink the checkpoint"
[ ! -e "$W/out/train/ddpg-episodes=6_s0" ] || fail "a run directory for seed 0 was made"
# A second adoption keeps the run.
# (Output to a file, not a pipe into grep -q: grep stops reading at its match, and the script's
# next line would then fail on the closed pipe.)
"$REPO/workflow/scripts/adopt_runs.py" --sweep "$W/sweep.yaml" --into "$W/out" "$W/src/s1" > "$W/readopt.txt" 2>&1
grep -q "already finished" "$W/readopt.txt" || { cat "$W/readopt.txt"; fail "re-adoption not kept"; }
# The workflow trains seed 0 only, and evaluates both.
"$REPO/scripts/workflow.sh" "$W/sweep.yaml" "$W/out" > "$W/flow.txt" 2>&1 || { tail -n 30 "$W/flow.txt"; fail "workflow failed"; }
n=$(grep -c "^rule train:" "$W/flow.txt" || true)
[ "$n" = 1 ] && grep -A6 "^rule train:" "$W/flow.txt" | grep -q "wildcards: run=ddpg-episodes=6_s0" || fail "the workflow ran $n trainings, expected seed 0 only"
[ "$(cd "$W/src" && find . -type f -exec md5sum {} + | sort)" = "$before" ] || fail "adoption changed a source file"
# The adopted run's eval equals an eval of the same checkpoint run by hand.
"$BIN" eval "$W/out/configs/ddpg-episodes=6.yaml" --test air_water --checkpoint "$W/src/s1/checkpoint.bin" \
  --trials 2 --seed 1000 --out "$W/direct.h5" >/dev/null
REPO=$REPO $PY - "$W/direct.h5" "$W/out/eval/ddpg-episodes=6_s1_air_water.h5" <<'PYEOF' || fail "adopted eval differs"
import os, sys
sys.path.insert(0, os.path.join(os.environ["REPO"], "tests", "golden"))
from regress import digest
a, b = digest(sys.argv[1]), digest(sys.argv[2])
assert a == b and len(a) > 3, sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
PYEOF
grep -q '^train,ddpg-episodes=6_s1,table2/quick/ddpg_env1.yaml,train.episodes=6,1,train/ddpg-episodes=6_s1,' "$W/out/manifest.csv" || { cat "$W/out/manifest.csv"; fail "manifest"; }

# A finished sweep after an upgrade of the workflow's code (a rule's shell command changed, as when
# --threads was added): nothing is redone. Snakemake 7 records each job's code in its metadata and,
# by default, reruns a job whose code changed; the profiles ask for mtime only.
$PY - "$W/out/.snakemake/metadata" <<'PYEOF'
import json, os, sys
n = 0
for f in os.listdir(sys.argv[1]):
    p = os.path.join(sys.argv[1], f)
    d = json.load(open(p))
    d["code"], d["shellcmd"] = "older-workflow-code", "older shell command"
    json.dump(d, open(p, "w")); n += 1
assert n >= 3, n
PYEOF
"$REPO/scripts/workflow.sh" "$W/sweep.yaml" "$W/out" -- -n > "$W/upgrade.txt" 2>&1 || { tail -n 30 "$W/upgrade.txt"; fail "dry run after a code change failed"; }
grep -q "^Nothing to be done" "$W/upgrade.txt" || { grep -B2 -A12 "^Reasons" "$W/upgrade.txt"; fail "a change of the workflow's code would redo finished steps"; }

# The same through the spec's reuse: key (globs relative to the spec file).
{ cat "$W/sweep.yaml"; echo "reuse: [src/s*]"; } > "$W/reuse.yaml"
$PY "$REPO/workflow/scripts/sweep.py" prepare "$W/reuse.yaml" "$W/rout" --bin "$BIN" > "$W/reuse.txt" 2>&1 || { cat "$W/reuse.txt"; fail "prepare with reuse"; }
grep -q "\"adopted_from\": \"$W/src/s1\"" "$W/rout/train/ddpg-episodes=6_s1/done.json" && [ "$(ls "$W/rout/train")" = "ddpg-episodes=6_s1" ] \
  || { cat "$W/reuse.txt"; fail "reuse: did not adopt exactly src/s1"; }

# Kept checkpoints: a sweep that keeps one every 3 episodes evaluates each (eval_kept), equal to
# a direct eval of that checkpoint; a source without them is not adopted.
cat > "$W/keep.yaml" <<'YAML'
seeds: [1]
tests: [water_air]
trials: 2
keep_checkpoints_every: 3
experiments:
  - {name: ddpg, experiment: table2/quick/ddpg_env1.yaml, set: {train.episodes: 6}}
YAML
"$REPO/workflow/scripts/adopt_runs.py" --sweep "$W/keep.yaml" --into "$W/keep" "$W/src/s1" > "$W/keep.txt" 2>&1
grep -q "lacks the checkpoints kept every 3 episodes" "$W/keep.txt" \
  || fail "a source without kept checkpoints was adopted"
"$REPO/scripts/workflow.sh" "$W/keep.yaml" "$W/keep" > "$W/keep.txt" 2>&1 || { tail -n 30 "$W/keep.txt"; fail "keep workflow failed"; }
for ep in 00003 00006; do
  "$BIN" eval "$W/keep/configs/ddpg.yaml" --test water_air --checkpoint "$W/keep/train/ddpg_s1/checkpoints/ep$ep.bin" \
    --no-trajectories --trials 2 --seed 1000 --out "$W/kept_direct_$ep.h5" >/dev/null
  REPO=$REPO $PY - "$W/kept_direct_$ep.h5" "$W/keep/eval_kept/ddpg_s1/ep${ep}_water_air.h5" <<'PYEOF' || fail "eval_kept ep$ep differs"
import os, sys
sys.path.insert(0, os.path.join(os.environ["REPO"], "tests", "golden"))
from regress import digest
a, b = digest(sys.argv[1]), digest(sys.argv[2])
assert a == b and len(a) > 3, sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k))
PYEOF
done
[ "$(ls "$W/keep/eval_kept/ddpg_s1")" = "$(printf 'ep00003_water_air.h5\nep00006_water_air.h5')" ] || fail "eval_kept files: $(ls "$W/keep/eval_kept/ddpg_s1")"
echo "adopt: PASS"
