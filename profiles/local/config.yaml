# Snakemake 7.21 profile for this machine: independent jobs side by side on 2 cores.
#   snakemake --profile profiles/local [targets]
cores: 2
default-resources:
  - mem_mb=1000
  - runtime=60
  - slurm_signal_lead_s=120
rerun-incomplete: true
keep-going: true
printshellcmds: true
