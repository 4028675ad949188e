# Lookup tables from the expanded sweep (workflow/scripts/sweep.py) and the default targets.
import re

RUNS = PLAN["runs"]
EVALS = PLAN["evals"]
KEPT = PLAN["kept"]


def one_of(names):
    """A wildcard constraint matching exactly the given names (never anything when empty)."""
    return "|".join(re.escape(n) for n in sorted(names, key=len, reverse=True)) or "(?!)"


def config_file(cid):
    return f"configs/{cid}.yaml"


REPORT = ["table2.md", "table2.csv", "table2_seeds.csv", "provenance.md"]
FIGURES = ["figures/figures.done"] if PLAN["figures"] == "table2" else []
ALL_TARGETS = REPORT + FIGURES + [f"eval_kept/{k}.h5" for k in KEPT]
if PLAN["select"]:
    ALL_TARGETS += [f"train/{r}/selection.yaml" for r in RUNS]
