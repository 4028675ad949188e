#!/usr/bin/env python3
"""Snakemake --cluster-status command for SLURM: prints running, success or failed for one job id.

Needs no accounting database: it asks slurmctld (`scontrol show job`), which keeps finished jobs
for MinJobAge seconds (300 by default), and falls back to `sacct` only where accounting answers.
A job that neither knows is reported failed. A slurmctld that does not answer (busy, restarting)
gives "running", so Snakemake asks again at its next poll instead of failing the job.
Usage: slurm_status.py JOBID   (sbatch --parsable may print JOBID;CLUSTER; the cluster part is dropped)
"""
import re
import shutil
import subprocess
import sys
import time

RUNNING = {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED",
           "REQUEUE_FED", "REQUEUE_HOLD", "RESIZING", "SIGNALING", "STAGE_OUT", "PREEMPTED",
           "RESV_DEL_HOLD", "SPECIAL_EXIT"}
# Everything else that SLURM reports for a finished job (FAILED, TIMEOUT, CANCELLED, NODE_FAIL,
# OUT_OF_MEMORY, BOOT_FAIL, DEADLINE) is a failure; Snakemake's restart-times then resubmits.


# scontrol errors that a later poll may not see again.
TRANSIENT = ("Socket timed out", "Unable to contact slurm controller", "Connection refused",
             "Zero Bytes were transmitted", "Transport endpoint", "temporarily unavailable")


def classify(state):
    state = state.split()[0].rstrip("+") if state.strip() else ""
    if state == "COMPLETED":
        return "success"
    return "running" if state in RUNNING else "failed"


def scontrol_state(jobid):
    """JobState from slurmctld; None if it does not know the job; raises if slurmctld is unreachable."""
    r = subprocess.run(["scontrol", "show", "job", "-o", jobid], capture_output=True, text=True,
                       timeout=10)
    if r.returncode == 0:
        m = re.search(r"\bJobState=(\S+)", r.stdout)
        if m:
            return m.group(1)
    if "Invalid job id" in r.stderr:
        return None
    if any(t in r.stderr for t in TRANSIENT):
        raise RuntimeError(r.stderr.strip())
    # No slurm.conf, no munge, a typo in SLURM_CONF: no retry will help.
    raise SystemExit(f"slurm_status: scontrol show job {jobid} failed: {r.stderr.strip()}")


def sacct_state(jobid):
    if shutil.which("sacct") is None:
        return None
    r = subprocess.run(["sacct", "-X", "-n", "-P", "-j", jobid, "-o", "State"],
                       capture_output=True, text=True, timeout=10)
    lines = [ln for ln in r.stdout.splitlines() if ln.strip()]
    return lines[-1] if r.returncode == 0 and lines else None


def main():
    if len(sys.argv) != 2 or not sys.argv[1].split(";")[0].isdigit():
        print("usage: slurm_status.py JOBID", file=sys.stderr)
        return 2
    jobid = sys.argv[1].split(";")[0]
    for attempt in range(2):
        try:
            state = scontrol_state(jobid)
            break
        except (RuntimeError, subprocess.TimeoutExpired) as e:
            err = e
            time.sleep(2)
    else:
        print(f"slurm_status: scontrol does not answer for job {jobid} ({err}); "
              "reporting running", file=sys.stderr)
        print("running")
        return 0
    if state is None:
        state = sacct_state(jobid)
    print(classify(state) if state else "failed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
