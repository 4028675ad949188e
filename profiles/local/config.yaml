# Snakemake 7.21 profile for this machine: independent jobs side by side on 2 cores.
#   snakemake --profile profiles/local [targets]
cores: 2
default-resources:
  - mem_mb=1000
  - runtime=60
  - slurm_signal_lead_s=120
rerun-incomplete: true
# A finished step is redone only when an input is newer than its output, not when the
# workflow's code changes (Snakemake 7's default, which would retrain every finished run after
# an upgrade of this repository). A run's identity is its resolved config, which
# workflow/scripts/sweep.py checks before Snakemake starts.
rerun-triggers: mtime
keep-going: true
printshellcmds: true
