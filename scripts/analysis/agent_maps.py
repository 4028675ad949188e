#!/usr/bin/python3
"""Success maps of trained agents: `huauv eval --grid` for every finished run, one map per
method and env over its seeds, and a summary of the fraction of the grid each solves.

A run is a RUN_DIR (a `huauv train --out` directory; runs of the retired seed_sweep.sh or of the
Snakemake workflow still training are skipped) or a policy file NAME.policy (`huauv
export-policy`, e.g. models/*.policy: the runs of earlier sessions, whose directories are gone);
see scripts/analysis/sweep_runs.py for the layouts, names and groups. Per run:
  OUT/grid/<run>.h5        RUN_DIR: huauv eval CONFIG --checkpoint RUN/checkpoint.bin --seed S --grid SPEC
                           (CONFIG the sweep's experiment config, else RUN/config.yaml)
                           NAME.policy: huauv eval --policy NAME.policy --seed S --grid SPEC (its
                           embedded config; the same trials as its checkpoint's grid)
For each env of those runs, the Lee baseline on the same grid:
  OUT/grid/lee_env<N>.h5   huauv eval configs/experiments/table2/lee_env<N>_air_water.yaml --grid SPEC
Then:
  OUT/<group>_map.png      scripts/publish/plot_success_map.py over the seeds of a group (<method>_env<N>):
                           mean success per cell, fraction solved with its bootstrap interval
  OUT/lee_env<N>_map.png   the Lee baseline's map
  OUT/agent_maps.csv       per run, group and Lee, per direction: pairs, % solved (every trial of
                           the pair arrived), its 95 % interval over seeds (groups of >= 2 seeds),
                           trial success %
  OUT/agent_maps.md        the same as Markdown tables

A run given twice (two of one name, or a RUN_DIR and a policy exported from it) is refused
(exit 2, naming both). Resumable: a complete grid file is reused (delete OUT/grid to run another
grid spec). A policy's grid file names the policy file in its `checkpoint` attribute.

Usage: agent_maps.py OUT RUN [RUN ...] [--grid SPEC] [--seed 1000] [--trials N]
  (RUN: a RUN_DIR or a .policy file, e.g. models/*.policy SWEEP/train/*)
"""
import argparse
import csv
import os
import subprocess
import sys

import h5py

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.join(os.path.dirname(HERE), "publish"))
import plot_success_map as psm  # noqa: E402
import sweep_runs  # noqa: E402
from plot_seeds import MIN_SEEDS_FOR_BOOTSTRAP  # noqa: E402


def complete(path):
    try:
        with h5py.File(path, "r") as f:
            return int(f.attrs["complete"]) == 1 and psm._s(f.attrs.get("kind", "")) == "grid" and psm.intact(f)
    except (OSError, KeyError, ValueError, RuntimeError):  # not HDF5, truncated, damaged, odd attributes
        return False


def run_grid(binary, config, out, seed, spec, trials, checkpoint=None, policy=None):
    """Runs one grid evaluation unless OUT is complete already; True if it ran. A policy file
    brings its own config (config None)."""
    if complete(out):
        return False
    cmd = [binary, "eval", *([config] if config else []), *(["--checkpoint", checkpoint] if checkpoint else []),
           *(["--policy", policy] if policy else []), "--seed", str(seed),
           f"--grid={spec}" if spec else "--grid", *(["--trials", str(trials)] if trials else []), "--out", out]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sweep_runs.fail(f"agent_maps: {' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}{r.stderr}")
    return True


def row(level, group, run, seeds, s, n_files):
    """One CSV row of a plot_success_map.summarize() entry."""
    ci = s["ci"] if n_files >= 2 else None
    return dict(level=level, group=group, run=run, seeds=seeds, direction=s["name"], pairs=int(s["sel"].sum()),
                solved_pct=100 * s["mean"], ci_lo_pct=100 * ci[0] if ci else None,
                ci_hi_pct=100 * ci[1] if ci else None, trial_success_pct=100 * s["trial_success"])


def summary_rows(groups, lee):
    """groups: {group: [(run name, training seed, grid dict)]}; lee: {env: grid dict}.
    Per run, then per group (mean over its seeds with the bootstrap interval of
    plot_success_map.summarize, as drawn in the map) and the Lee baseline of its env."""
    rows = []
    for group, members in groups.items():
        for name, seed, g in members:
            rows += [row("run", group, name, str(seed), s, 1) for s in psm.summarize([g]).values()]
        seeds = " ".join(str(seed) for _, seed, _ in members)
        rows += [row("group", group, "", seeds, s, len(members))
                 for s in psm.summarize([g for _, _, g in members]).values()]
    for env, g in sorted(lee.items()):
        rows += [row("lee", f"lee_env{env}", "", "", s, 1) for s in psm.summarize([g]).values()]
    return rows


def fmt(v):
    return "" if v is None else f"{v:.1f}"


def write_csv(rows, path):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0]))
        w.writeheader()
        for r in rows:
            w.writerow({k: fmt(v) if isinstance(v, float) or v is None else v for k, v in r.items()})


