# huauv report reads every OUT/eval/*.h5 by its attributes (and train/*/train.h5), so it
# aggregates any sweep; it reruns when an eval or a training changed.
rule report:
    input:
        evals=[f"eval/{e}.h5" for e in EVALS],
        done=[f"train/{r}/done.json" for r in RUNS],
    output: REPORT
    log: "logs/report.log"
    threads: 1
    resources: mem_mb=1000, runtime=10
    shell: "{BIN:q} report {OUT:q} > {log:q} 2>&1"
