#!/usr/bin/python3
"""scripts/analysis/map_breakdown.py on real env-2 maps, flown here (a few seconds each): Lee's
and two shipped env-2 DDPG navigators' (`huauv eval --grid`, the default map, seed 1000). Lee
against itself solves every straight pair and no detour; for each agent, the straight and detour
pairs it solves add up to its solved pairs, counted here from the file, and its failed trials'
causes add up to its failed trials; a file that is not Lee's, or another grid, exits 2.

  map_breakdown_check.py WORK_DIR HUAUV
"""
import csv
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "scripts", "analysis", "map_breakdown.py")
CAUSES = ["range", "floor", "ceiling", "contact", "time-out"]


def run(*args):
    return subprocess.run(["/usr/bin/python3", SCRIPT, *args], capture_output=True, text=True)


def grid(huauv, out, *source):
    r = subprocess.run([huauv, "eval", *source, "--seed", "1000", "--grid", "--out", out],
                       capture_output=True, text=True)
    assert r.returncode == 0, (source, r.stdout, r.stderr)
    return out


def main():
    work, huauv = sys.argv[1], sys.argv[2]
    shutil.rmtree(work, ignore_errors=True)  # maps flown by this binary, never an earlier run's
    os.makedirs(work)
    lee = grid(huauv, os.path.join(work, "lee_env2.h5"),
               os.path.join(ROOT, "configs", "experiments", "table2", "lee_env2_air_water.yaml"))
    agents = [grid(huauv, os.path.join(work, f"nav_ddpg_env2_s{s}.h5"), "--policy",
                   os.path.join(ROOT, "models", "navigator", f"nav_ddpg_env2_s{s}.policy")) for s in (0, 3)]
    lee_env1 = grid(huauv, os.path.join(work, "lee_env1.h5"),
                    os.path.join(ROOT, "configs", "experiments", "table2", "lee_env1_air_water.yaml"))
    out = os.path.join(work, "breakdown.csv")
    r = run(lee, lee, *agents, "--csv", out)
    assert r.returncode == 0, r.stderr
    rows = list(csv.DictReader(open(out)))
    assert len(rows) == 2 * 3, len(rows)
    for row in rows:
        with h5py.File(os.path.join(work, row["file"]), "r") as f:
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
    for bad in ([agents[0], lee], [lee, lee_env1], [lee, os.path.join(work, "missing.h5")]):
        r = run(*bad)
        assert r.returncode == 2 and "map_breakdown: " in r.stderr, (bad, r.returncode, r.stderr)
    print("map_breakdown_check: ok")


if __name__ == "__main__":
    main()