def write_md(rows, path, command):
    by = {}
    for r in rows:
        by.setdefault((r["level"], r["group"], r["direction"]), []).append(r)
    lines = ["# Fraction of the success-map grid solved", "",
             "A pair is solved when every trial of it arrived. Per group: the mean over its training seeds and",
             f"the 95 % percentile bootstrap interval of that mean (\"few\": under {MIN_SEEDS_FOR_BOOTSTRAP} seeds, too few",
             "for a bootstrap to cover: with 2 seeds it is their [min, max]; one seed: none).", "",
             "| group | direction | pairs | seeds | solved per seed (%) | mean solved (%) | 95 % interval | Lee (%) |",
             "|---|---|---|---|---|---|---|---|"]
    for r in rows:
        if r["level"] != "group":
            continue
        runs = [x for x in rows if x["level"] == "run" and x["group"] == r["group"] and x["direction"] == r["direction"]]
        per = ", ".join(f"s{x['seeds']}: {x['solved_pct']:.1f}" for x in runs)
        n = len(runs)
        ci = f"[{r['ci_lo_pct']:.1f}, {r['ci_hi_pct']:.1f}]" + (" few" if n < MIN_SEEDS_FOR_BOOTSTRAP else "") \
            if r["ci_lo_pct"] is not None else "—"
        env = r["group"].rsplit("_", 1)[-1]
        lee = by.get(("lee", f"lee_{env}", r["direction"]))
        lines.append(f"| {r['group']} | {r['direction'].replace('_', ' → ')} | {r['pairs']} | {n} | {per} | "
                     f"**{r['solved_pct']:.1f}** | {ci} | {fmt(lee[0]['solved_pct']) if lee else '—'} |")
    lines += ["", "Trial success (% of all trials over the grid), per run:", "",
              "| run | air → water | water → air |", "|---|---|---|"]
    for name in dict.fromkeys(r["run"] for r in rows if r["level"] == "run"):
        t = {r["direction"]: r["trial_success_pct"] for r in rows if r["run"] == name}
        lines.append(f"| {name} | {fmt(t.get('air_water'))} | {fmt(t.get('water_air'))} |")
    lines += ["", "Command (a RUN is a `huauv train --out` directory or a `huauv export-policy` file such as "
              "models/*.policy; SWEEP/train/* is every run of `seed_sweep.sh SWEEP` (retired; the layout is still read) or of the workflow, "
              "those still training skipped):", "", "```bash", command, "```", ""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("runs", nargs="+", metavar="RUN", help="a RUN_DIR or a NAME.policy file")
    ap.add_argument("--grid", default="", help="GRIDSPEC of `huauv eval --grid` (default: its defaults)")
    ap.add_argument("--seed", type=int, default=1000, help="trial i of every pair uses seed S + i")
    ap.add_argument("--trials", type=int, help="trials per pair (default: the grid's, 3)")
    ap.add_argument("--bin", default=os.environ.get("HUAUV_BIN", os.path.join(ROOT, "build", "apps", "huauv")))
    a = ap.parse_args(argv)
    runs = sweep_runs.resolve_all(a.runs)
    if not runs:
        sweep_runs.fail("agent_maps: no finished run among the RUN_DIRs and policy files")
    os.makedirs(os.path.join(a.out, "grid"), exist_ok=True)
    ran = 0
    groups, lee = {}, {}
    try:
        for r in runs:
            h5 = os.path.join(a.out, "grid", f"{r.name}.h5")
            if r.policy:
                ran += run_grid(a.bin, None, h5, a.seed, a.grid, a.trials, policy=r.policy)
            else:
                ran += run_grid(a.bin, r.config, h5, a.seed, a.grid, a.trials, os.path.join(r.path, "checkpoint.bin"))
            groups.setdefault(r.group, []).append((r.name, r.seed, psm.read_grid(h5)))
        for env in sorted({r.env for r in runs if r.env is not None}):
            cfg = os.path.join(ROOT, "configs", "experiments", "table2", f"lee_env{env}_air_water.yaml")
            if os.path.isfile(cfg):
                h5 = os.path.join(a.out, "grid", f"lee_env{env}.h5")
                ran += run_grid(a.bin, cfg, h5, a.seed, a.grid, a.trials)
                lee[env] = psm.read_grid(h5)
        for group, members in groups.items():
            grids = [g for _, _, g in members]
            psm.check_same_grid(grids)
            seeds = ", ".join(str(s) for _, s, _ in members)
            psm.plot(grids, os.path.join(a.out, f"{group}_map"),
                     f"{group}: mean over {len(grids)} training seed(s) ({seeds}), "
                     f"{grids[0]['trials_per_pair']} trial(s) per pair (■ lattice, ● riser side / test pose)")
        for env, g in lee.items():
            psm.plot([g], os.path.join(a.out, f"lee_env{env}_map"))
    except psm.InputError as e:
        sweep_runs.fail(f"agent_maps: {e}")
    rows = summary_rows(groups, lee)
    write_csv(rows, os.path.join(a.out, "agent_maps.csv"))
    command = "scripts/analysis/agent_maps.py " + " ".join(argv if argv is not None else sys.argv[1:])
    write_md(rows, os.path.join(a.out, "agent_maps.md"), command)
    for r in rows:
        if r["level"] != "run":
            ci = f" [{fmt(r['ci_lo_pct'])}, {fmt(r['ci_hi_pct'])}]" if r["ci_lo_pct"] is not None else ""
            print(f"{r['group']:14s} {r['direction']:9s} solved {r['solved_pct']:5.1f} %{ci}  seeds {r['seeds']}")
    print(f"wrote {a.out}/agent_maps.csv, agent_maps.md and the maps ({ran} grid evaluations run)")
    return 0


if __name__ == "__main__":
    sys.exit(main())
