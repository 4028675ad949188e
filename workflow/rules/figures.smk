# The paper's figure types (scripts/publish/plot_figures.py, figures: table2 in the spec), and
# scripts/publish/plot_seeds.py on every per-seed CSV of the report (header row,method,seed,value...).
# figures/figures.done lists what was drawn.
rule figures:
    input: REPORT, [f"train/{r}/done.json" for r in RUNS]
    output: "figures/figures.done"
    log: "logs/figures.log"
    threads: 1
    resources: mem_mb=2000, runtime=10
    shell:
        "{PY} {ROOT}/scripts/publish/plot_figures.py {OUT:q} > {log:q} 2>&1; "
        "for c in {OUT:q}/*.csv; do "
        "  if head -n 1 \"$c\" | grep -q '^row,method,seed,value'; then "
        "    {PY} {ROOT}/scripts/publish/plot_seeds.py \"$c\" --out figures/$(basename \"$c\" .csv) >> {log:q} 2>&1; fi; "
        "done; "
        "ls figures | grep -v '^figures.done$' > {output}.tmp && mv {output}.tmp {output}"
