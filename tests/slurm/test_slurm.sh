#!/usr/bin/env bash
# profiles/slurm on a real one-node SLURM (scripts/cluster/slurm_local.sh): tests/slurm/Snakefile runs two
# independent jobs, a job longer than its 1-minute time limit, and a job that needs all three.
# The long job must get SLURM's SIGTERM before its limit (--signal=B:TERM@lead), checkpoint,
# fail, be resubmitted by restart-times, resume, and end with the result of an uninterrupted
# run. At the same time (the long job mostly sleeps) the --quick Table II workflow
# (scripts/reproduce_table2.sh --quick --slurm: 4 trainings, 12 evals, report, figures, each a
# SLURM job) runs on the same cluster, and its report must equal a local run's; the trainings'
# threads, mem_mb and runtime must have reached sbatch. Afterwards the cluster is shut down by
# PID and nothing of it may be left running, also when a check fails (trap).
# Usage: test_slurm.sh WORKDIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
W=$(realpath -m "${1:?usage: test_slurm.sh WORKDIR}")
STEPS=130 DT=0.5 LEAD=5
PY=/usr/bin/python3

if [ "$(id -u)" -ne 0 ]; then
  echo "test_slurm: SKIP: the private SLURM daemons run as root (run the suite as root)"; exit 77
fi
for c in munged slurmctld slurmd sbatch scontrol snakemake; do
  command -v "$c" >/dev/null || { echo "test_slurm: FAIL: $c missing; run scripts/install_deps.sh --slurm"; exit 1; }
done

rm -rf "$W" && mkdir -p "$W"
# The munge socket path must stay short (108 bytes for a Unix socket), so the cluster lives in /tmp.
CL=$(mktemp -d /tmp/huauv-slurm.XXXXXX)
fail() { echo "test_slurm: FAIL: $*"; exit 1; }
cleanup() {
  rc=$?
  # The quick workflows of a failed run first (Snakemake cancels its SLURM jobs on TERM).
  for p in ${p_local:-} ${p_slurm:-}; do kill -TERM "$p" 2>/dev/null && rc=1 || true; done
  for p in ${p_local:-} ${p_slurm:-}; do wait "$p" 2>/dev/null || true; done
  "$REPO/scripts/cluster/slurm_local.sh" down "$CL" || rc=1
  left=$(pgrep -f -- "$CL" || true)
  [ -z "$left" ] || { echo "test_slurm: FAIL: still running after down: $left"; rc=1; }
  left=$(pgrep -f -- "$W/" || true)
  [ -z "$left" ] || { echo "test_slurm: FAIL: job processes still running: $left"; kill -KILL $left 2>/dev/null; rc=1; }
  cp -r "$CL/log" "$W/cluster-log" 2>/dev/null || true
  rm -rf "$CL"
  [ $rc -eq 0 ] && echo "test_slurm: PASS"
  exit $rc
}
trap cleanup EXIT

# Reference: the long job's result without any interruption (no sleeping needed).
mkdir -p "$W/ref"
$PY "$REPO/tests/slurm/counter.py" $STEPS 0 "$W/ref/ckpt.json" "$W/ref/events" "$W/ref/long.txt"

t0=$SECONDS
"$REPO/scripts/cluster/slurm_local.sh" up "$CL"
export SLURM_CONF=$CL/slurm.conf
t_up=$((SECONDS - t0))

# Up to 5 restarts. SLURM sends the signal up to 60 s early (sbatch(1)); here it came 25-55 s
# into each attempt, of which the start-up of Snakemake inside the job takes several seconds.
mkdir -p "$W/run"
t1=$SECONDS
# The quick Table II, locally and through the cluster, alongside the long job.
HUAUV_BIN=${HUAUV_BIN:-$REPO/build/apps/huauv}
export HUAUV_BIN
"$REPO/scripts/reproduce_table2.sh" --quick --out "$W/quick_local" >"$W/quick_local.log" 2>&1 &
p_local=$!
"$REPO/scripts/reproduce_table2.sh" --quick --slurm --out "$W/quick_slurm" >"$W/quick_slurm.log" 2>&1 &
p_slurm=$!
cd "$W"
snakemake --profile "$REPO/profiles/slurm" -s "$REPO/tests/slurm/Snakefile" --directory "$W/run" \
  --restart-times 5 --config steps=$STEPS dt=$DT lead=$LEAD >"$W/snakemake.log" 2>&1 ||
  { tail -n 40 "$W/snakemake.log"; fail "snakemake through profiles/slurm failed (log: $W/snakemake.log)"; }
t_run=$((SECONDS - t1))
R=$W/run

# The two parts ran as SLURM jobs on this node, and the final job saw all three outputs.
for i in a b; do
  grep -Eq "^part $i on [0-9]+ $(hostname -s)\$" "$R/out/part_$i.txt" || fail "part_$i did not run under SLURM: $(cat "$R/out/part_$i.txt")"
done
[ "$(cat "$R/out/part_a.txt" "$R/out/part_b.txt" "$R/out/long.txt")" = "$(cat "$R/out/final.txt")" ] || fail "final.txt is not the concatenation of its inputs"

