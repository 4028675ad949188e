# One training per run directory. The declared output is only the done marker, written
# atomically after huauv finished: Snakemake deletes the outputs of an incomplete job before it
# reruns it, and must never delete a checkpoint. A rerun after a kill, or a retry after SLURM's
# time-limit signal (huauv checkpoints and exits 130), resumes from train/<run>/checkpoint.bin.
# Each training's output goes to train/<run>/train.log, appended across resumes; Snakemake's
# timing of the job to benchmarks/train/<run>.tsv.
import longest_first  # noqa: E402  (workflow/scripts, on sys.path)
from snakemake.common import Mode  # noqa: E402

# The longest trainings start first: each train job's priority is its run's cost.
longest_first.install({run: r["cost"] for run, r in RUNS.items()})


def fill_option(w, threads):
    """--fill-cores N on a local run whose spec gives fill_cores (capped at --cores): the trainings
    running side by side share N cores evenly, so that the last one takes the cores the others
    leave free. Never under SLURM, where a job has only the CPUs it asked for: there the job's own
    Snakemake runs the rule locally, but in Mode.cluster."""
    local = workflow.run_local and workflow.mode != Mode.cluster
    n = min(RUNS[w.run]["fill_cores"], workflow._cores or 1) if local else 0
    return f" --fill-cores {n}" if n > threads else ""


rule train:
    input: cfg=lambda w: config_file(RUNS[w.run]["config"])
    output: "train/{run}/done.json"
    wildcard_constraints: run=one_of(RUNS)
    # Wall time, CPU time and peak memory of the job (of its last attempt, after a resume).
    benchmark: "benchmarks/train/{run}.tsv"
    params:
        seed=lambda w: RUNS[w.run]["seed"],
        keep=lambda w: f"--keep-checkpoints-every {RUNS[w.run]['keep']}" if RUNS[w.run]["keep"] else "",
        fill=fill_option,
    # The spec's threads (default 1), or --set-threads train=N; Snakemake caps it at --cores, and
    # SLURM's --cpus-per-task follows it. It wins over the config's compute.threads. No part of a
    # run's identity: results are the same for every thread count.
    threads: lambda w: RUNS[w.run]["threads"]
    resources:
        mem_mb=lambda w: RUNS[w.run]["mem_mb"],
        runtime=lambda w: RUNS[w.run]["runtime"],
    shell:
        "d=train/{wildcards.run}; resume=; if [ -e $d/checkpoint.bin ]; then resume=--resume; fi; "
        "echo \"== $(date -u +%FT%TZ) $(hostname -s) pid $$ ${{resume:-start}} threads {threads}{params.fill}\" >> $d/train.log; "
        "{BIN:q} train {input.cfg:q} --out $d --seed {params.seed} --threads {threads}{params.fill} $resume {params.keep} >> $d/train.log 2>&1 "
        "|| {{ rc=$?; echo \"train {wildcards.run}: huauv exited $rc; log $d/train.log:\" >&2; tail -n 5 $d/train.log >&2; exit $rc; }}; "
        "{PY} {SWEEP_PY:q} done $d"
