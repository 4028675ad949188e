"""Longest trainings first (docs/cluster.md "Order of the trainings").

With two cores and jobs of very different lengths, the order in which ready trainings start
sets the makespan: the longest one must start first, or a core sits idle at the end. Snakemake
7.21 has no per-job order. `priority:` takes one number per rule, `--prioritize` has one level,
and among jobs of equal priority its ILP scheduler (Debian's snakemake depends on python3-pulp
and coinor-cbc) picks any optimum, a different one from run to run.

So this gives each training job its run's expected cost (the sweep spec's `cost:`, default its
`runtime:`) as its priority, on top of the rule's. Both schedulers, ILP and greedy, start the
ready jobs of highest priority first. Jobs that `--prioritize` raised to the highest level keep
it. Evaluations keep priority 0, so they fill cores the trainings leave free.

The hook wraps DAG.update_priority, which Snakemake calls whenever the DAG changes. It is an
internal, so it is installed only on the Snakemake this was written for (7.x); elsewhere the
workflow runs unchanged, in Snakemake's own order, with a warning. The order never changes a
result, only when each job starts.
"""
import sys

_TESTED_MAJOR = "7."


def install(costs, rule_name="train"):
    """costs: {run wildcard value: cost}. Returns True when installed (idempotent)."""
    import snakemake
    import snakemake.dag as dag
    from snakemake.jobs import Job

    if not snakemake.__version__.startswith(_TESTED_MAJOR):
        print(f"workflow: Snakemake {snakemake.__version__}: trainings start in Snakemake's own order, "
              f"not longest first (workflow/scripts/longest_first.py knows {_TESTED_MAJOR}x)", file=sys.stderr)
        return False
    orig = getattr(dag.DAG.update_priority, "_huauv_orig", dag.DAG.update_priority)

    def update_priority(self):
        orig(self)
        for job in self.needrun_jobs():
            if job.rule.name == rule_name and self._priority.get(job) != Job.HIGHEST_PRIORITY:
                self._priority[job] = job.rule.priority + costs.get(job.wildcards.get("run"), 0)

    update_priority._huauv_orig = orig
    dag.DAG.update_priority = update_priority
    return True
