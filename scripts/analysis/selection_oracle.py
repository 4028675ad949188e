#!/usr/bin/python3
"""How good is `huauv select`'s pick? Flies the success map (`huauv eval --grid`) of every
checkpoint a run's selection scored (RUN_DIR/selection.csv) and sets the pick beside the final
checkpoint and the best checkpoint on the map itself: the pick a perfect validation set would make.
The map is the test, so the best-on-map column is an upper bound for analysis only, never a way
to choose.

  OUT/<run>/epNNNNN.h5     huauv eval RUN/config.yaml --checkpoint RUN/<file> --seed S --grid [SPEC]
  OUT/selection_oracle.csv one row per run and checkpoint: episode, validation score, the
                           map's solved % per direction, their mean, picked (1 for the pick)
  OUT/selection_oracle.md  per run: the pick, the final and the best-on-map checkpoint with their
                           map scores, how many checkpoints reach GOAL % both ways, and the rank
                           correlation (Spearman) of the validation score with the map mean

Resumable: a complete grid file is reused.
Usage: selection_oracle.py OUT RUN_DIR [RUN_DIR ...] [--grid SPEC] [--seed 1000] [--goal 95] [--bin B]
"""
import argparse
import csv
import os
import sys

import numpy as np
from scipy.stats import spearmanr

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "publish"))
import agent_maps  # noqa: E402  (run_grid: the map exactly as the published maps fly it)
import plot_success_map as psm  # noqa: E402
import sweep_runs  # noqa: E402

DIRECTIONS = ["air_water", "water_air"]


def read_selection(run):
    path = os.path.join(run, "selection.csv")
    if not os.path.exists(path):
        sweep_runs.fail(f"selection_oracle: {path}: missing (run `huauv select {run}` first)")
    rows = list(csv.DictReader(open(path)))
    if not rows or not {"episode", "checkpoint", "score", "selected"} <= set(rows[0]):
        sweep_runs.fail(f"selection_oracle: {path}: not a huauv select table")
    return rows


def map_scores(grid_path):
    """{direction: solved fraction} of one grid file."""
    by_name = {s["name"]: s["mean"] for s in psm.summarize([psm.read_grid(grid_path)]).values()}
    return {d: by_name[d] for d in DIRECTIONS}


def run_rows(run, out, binary, seed, spec):
    name = os.path.basename(os.path.normpath(run))
    os.makedirs(os.path.join(out, name), exist_ok=True)
    rows = []
    for s in read_selection(run):
        ep = int(s["episode"])
        grid = os.path.join(out, name, f"ep{ep:05d}.h5")
        agent_maps.run_grid(binary, os.path.join(run, "config.yaml"), grid, seed, spec, None,
                            checkpoint=os.path.join(run, s["checkpoint"]))
        m = map_scores(grid)
        rows.append(dict(run=name, episode=ep, checkpoint=s["checkpoint"], validation=float(s["score"]),
                         map_air_water=100 * m["air_water"], map_water_air=100 * m["water_air"],
                         map_mean=50 * (m["air_water"] + m["water_air"]), picked=int(s["selected"])))
    return rows


def summary(rows, goal):
    """One line per run: (run, pick, final, best on the map, checkpoints at goal, Spearman rho)."""
    picked = [r for r in rows if r["picked"]]
    final = max(rows, key=lambda r: r["episode"])
    # the best on the map; a tie goes to the later checkpoint, as select's rule does
    best = max(rows, key=lambda r: (r["map_mean"], r["episode"]))
    at_goal = sum(1 for r in rows if r["map_air_water"] >= goal and r["map_water_air"] >= goal)
    rho = spearmanr([r["validation"] for r in rows], [r["map_mean"] for r in rows]).statistic \
        if len(rows) > 2 else float("nan")
    return dict(pick=picked[0] if picked else None, final=final, best=best, at_goal=at_goal, n=len(rows), rho=rho)


def cell(r):
    return f"{r['episode']}: {r['map_air_water']:.1f} / {r['map_water_air']:.1f}" if r else "none"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--grid", default=None, help="GRIDSPEC of huauv eval --grid (default: the default map)")
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--goal", type=float, default=95.0, help="map %% both ways that counts as reaching the goal")
    ap.add_argument("--bin", default=os.environ.get("HUAUV_BIN", os.path.join(agent_maps.ROOT, "build/apps/huauv")))
    a = ap.parse_args(argv)
    os.makedirs(a.out, exist_ok=True)
    rows = []
    for run in a.runs:
        rows += run_rows(run, a.out, a.bin, a.seed, a.grid)
    with open(os.path.join(a.out, "selection_oracle.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: f"{v:.1f}" if k.startswith("map_") else v for k, v in r.items()})
    lines = ["# The checkpoint choice against the best on the map", "",
             "Map solved % air → water / water → air of each run's checkpoint picked on validation pairs "
             "(`huauv select`), of its final checkpoint and of its best checkpoint on the map itself (an "
             "upper bound: the map is the test). ρ: Spearman rank correlation of the validation score with "
             "the map's mean over the run's checkpoints.", "",
             f"| run | picked | final | best on the map | checkpoints ≥ {a.goal:g} % both ways | ρ |",
             "|---|---|---|---|---|---|"]
    for name in dict.fromkeys(r["run"] for r in rows):
        s = summary([r for r in rows if r["run"] == name], a.goal)
        lines.append(f"| {name} | {cell(s['pick'])} | {cell(s['final'])} | {cell(s['best'])} | "
                     f"{s['at_goal']} of {s['n']} | {s['rho']:.2f} |")
    lines += ["", "Entries are `episode: air → water / water → air`. Command:", "", "```bash",
              "scripts/analysis/selection_oracle.py OUT " + " ".join(a.runs) +
              (f" --grid '{a.grid}'" if a.grid else "") + (f" --seed {a.seed}" if a.seed != 1000 else ""),
              "```", ""]
    open(os.path.join(a.out, "selection_oracle.md"), "w").write("\n".join(lines))
    print(f"selection_oracle: wrote {a.out}/selection_oracle.md and .csv ({len(rows)} checkpoints)")


if __name__ == "__main__":
    main()
