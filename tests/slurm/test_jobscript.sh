#!/usr/bin/env bash
# profiles/slurm/jobscript.sh without SLURM: the batch shell gets SLURM's SIGTERM while the job
# (Snakemake, in real use) has not started its command yet. The command, started a second later,
# must still get the signal, checkpoint and exit 130 (tests/slurm/counter.py, which otherwise runs
# 20 s), and the job script must wait for it and fail. Before the job script passed the signal
# on again, such a command ran on until SLURM's time limit killed it without a checkpoint.
# Usage: test_jobscript.sh WORKDIR
set -euo pipefail
REPO=$(cd "$(dirname "$0")/../.." && pwd)
W=$(realpath -m "${1:?usage: test_jobscript.sh WORKDIR}")
rm -rf "$W" && mkdir -p "$W"
fail() { echo "test_jobscript: FAIL: $*"; exit 1; }
# Like Snakemake, the job's own shell survives the signal (a handler, not the default).
job="trap true TERM; touch $W/ready; sleep 1; /usr/bin/python3 $REPO/tests/slurm/counter.py 200 0.1 $W/ckpt.json $W/events $W/out.txt"
# The profile's job script is a Python format string ({exec_job}, {properties}).
/usr/bin/python3 - "$REPO/profiles/slurm/jobscript.sh" "$W/job.sh" "$job" <<'PYEOF'
import sys
src, dst, job = sys.argv[1:4]
open(dst, "w").write(open(src).read().format(exec_job=job, properties="{}"))
PYEOF
chmod +x "$W/job.sh"
t0=$SECONDS
"$W/job.sh" 2>"$W/job.err" &
js=$!
for _ in $(seq 100); do [ -e "$W/ready" ] && break; sleep 0.1; done
[ -e "$W/ready" ] || { kill -KILL $js; fail "the job never started"; }
kill -TERM $js
rc=0; wait $js || rc=$?
dt=$((SECONDS - t0))
[ $rc -ne 0 ] || fail "job script exited 0 after SIGTERM"
grep -q "SIGTERM from SLURM" "$W/job.err" || fail "job script did not log the signal: $(cat "$W/job.err")"
[ -e "$W/events" ] || fail "the command never started"
ev=$(cat "$W/events")
[ "$(sed -n 1p <<<"$ev")" = "start step=0 job=-" ] || fail "events: $ev"
grep -Eq "^sigterm checkpoint step=[0-9]+$" <<<"$ev" || fail "the late command got no SIGTERM (events: $ev)"
[ ! -e "$W/out.txt" ] || fail "the command ran to the end"
[ -e "$W/ckpt.json" ] || fail "no checkpoint"
[ $dt -lt 15 ] || fail "took $dt s"
echo "test_jobscript: PASS (late command checkpointed: $(tail -1 <<<"$ev"), job script exit $rc, $dt s)"
