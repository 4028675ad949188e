#!/usr/bin/python3
"""The tables of results/navigator/ (docs/navigator.md): success-map scores per training seed,
their IQM with a 95 % percentile bootstrap interval over seeds, P(improvement) of each arm over
a reference arm, and the first kept checkpoint of each run that reaches the Lee baseline's map
score, with its environment steps and wall time.

  navigator_tables.py OUT.md --arm NAME=CSV:GROUP [--arm ...] [--ref NAME] [--curve RUN_DIR ...]

  --arm NAME=CSV:GROUP   the runs of GROUP (METHOD_envN) in an agent_maps.csv (scripts/analysis/agent_maps.py):
                         one solved % per seed and direction. The first arm is the reference unless
                         --ref names another. Lee's % comes from the CSV's lee_envN rows.
  --curve RUN_DIR        fly every kept checkpoint of a training on the default success map
                         (huauv eval --grid, seeds 1000-1002) and report the first that solves
                         at least Lee's fraction in both directions; --lee-air-water and
                         --lee-water-air give Lee's %, default the Lee row of the arms' CSVs.

IQM: the mean of the middle 50 % of the seeds (scipy.stats.trim_mean, 0.25), as huauv report's
few-seed statistics (docs/statistics.md); below 4 seeds the plain mean, marked "mean". The
bootstrap resamples seeds with replacement (10 000 resamples, numpy seed 0). P(improvement)
(Agarwal et al. 2021): the probability that a random seed of the arm solves more than a random
seed of the reference, ties counted half, with its bootstrap interval.
"""
import argparse
import csv
import glob
import os
import re
import subprocess
import sys

import h5py
import numpy as np
from scipy import stats

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DIRS = ["air_water", "water_air"]
RESAMPLES = 10000


def fail(msg):
    print(f"navigator_tables: {msg}", file=sys.stderr)
    sys.exit(2)


def iqm(x):
    x = np.asarray(x, float)
    return float(stats.trim_mean(x, 0.25)) if len(x) >= 4 else float(x.mean())


def boot(fn, *samples, seed=0):
    rng = np.random.default_rng(seed)
    reps = [fn(*[s[rng.integers(0, len(s), len(s))] for s in samples]) for _ in range(RESAMPLES)]
    return float(np.percentile(reps, 2.5)), float(np.percentile(reps, 97.5))


def p_improvement(x, y):
    x, y = np.asarray(x, float)[:, None], np.asarray(y, float)[None, :]
    return float(((x > y) + 0.5 * (x == y)).mean())


def read_arm(spec):
    m = re.fullmatch(r"([^=]+)=(.+):([^:]+)", spec)
    if not m:
        fail(f"--arm {spec}: expected NAME=CSV:GROUP")
    name, path, group = m.groups()
    if not os.path.exists(path):
        fail(f"--arm {spec}: {path} not found")
    rows = list(csv.DictReader(open(path)))
    need = {"level", "group", "run", "seeds", "direction", "solved_pct"}
    if rows and not need <= set(rows[0]):
        fail(f"{path}: not an agent_maps.csv (needs columns {', '.join(sorted(need))})")
    runs = {d: {} for d in DIRS}
    for r in rows:
        if r["level"] == "run" and r["group"] == group and r["direction"] in DIRS:
            runs[r["direction"]][r["seeds"]] = float(r["solved_pct"])
    if not runs[DIRS[0]]:
        fail(f"--arm {spec}: no run of group {group} in {path}")
    env = re.search(r"env(\d+)$", group)
    lee = {r["direction"]: float(r["solved_pct"]) for r in rows
           if r["level"] == "lee" and env and r["group"] == f"lee_env{env.group(1)}"}
    return name, group, runs, lee


