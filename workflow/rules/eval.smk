# The Table II test protocol: each run's checkpoint on each named test, and each baseline (the
# LEE rows) on its own. huauv writes eval/<name>.h5.partial and renames it when complete, so a
# killed eval leaves no output that looks finished.
# With the spec's select, a run's tests fly the checkpoint chosen on validation pairs
# (rule select), else the final one.
def eval_input(w):
    e = EVALS[w.ev]
    d = {"cfg": config_file(e["config"])}
    if e["run"]:
        d["done"] = f"train/{e['run']}/done.json"
        if PLAN["select"]:
            d["selection"] = f"train/{e['run']}/selection.yaml"
    return d


def eval_args(w):
    e = EVALS[w.ev]
    a = f"--test {e['test']}" if e["test"] else ""
    if e["run"]:
        a += f" --checkpoint train/{e['run']}/{'selected' if PLAN['select'] else 'checkpoint'}.bin"
    return a


# huauv select (docs/navigator.md): every kept checkpoint and the final one on the spec's
# validation pairs; writes selection.csv, selected.bin and, last, selection.yaml (the output).
# Only for a spec with select: elsewhere no rule makes selection.yaml, which Snakemake says.
rule select:
    input: "train/{run}/done.json"
    output: "train/{run}/selection.yaml"
    wildcard_constraints: run=one_of(RUNS if PLAN["select"] else [])
    log: "logs/select/{run}.log"
    threads: 1
    resources: mem_mb=1000, runtime=60
    shell:
        "{BIN:q} select train/{wildcards.run} --pairs {PLAN[select][pairs]} --seed {PLAN[select][seed]}"
        + (f" --edge-fraction {PLAN['select']['edge_fraction']}" if PLAN["select"] and PLAN["select"]["edge_fraction"] else "")
        + " > {log:q} 2>&1"


rule eval:
    input: unpack(eval_input)
    output: "eval/{ev}.h5"
    wildcard_constraints: ev=one_of(EVALS)
    log: "logs/eval/{ev}.log"
    benchmark: "benchmarks/eval/{ev}.tsv"
    params: args=eval_args
    threads: 1
    resources: mem_mb=1000, runtime=60
    shell:
        "{BIN:q} eval {input.cfg:q} {params.args} --trials {PLAN[trials]} --seed {PLAN[eval_seed]} "
        "--out {output:q} > {log:q} 2>&1"


# Kept checkpoints (keep_checkpoints_every in the spec): outside eval/, so that huauv report's
# Table II rows hold the final checkpoints only.
rule eval_kept:
    input:
        cfg=lambda w: config_file(KEPT[w.kept]["config"]),
        done=lambda w: f"train/{KEPT[w.kept]['run']}/done.json",
    output: "eval_kept/{kept}.h5"
    wildcard_constraints: kept=one_of(KEPT)
    log: "logs/eval_kept/{kept}.log"
    benchmark: "benchmarks/eval_kept/{kept}.tsv"
    params:
        test=lambda w: KEPT[w.kept]["test"],
        ckpt=lambda w: f"train/{KEPT[w.kept]['run']}/checkpoints/ep{KEPT[w.kept]['episode']:05d}.bin",
    threads: 1
    resources: mem_mb=1000, runtime=60
    shell:
        "{BIN:q} eval {input.cfg:q} --test {params.test} --checkpoint {params.ckpt:q} --no-trajectories "
        "--trials {PLAN[trials]} --seed {PLAN[eval_seed]} --out {output:q} > {log:q} 2>&1"
