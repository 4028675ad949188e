# Snakemake 7.21 profile for SLURM, generic cluster mode (docs/cluster.md says why not --slurm).
#   snakemake --profile profiles/slurm [targets]
# Each job is one sbatch submission with its own resources:
#   threads -> --cpus-per-task, resources.mem_mb -> --mem (MB), resources.runtime -> --time (min),
#   resources.slurm_signal_lead_s -> --signal=B:TERM@lead: SLURM sends SIGTERM that many seconds
#   before the time limit (to within slurmctld's 30 s timer), huauv checkpoints and exits 130, and
#   restart-times resubmits the job, which resumes from the checkpoint.
# Partition, account and QOS come from the environment (SBATCH_PARTITION, SBATCH_ACCOUNT,
# SBATCH_QOS), or add --partition=... etc. to the sbatch line below.
cluster: >-
  name=$(echo '{rule} {wildcards}' | tr -s ' /' '_-' | sed 's/_$//') &&
  mkdir -p logs/slurm/{rule} &&
  sbatch --parsable
  --job-name=$name
  --output=logs/slurm/{rule}/$name-%j.log
  --cpus-per-task={threads}
  --mem={resources.mem_mb}
  --time={resources.runtime}
  --signal=B:TERM@{resources.slurm_signal_lead_s}
# Names relative to this profile directory (a symlink to scripts/cluster/slurm_status.py). Snakemake
# takes a path relative to the current directory instead when one exists there, so the names
# are ones that do not appear elsewhere in the repository.
cluster-status: slurm_status.py
cluster-cancel: scancel
jobscript: jobscript.sh
default-resources:
  - mem_mb=1000
  - runtime=60
  - slurm_signal_lead_s=120
# A job that fails (also: interrupted at its time limit) is resubmitted up to 3 times.
restart-times: 3
rerun-incomplete: true
# A finished step is redone only when an input is newer than its output, not when the
# workflow's code changes (Snakemake 7's default, which would retrain every finished run after
# an upgrade of this repository). A run's identity is its resolved config, which
# workflow/scripts/sweep.py checks before Snakemake starts.
rerun-triggers: mtime
# Shared file systems show a job's outputs to the submit host with a delay.
latency-wait: 60
# At most this many jobs queued or running at once, and a gentle pace on slurmctld.
jobs: 100
max-jobs-per-second: 5
max-status-checks-per-second: 2
local-cores: 1
keep-going: true
printshellcmds: true
