#!/usr/bin/env bash
# Runs a sweep spec through the Snakemake workflow (workflow/Snakefile; docs/cluster.md):
# trainings side by side on this machine's cores (profiles/local), or one SLURM job each
# (profiles/slurm). Rerun the same command after an interruption: finished steps are not run
# again, unfinished trainings resume from their checkpoints.
#
# Usage: scripts/workflow.sh SPEC OUT [--slurm | --profile DIR] [--seeds K|A-B] [--unlock] [-- SNAKEMAKE_ARGS...]
#   SPEC      a sweep spec, e.g. configs/sweeps/table2.yaml, configs/sweeps/critic_loss.yaml
#   OUT       the output directory (created); one OUT holds one sweep: a trained config that would
#             change under it is refused with exit 2
#   --slurm   submit through profiles/slurm (partition and account: docs/cluster.md)
#   --profile a Snakemake profile directory (default profiles/local: 2 cores)
#   --seeds   override the spec's seeds (a count K for 0..K-1, or a range A-B)
#   --unlock  first remove Snakemake's lock on OUT, left behind when a run was killed (SIGKILL)
#   -- ...    passed to snakemake, e.g. -- -n (dry run), -- --cores 4, -- train/sac_env1_s0/done.json
# HUAUV_BIN selects the huauv binary (default build/apps/huauv).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
PY=/usr/bin/python3
usage() { sed -n '2,19p' "$0"; exit "${1:-2}"; }
[ $# -ge 1 ] && { [ "$1" = -h ] || [ "$1" = --help ]; } && usage 0
[ $# -ge 2 ] || { echo "workflow: need SPEC and OUT" >&2; usage 2; }
SPEC=$(realpath -m "$1"); OUT=$(realpath -m "$2"); shift 2
PROFILE=$ROOT/profiles/local
SEEDS=() UNLOCK=0
while [ $# -gt 0 ]; do
  case "$1" in
    --slurm) PROFILE=$ROOT/profiles/slurm; shift ;;
    --profile) PROFILE=$(realpath -m "$2"); shift 2 ;;
    --seeds) SEEDS=(--seeds "$2"); shift 2 ;;
    --unlock) UNLOCK=1; shift ;;
    --) shift; break ;;
    -h|--help) usage 0 ;;
    *) echo "workflow: unknown argument $1" >&2; exit 2 ;;
  esac
done
BIN=$(realpath -m "${HUAUV_BIN:-$ROOT/build/apps/huauv}")
[ -x "$BIN" ] || { echo "workflow: $BIN not built (run scripts/build.sh)" >&2; exit 1; }
[ -f "$SPEC" ] || { echo "workflow: no sweep spec $SPEC" >&2; exit 2; }
[ -d "$PROFILE" ] || { echo "workflow: --profile $PROFILE is not a directory" >&2; exit 2; }
command -v snakemake >/dev/null || { echo "workflow: snakemake missing (scripts/install_deps.sh)" >&2; exit 1; }
# Expand and check the sweep first: a bad spec or a changed config stops here with exit 2,
# before Snakemake starts (the Snakefile does the same check, but Snakemake exits 1).
"$PY" "$ROOT/workflow/scripts/sweep.py" prepare "$SPEC" "$OUT" --bin "$BIN" "${SEEDS[@]}"
CFG=(sweep="$SPEC" out="$OUT" bin="$BIN")
[ ${#SEEDS[@]} -eq 0 ] || CFG+=(seeds="${SEEDS[1]}")
SM=(snakemake -s "$ROOT/workflow/Snakefile" --profile "$PROFILE")
cd "$OUT"
if [ "$UNLOCK" = 1 ]; then "${SM[@]}" --unlock --config "${CFG[@]}"; fi
# --config takes every word after it: the snakemake arguments (targets) come first.
exec "${SM[@]}" "$@" --config "${CFG[@]}"
