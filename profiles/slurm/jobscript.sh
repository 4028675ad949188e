#!/bin/bash
# properties = {properties}
# Job script for profiles/slurm (a Python format string: no braces in the shell code below).
# SLURM's --signal=B:TERM@lead goes to this batch shell only. Pass it on to the whole process
# group of the job (Snakemake and the rule's command, e.g. huauv train, which checkpoints and
# exits 130), and wait until every process of the group is gone, so that the checkpoint is
# written before the job step ends.
set -m
( {exec_job} ) &
pg=$!
trap 'echo "jobscript: SIGTERM from SLURM, passing it to process group $pg" >&2; kill -TERM -- -$pg 2>/dev/null' TERM
while true; do
  wait $pg
  rc=$?
  kill -0 $pg 2>/dev/null || break
done
while kill -0 -- -$pg 2>/dev/null; do sleep 0.2; done
exit $rc
