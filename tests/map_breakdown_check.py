#!/usr/bin/python3
"""scripts/analysis/map_breakdown.py on the committed env-2 maps (results/navigator/maps/grid/):
Lee against itself solves every straight pair and no detour; for each agent, the straight and
detour pairs it solves add up to its solved pairs, counted here from the file, and its failed
trials' causes add up to its failed trials; a file that is not Lee's, or another grid, exits 2.

  map_breakdown_check.py WORK_DIR
"""
import csv
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "scripts", "analysis", "map_breakdown.py")
GRID = os.path.join(ROOT, "results", "navigator", "maps", "grid")
CAUSES = ["range", "floor", "ceiling", "contact", "time-out"]


def run(*args):
    return subprocess.run(["/usr/bin/python3", SCRIPT, *args], capture_output=True, text=True)


def main():
    work = sys.argv[1]
    os.makedirs(work, exist_ok=True)
    lee = os.path.join(GRID, "lee_env2.h5")
    agents = [os.path.join(GRID, f"nav_ddpg_env2_s{s}.h5") for s in range(4)]
    out = os.path.join(work, "breakdown.csv")
    r = run(lee, lee, *agents, "--csv", out)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(open(out)))
    assert len(rows) == 2 * 5, len(rows)
    for row in rows:
        path = os.path.join(GRID, row["file"])
        with h5py.File(path, "r") as f:
            p, t = f["pairs"], f["trials"]
            d = {"air_water": 0, "water_air": 1}[row["direction"]]
            sel = p["direction"][:] == d
            solved = int(p["solved"][:][sel].sum())
            failed = int(((t["success"][:] == 0) & np.isin(t["pair"][:], np.flatnonzero(sel))).sum())
        n = {k: int(v) for k, v in row.items() if k not in ("file", "direction")}
        assert n["straight_solved"] + n["detour_solved"] == solved, (row, solved)
        assert n["straight_pairs"] + n["detour_pairs"] == int(sel.sum()), row
        assert n["failed_trials"] == failed, (row, failed)
        assert sum(n[c] for c in CAUSES) == failed, row
        if row["file"] == "lee_env2.h5":
            assert n["straight_solved"] == n["straight_pairs"] > 0 and n["detour_solved"] == 0, row
    other = os.path.join(GRID, "nav_ddpg_env1_s0.h5")
    for bad in ([agents[0], lee], [lee, other], [lee, os.path.join(work, "missing.h5")]):
        r = run(*bad)
        assert r.returncode == 2 and "map_breakdown: " in r.stderr, (bad, r.returncode, r.stderr)
    print("map_breakdown_check: ok")


if __name__ == "__main__":
    main()