# The long job was interrupted, resumed where it stopped, and its result equals the reference.
cmp -s "$W/ref/long.txt" "$R/out/long.txt" || fail "interrupted result $(cat "$R/out/long.txt") differs from uninterrupted $(cat "$W/ref/long.txt")"
$PY - "$R/ckpt/long.events" $STEPS "$R/logs/slurm/long" <<'PYEOF' || fail "events of the long job are wrong (see $R/ckpt/long.events)"
import glob, sys
lines = open(sys.argv[1]).read().split("\n")[:-1]
steps = int(sys.argv[2])
terms = [int(l.split("step=")[1]) for l in lines if l.startswith("sigterm")]
assert len(terms) >= 1, "never interrupted"
assert all(0 < t < steps for t in terms) and terms == sorted(terms), terms
assert lines[-1] == f"finished step={steps}", lines[-1]
# Each start resumes at the last checkpoint written before it (0 before any). An attempt that
# ends without one (killed before its command saw the signal) is allowed, since the retry then
# repeats its steps from the same checkpoint, but it is shown with its log.
last, lost = 0, []
for i, l in enumerate(lines):
    if l.startswith("start"):
        step, job = int(l.split("step=")[1].split()[0]), l.split("job=")[1]
        assert step == last, (i, l, "expected resume at", last, lines)
        if i + 1 < len(lines) and lines[i + 1].startswith("start"):
            lost.append(job)
    elif l.startswith("sigterm"):
        last = int(l.split("step=")[1])
for job in lost:
    print(f"test_slurm: NOTE: attempt {job} ended without a checkpoint; its log:")
    for f in glob.glob(f"{sys.argv[3]}/*-{job}.log"):
        print("".join("  " + x for x in open(f).readlines()[-15:]))
print(f"test_slurm: long job interrupted {len(terms)}x at steps {terms}, resumed each time")
PYEOF

# Every interrupted attempt ended before its 1-minute limit (FAILED, not TIMEOUT), after the
# job script had passed SLURM's signal on; the resources reached sbatch.
for j in $(awk '/^sigterm/{print prev} {prev=$0}' "$R/ckpt/long.events" | sed 's/.*job=//'); do
  info=$(scontrol show job -o "$j")
  grep -q "JobState=FAILED" <<<"$info" || fail "attempt $j: $(grep -o 'JobState=[A-Z_]*' <<<"$info"), expected FAILED before the limit"
  grep -q "TimeLimit=00:01:00" <<<"$info" || fail "attempt $j: no 1-minute time limit"
  grep -q "SIGTERM from SLURM" "$R"/logs/slurm/long/long-"$j".log || fail "attempt $j: job script saw no SIGTERM (log logs/slurm/long/long-$j.log)"
done
jp=$(awk '{print $4}' "$R/out/part_a.txt")
info=$(scontrol show job -o "$jp")
for kv in "NumCPUs=1" "TimeLimit=00:01:00" "JobState=COMPLETED" "mem=200M"; do
  grep -q "$kv" <<<"$info" || fail "part job $jp lacks $kv: $info"
done
[ "$("$REPO/scripts/cluster/slurm_status.py" "$jp")" = success ] || fail "slurm_status.py $jp is not success"

# The quick Table II through SLURM: every training and eval ran as a job of this cluster, the
# trainings with the resources of configs/sweeps/table2_quick.yaml, and the report equals the
# local run's.
wait $p_local || { tail -n 30 "$W/quick_local.log"; fail "local quick workflow failed"; }
wait $p_slurm || { tail -n 40 "$W/quick_slurm.log"; fail "quick workflow through profiles/slurm failed (log: $W/quick_slurm.log)"; }
t_quick=$((SECONDS - t1))
Q=$W/quick_slurm
for rule_n in train:4 eval:12 report:1 figures:1; do
  n=$(ls "$Q"/logs/slurm/${rule_n%:*}/ 2>/dev/null | wc -l)
  [ "$n" -ge "${rule_n#*:}" ] || fail "$n SLURM job logs of rule ${rule_n%:*}, expected ${rule_n#*:}"
done
for log in "$Q"/logs/slurm/train/*.log; do
  j=${log##*-}; j=${j%.log}
  info=$(scontrol show job -o "$j")
  for kv in "NumCPUs=1" "TimeLimit=00:10:00" "JobState=COMPLETED" "mem=1000M"; do
    grep -q "$kv" <<<"$info" || fail "training job $j lacks $kv: $info"
  done
done
# The spec's fill_cores reaches the local trainings only: a SLURM job has just its own CPUs. The
# equal reports below are then also a run with --fill-cores against one without.
for r in "$Q"/train/*/; do
  grep -q "^== .* threads 1$" "$r/train.log" || fail "SLURM training $r: $(grep '^==' "$r/train.log")"
  grep -q "^== .* threads 1 --fill-cores 2$" "$W/quick_local/train/$(basename "$r")/train.log" || fail "local training $(basename "$r") without --fill-cores 2"
done
for f in table2.csv table2_seeds.csv; do
  cmp -s "$W/quick_local/$f" "$Q/$f" || { diff "$W/quick_local/$f" "$Q/$f" | head; fail "$f through SLURM differs from the local run's"; }
done
[ -s "$Q/figures/figures.done" ] || fail "no figures from the SLURM run"
echo "test_slurm: quick Table II through SLURM equals the local run ($(($(wc -l <"$Q/table2.csv") - 1)) rows); both done ${t_quick} s after the start"
echo "test_slurm: cluster up in ${t_up} s, workflow ${t_run} s"