def curve(binary, run_dir, lee):
    """(episode, env steps, wall s, scores) of the first kept checkpoint reaching Lee in both directions."""
    cfg = os.path.join(run_dir, "config.yaml")
    with h5py.File(os.path.join(run_dir, "train.h5"), "r") as f:
        steps, wall = f["/episodes/env_steps"][()], f["/episodes/wall_time"][()]
    out = []
    for ck in sorted(glob.glob(os.path.join(run_dir, "checkpoints", "ep*.bin"))):
        ep = int(re.search(r"ep(\d+)\.bin$", ck).group(1))
        h5 = os.path.join(run_dir, f"map_ep{ep:05d}.h5")
        if not os.path.exists(h5):
            r = subprocess.run([binary, "eval", cfg, "--checkpoint", ck, "--grid", "--seed", "1000", "--out", h5],
                               capture_output=True, text=True)
            if r.returncode != 0:
                fail(f"{ck}: huauv eval --grid failed ({r.returncode}): {r.stderr}")
        with h5py.File(h5, "r") as f:
            d, solved = f["/pairs/direction"][()], f["/pairs/solved"][()]
        sc = {k: 100.0 * solved[d == i].mean() for i, k in enumerate(DIRS)}
        out.append((ep, int(steps[ep - 1]), float(wall[ep - 1]), sc))
    first = next((c for c in out if all(c[3][k] >= lee[k] for k in DIRS)), None)
    best = max(out, key=lambda c: (min(c[3].values()), c[0])) if out else None
    return first, best


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("--arm", action="append", default=[])
    ap.add_argument("--ref")
    ap.add_argument("--curve", action="append", default=[])
    ap.add_argument("--lee-air-water", type=float)
    ap.add_argument("--lee-water-air", type=float)
    ap.add_argument("--title", default="Success maps: fraction of the default grid's pairs solved")
    ap.add_argument("--bin", default=os.environ.get("HUAUV_BIN", os.path.join(ROOT, "build", "apps", "huauv")))
    a = ap.parse_args(argv)
    if not a.arm and not a.curve:
        fail("give at least one --arm or --curve")
    arms = [read_arm(s) for s in a.arm]
    ref = next((x for x in arms if x[0] == a.ref), None) if a.ref else (arms[0] if arms else None)
    if a.ref and ref is None:
        fail(f"--ref {a.ref}: no such arm")
    lee = next((x[3] for x in arms if x[3]), {})
    if a.lee_air_water is not None:
        lee["air_water"] = a.lee_air_water
    if a.lee_water_air is not None:
        lee["water_air"] = a.lee_water_air
    lines = [f"# {a.title}", ""]
    if arms:
        lines += ["A pair is solved when all its trials arrive. Per arm and direction: the solved % of each "
                  "training seed, their IQM (plain mean below 4 seeds) with its 95 % bootstrap interval over "
                  f"seeds, and P(improvement) over `{ref[0]}` with its interval.", "",
                  "| arm | direction | seeds | solved per seed (%) | IQM (%) | 95 % interval | seeds above Lee | "
                  f"P(improvement) over {ref[0]} | Lee (%) |",
                  "|---|---|---|---|---|---|---|---|---|"]
        for name, group, runs, alee in arms:
            for d in DIRS:
                seeds = sorted(runs[d], key=lambda s: int(s) if s.isdigit() else s)
                x = np.array([runs[d][s] for s in seeds])
                lo, hi = boot(iqm, x)
                kind = "" if len(x) >= 4 else " mean"
                if name == ref[0]:
                    pi = "—"
                else:
                    y = np.array(list(ref[2][d].values()))
                    plo, phi = boot(p_improvement, x, y)
                    pi = f"{p_improvement(x, y):.2f} [{plo:.2f}, {phi:.2f}]"
                above = f"{int((x > alee[d]).sum())} of {len(x)}" if d in alee else "—"
                lines.append(f"| {name} | {d.replace('_', ' → ')} | {len(x)} | "
                             f"{', '.join(f's{s}: {runs[d][s]:.1f}' for s in seeds)} | **{iqm(x):.1f}**{kind} | "
                             f"[{lo:.1f}, {hi:.1f}] | {above} | {pi} | {alee.get(d, float('nan')):.1f} |")
        lines.append("")
    if a.curve:
        if not all(d in lee for d in DIRS):
            fail("--curve needs Lee's score: an --arm CSV with a Lee row, or --lee-air-water and --lee-water-air")
        lines += [f"Every kept checkpoint on the default map: the first that solves at least Lee's "
                  f"{lee['air_water']:.1f} % air → water and {lee['water_air']:.1f} % water → air, with the "
                  "environment steps and training wall time to it, and the best (by its worse direction):", "",
                  "| run | first ≥ Lee: episode | env steps | wall time (s) | best: episode | air → water (%) | "
                  "water → air (%) |", "|---|---|---|---|---|---|---|"]
        for run_dir in a.curve:
            first, best = curve(a.bin, run_dir, lee)
            name = os.path.basename(os.path.normpath(run_dir))
            head = f"| {name} | {first[0]} | {first[1]} | {first[2]:.0f} |" if first else f"| {name} | not reached | | |"
            lines.append(head + (f" {best[0]} | {best[3]['air_water']:.1f} | {best[3]['water_air']:.1f} |" if best
                                 else " | | |"))
        lines.append("")
    with open(a.out, "w") as f:
        f.write("\n".join(lines))
    print("\n".join(lines))


if __name__ == "__main__":
    main()
