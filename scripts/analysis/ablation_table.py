#!/usr/bin/python3
"""The one-factor ablation table of results/paper_preset/ablation.md: for every run of a sweep
directory (configs/sweeps/paper_ddpg_ablation.yaml, or run directories given one by one), the
training arrivals and collisions per 100 episodes, the first 100-episode block with 10 or more
arrivals, and the Table II success of its evaluation files (OUT/eval/env1_{test}_{name}.h5).

  ablation_table.py OUT.csv RUN_DIR... [--eval-dir DIR]

Writes OUT.csv (one row a run) and prints it as a Markdown table. A run still training is
reported with the episodes it has; its row says so.
"""
import argparse
import csv
import os
import sys

import h5py
import numpy as np

BLOCK = 100


def fail(msg):
    print(f"ablation_table: {msg}", file=sys.stderr)
    sys.exit(2)


def training(run_dir):
    path = os.path.join(run_dir, "train.h5")
    if not os.path.exists(os.path.join(run_dir, "done.json")):  # still training: its readable copy
        path = os.path.join(run_dir, "train.snapshot.h5")
    if not os.path.exists(path):
        if os.path.exists(os.path.join(run_dir, "config.yaml")):  # just started: nothing written yet
            return 0, [], None, float("nan")
        fail(f"{run_dir}: no {os.path.basename(path)}")
    with h5py.File(path, "r") as f:
        arr = np.asarray(f["/episodes/arrivals"][()], float)
        col = np.asarray(f["/episodes/collision"][()], float)
        wall = float(f["/episodes/wall_time"][-1]) if len(f["/episodes/wall_time"]) else float("nan")
    n = len(arr)
    blocks = [(int(arr[i:i + BLOCK].sum()), int(col[i:i + BLOCK].sum())) for i in range(0, n, BLOCK)]
    first = next((i * BLOCK + 1 for i, (a, _) in enumerate(blocks) if a >= 10), None)
    return n, blocks, first, wall


def success(eval_dir, name, test):
    path = os.path.join(eval_dir, f"env1_{test}_{name}.h5")
    if not os.path.exists(path):
        return None
    with h5py.File(path, "r") as f:
        if not int(f.attrs["complete"]):
            return None
        return float(np.mean(f["/eval/success"][()]) * 100.0)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("runs", nargs="+")
    ap.add_argument("--eval-dir", help="where the evaluation files are (default: RUN_DIR/../../eval)")
    a = ap.parse_args(argv)
    rows = []
    for run in a.runs:
        run = os.path.normpath(run)
        name = os.path.basename(run)
        n, blocks, first, wall = training(run)
        ev = a.eval_dir or os.path.join(os.path.dirname(os.path.dirname(run)), "eval")
        aw, wa = success(ev, name, "air_water"), success(ev, name, "water_air")
        rows.append({"run": name, "episodes": n, "finished": int(os.path.exists(os.path.join(run, "done.json"))),
                     "arrivals_per_100": " ".join(str(b[0]) for b in blocks),
                     "collisions_per_100": " ".join(str(b[1]) for b in blocks),
                     "first_block_10_arrivals": first if first else "",
                     "air_water_pct": "" if aw is None else f"{aw:.0f}",
                     "water_air_pct": "" if wa is None else f"{wa:.0f}",
                     "wall_s": f"{wall:.0f}"})
    with open(a.out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        w.writerows(rows)
    print("| run | episodes | arrivals per 100 episodes | collisions per 100 | air → water % | water → air % | wall s |")
    print("|---|---|---|---|---|---|---|")
    for r in rows:
        ep = f"{r['episodes']}" + ("" if r["finished"] else " (training)")
        print(f"| {r['run']} | {ep} | {r['arrivals_per_100']} | {r['collisions_per_100']} | "
              f"{r['air_water_pct'] or '-'} | {r['water_air_pct'] or '-'} | {r['wall_s']} |")


if __name__ == "__main__":
    main()
