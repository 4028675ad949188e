#!/usr/bin/python3
"""Which of a success map's pairs an agent misses: those the straight line solves, or the
detours. Lee flies the straight line, so the pairs Lee's grid file solves are the straight ones
and the rest need a way round (a riser in the path, or a wall). Per agent grid file and
direction: pairs solved among Lee's solved pairs and among the others, and how the failed
trials ended (a range under the collision range, the floor, the ceiling, physical contact, a time-out).

Usage: map_breakdown.py LEE_GRID GRID [GRID ...] [--csv OUT.csv]
Every GRID must be flown on the same pairs as LEE_GRID (the same `eval --grid` spec); exit 2
naming the file otherwise.
"""
import argparse
import csv
import os
import sys

import h5py
import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "publish"))
import plot_success_map as psm  # noqa: E402

# A failed trial's collision_cause (docs/hdf5_schema.md); 0, no collision: it timed out.
CAUSES = {1: "range", 2: "floor", 3: "ceiling", 4: "contact", 0: "time-out"}
FIELDS = ["file", "direction", "straight_solved", "straight_pairs", "detour_solved", "detour_pairs",
          "failed_trials", *CAUSES.values()]


def failed_trials(path):
    """The pair index and collision cause of each failed trial (0: not a collision, a time-out)."""
    try:
        with h5py.File(path, "r") as f:
            t = f["trials"]
            ok = t["success"][:] == 1
            return t["pair"][:][~ok], t["collision_cause"][:][~ok]
    except (OSError, KeyError) as e:
        raise psm.InputError(f"{path}: cannot read its trials ({e})") from None


def rows(lee, grid):
    psm.check_same_grid([lee, grid])
    pair, cause = failed_trials(grid["path"])
    out = []
    for d, name in psm.DIRECTIONS.items():
        sel = lee["direction"] == d
        if not sel.any():
            continue
        straight = sel & (lee["solved"] == 1)
        detour = sel & (lee["solved"] == 0)
        here = np.isin(pair, np.flatnonzero(sel))
        r = dict(file=os.path.basename(grid["path"]), direction=name,
                 straight_solved=int(grid["solved"][straight].sum()), straight_pairs=int(straight.sum()),
                 detour_solved=int(grid["solved"][detour].sum()), detour_pairs=int(detour.sum()),
                 failed_trials=int(here.sum()))
        for c, label in CAUSES.items():
            r[label] = int((cause[here] == c).sum())
        out.append(r)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("lee")
    ap.add_argument("grids", nargs="+")
    ap.add_argument("--csv")
    a = ap.parse_args()
    try:
        lee = psm.read_grid(a.lee)
        if lee["method"] != "lee":
            raise psm.InputError(f"{a.lee}: method {lee['method']}, not lee")
        table = [r for g in a.grids for r in rows(lee, psm.read_grid(g))]
    except psm.InputError as e:
        sys.exit(print(f"map_breakdown: {e}", file=sys.stderr) or 2)
    print("| file | direction | straight pairs solved | detours solved | failed trials: "
          + " / ".join(CAUSES.values()) + " |")
    print("|---|---|---|---|---|")
    for r in table:
        print(f"| {r['file']} | {r['direction']} | {r['straight_solved']} of {r['straight_pairs']} | "
              f"{r['detour_solved']} of {r['detour_pairs']} | {r['failed_trials']}: " +
              " / ".join(str(r[c]) for c in CAUSES.values()) + " |")
    if a.csv:
        with open(a.csv, "w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=FIELDS)
            w.writeheader()
            w.writerows(table)


if __name__ == "__main__":
    main()
