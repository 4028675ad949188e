#!/usr/bin/env bash
# Reproduces the paper's Table II and figures end to end, through the Snakemake workflow
# (scripts/workflow.sh, workflow/Snakefile, docs/cluster.md) with a sweep spec of configs/sweeps/:
#   training  DDPG and SAC on env 1 (1000 episodes) and env 2 (2500 episodes), per seed, two at
#             a time on this machine (profiles/local), or one SLURM job each with --slurm;
#   eval      the 12 Table II rows, 100 trials each (4 directions x DDPG, SAC, LEE);
#   report    OUT/table2.md, OUT/table2.csv, OUT/table2_seeds.csv, OUT/provenance.md;
#   figures   OUT/figures/*.png|pdf.
# Resumable: rerun the same command after an interruption. Finished steps are not run again and
# unfinished trainings resume from their checkpoints (after a SIGKILL of the whole run, add --unlock).
#
# Usage: scripts/reproduce_table2.sh [--out DIR] [--seeds K] [--quick] [--preset results|mse|code|paper] [--slurm] [--unlock]
#   --out     default out/<spec>: out/table2, out/table2_mse, ..., out/table2_quick with --quick
#   --preset  results (default): configs/sweeps/table2.yaml, the configs behind results/;
#             mse: table2_mse.yaml, as results with the SAC's MSE critic loss (results/sac_mse/);
#             code: table2_code.yaml; paper: table2_paper.yaml (the paper's 3x512 networks)
#   --quick   minutes-long smoke version (configs/sweeps/table2_quick.yaml: tiny networks, few
#             episodes, 10 trials); CTest runs it
#   --seeds K repeats the DRL rows over K training seeds (0..K-1)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
OUT=
SEEDS=1
QUICK=0
PRESET=results
MORE=()
while [ $# -gt 0 ]; do
  case "$1" in
    --out) OUT="$2"; shift 2 ;;
    --seeds) SEEDS="$2"; shift 2 ;;
    --quick) QUICK=1; shift ;;
    --preset) PRESET="$2"; shift 2 ;;
    --slurm|--unlock) MORE+=("$1"); shift ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "reproduce_table2: unknown argument $1" >&2; exit 2 ;;
  esac
done
case "$PRESET" in
  results) SPEC=table2 ;;
  mse|code|paper) SPEC=table2_$PRESET ;;
  *) echo "--preset must be results, mse, code or paper" >&2; exit 2 ;;
esac
[ "$QUICK" = 1 ] && SPEC=table2_quick
OUT="${OUT:-$ROOT/out/$SPEC}"
[[ "$SEEDS" =~ ^[1-9][0-9]*$ ]] || { echo "reproduce_table2: --seeds must be a positive count, not $SEEDS" >&2; exit 2; }
exec "$ROOT/scripts/workflow.sh" "$ROOT/configs/sweeps/$SPEC.yaml" "$OUT" --seeds "$SEEDS" "${MORE[@]}"
