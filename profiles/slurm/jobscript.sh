#!/bin/bash
# properties = {properties}
# Job script for profiles/slurm (a Python format string: no braces in the shell code below).
# SLURM's --signal=B:TERM@lead goes to this batch shell only. Pass it on to the whole process
# group of the job (Snakemake and the rule's command, e.g. huauv train, which checkpoints and
# exits 130), and wait until every process of the group is gone, so that the checkpoint is
# written before the job step ends. The signal can come while Snakemake is still starting the
# command, so it is passed on again every second until the group is gone: a command started
# after the first one still gets it (a repeated SIGTERM only sets huauv's stop flag again).
set -m
( {exec_job} ) &
pg=$!
term=0
n=0
trap 'term=1; echo "jobscript: SIGTERM from SLURM, passing it to process group $pg" >&2; kill -TERM -- -$pg 2>/dev/null' TERM
while kill -0 -- -$pg 2>/dev/null; do
  sleep 0.2
  n=$((n + 1))
  if [ $term = 1 ] && [ $((n % 5)) = 0 ]; then kill -TERM -- -$pg 2>/dev/null; fi
done
wait $pg
exit $?
