#!/usr/bin/env bash
# CTest workflow_kill_resume: a workflow with two short trainings (tiny networks, 200 episodes,
# a checkpoint every 2) is SIGKILLed as a whole process group (Snakemake and both trainings) at a
# random moment inside training, then rerun. The rerun must resume each interrupted training
# from its checkpoint (config.yaml records "# resumed at episode N", N > 0), and every HDF5
# dataset of the result (trainings and evals) must equal an uninterrupted run's bit for bit. The
# reference trains on 1 thread and the rerun resumes on 2 (--set-threads train=2).
# The moment: once the first checkpoint exists, a further delay drawn uniformly from
# [0, 70 %] of the reference's shorter training time; printed with its seed. A draw after which the
# rerun resumed no training mid-way is drawn again (up to 4 times), so the test cannot pass without a resume.
# Reproduce a draw: HUAUV_KILL_SEED=N. Usage: kill_resume.sh WORKDIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
W=$(realpath -m "${1:?usage: kill_resume.sh WORKDIR}")
PY=/usr/bin/python3
SEED=${HUAUV_KILL_SEED:-$((($(date +%s%N) / 1000) % 32768))}
RANDOM=$SEED
echo "kill_resume: seed $SEED (rerun with HUAUV_KILL_SEED=$SEED)"
rm -rf "$W" && mkdir -p "$W"
fail() { echo "kill_resume: FAIL: $*"; exit 1; }
PG=
cleanup() { [ -z "$PG" ] || kill -KILL -- -"$PG" 2>/dev/null || true; }
trap cleanup EXIT

cat > "$W/kill.yaml" <<'YAML'
# Two trainings of a few seconds each, checkpointed every 2 episodes.
seeds: [3]
tests: [air_water]
trials: 2
experiments:
  - {name: ddpg, experiment: table2/quick/ddpg_env1.yaml, set: {train.episodes: 200}, runtime: 5}
  - {name: sac, experiment: table2/quick/sac_env1.yaml, set: {train.episodes: 200}, runtime: 5}
YAML

flow() { "$REPO/scripts/workflow.sh" "$W/kill.yaml" "$@"; }
# Run names of this spec: {name}{overrides}_s{seed} -> ddpg_s3, sac_s3.
RUNS="ddpg_s3 sac_s3"
EPISODES=200

# Reference: uninterrupted. The training time: from the workflow's start to the last done marker.
t0=$(date +%s.%N)
flow "$W/ref" > "$W/ref.log" 2>&1 || { tail -n 30 "$W/ref.log"; fail "reference workflow failed"; }
t_train=$($PY -c 'import os, sys; t = max(os.path.getmtime(sys.argv[1] + "/train/" + r + "/done.json") for r in sys.argv[3:]); print("%.1f" % (t - float(sys.argv[2])))' "$W/ref" "$t0" $RUNS)

# Training time of the reference, per run: the log's first and last progress lines.
d_train=$($PY - "$W/ref" $RUNS <<'PYEOF'
import datetime, re, sys
ds = []
for r in sys.argv[2:]:
    ts = [datetime.datetime.fromisoformat(m) for m in
          re.findall(r"^\[([0-9-]+ [0-9:.]+)\] \[info\] episode", open(f"{sys.argv[1]}/train/{r}/train.log").read(), re.M)]
    ds.append((ts[-1] - ts[0]).total_seconds())
print(f"{min(ds):.2f}")
PYEOF
)
for r in $RUNS; do
  grep -q '^== .* start threads 1$' "$W/ref/train/$r/train.log" || fail "$r: the reference did not train on 1 thread"
done
echo "kill_resume: reference: shorter training ${d_train} s, workflow ${t_train} s"

interrupted=""
for attempt in 1 2 3 4; do
  K=$W/killed$attempt
  setsid "$REPO/scripts/workflow.sh" "$W/kill.yaml" "$K" > "$W/killed$attempt.log" 2>&1 &
  PG=$!
  # Wait for the first checkpoint of either training (training is under way).
  for i in $(seq 1200); do
    ls "$K"/train/*/checkpoint.bin >/dev/null 2>&1 && break
    kill -0 "$PG" 2>/dev/null || break
    sleep 0.05
  done
  delay=$($PY -c "import random; random.seed($SEED * 10 + $attempt); print(f'{random.uniform(0, 0.7 * $d_train):.2f}')")
  sleep "$delay"
  kill -KILL -- -"$PG" 2>/dev/null || true
  wait "$PG" 2>/dev/null || true
  PG=
  sleep 0.3
  left=$(pgrep -f -- "$K/" || true)
  [ -z "$left" ] || fail "processes of the killed run still alive: $left"
  echo "kill_resume: attempt $attempt: SIGKILL to the workflow's process group ${delay} s after the first checkpoint"
  # Rerun: Snakemake's lock from the killed run is removed (--unlock), unfinished work reruns,
  # its trainings on 2 threads (the reference ran on 1: results are the same for every count).
  flow "$K" --unlock -- --set-threads train=2 > "$W/resume$attempt.log" 2>&1 || { tail -n 30 "$W/resume$attempt.log"; fail "resumed workflow failed"; }
  # Interrupted: the rerun resumed the training from a checkpoint before its last episode.
  for r in $RUNS; do
    ep=$(sed -n 's/^# resumed at episode \([0-9]*\).*/\1/p' "$K/train/$r/config.yaml" | tail -n 1)
    if [ -n "$ep" ] && [ "$ep" -gt 0 ] && [ "$ep" -lt $EPISODES ]; then
      grep -q -- "--resume" "$K/train/$r/train.log" || fail "$r: train.log shows no --resume attempt"
      grep -q '^== .* --resume threads 2$' "$K/train/$r/train.log" || fail "$r: train.log shows no resume on 2 threads"
      $PY -c "import json,sys; d=json.load(open('$K/train/$r/done.json')); sys.exit(0 if d['resumed_at'] == [$ep] and d['episodes_completed'] == $EPISODES else 1)" \
        || fail "$r: done.json $(cat "$K/train/$r/done.json")"
      interrupted+=" $r"
      echo "kill_resume: $r resumed at episode $ep of $EPISODES"
    else
      echo "kill_resume: $r not interrupted during training (resumed at: ${ep:-never})"
    fi
  done
  [ -n "$interrupted" ] && break
  echo "kill_resume: attempt $attempt interrupted no training; drawing again"
done
[ -n "$interrupted" ] || fail "no draw interrupted a training"

# Bit for bit: every dataset of every HDF5 file of the uninterrupted and the resumed run.
REPO=$REPO $PY - "$W/ref" "$K" <<'PYEOF' || fail "results differ from the uninterrupted run"
import glob, os, sys
sys.path.insert(0, os.path.join(os.environ.get("REPO", ""), "tests", "golden"))
from regress import digest
ref, got = sys.argv[1:3]
files = sorted(os.path.relpath(p, ref) for p in glob.glob(f"{ref}/eval/*.h5") + glob.glob(f"{ref}/train/*/*.h5"))
assert len(files) == 6, files  # 2 train.h5, 2 train.snapshot.h5, 2 evals
n = 0
for f in files:
    a, b = digest(os.path.join(ref, f)), digest(os.path.join(got, f))
    assert a == b, (f, sorted(k for k in set(a) | set(b) if a.get(k) != b.get(k)))
    n += len(a)
print(f"kill_resume: {n} datasets in {len(files)} files bit-identical to the uninterrupted run")
PYEOF
echo "kill_resume: PASS"

