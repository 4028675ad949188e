#!/usr/bin/python3
"""Spread of Table II success between training seeds and between the late checkpoints of one seed.

Runs are given as RUN_DIRs and as per-run CSVs, in any mix:
- RUN_DIR, each finished one (see scripts/analysis/sweep_runs.py): it evaluates the last N kept
  checkpoints (train.keep_checkpoints_every) on both Table II tests with
  scripts/analysis/eval_kept_checkpoints.py (--trials trials from --seed, as Table II: 100 from 1000) into
  OUT/kept/<run>/;
- RUN.csv, an argument ending in .csv: the kept_checkpoints.csv of such an evaluation, as
  committed for runs whose directories are gone (results/kept_checkpoints/results_preset/<run>.csv);
  NAME=FILE.csv gives the run's name when the file is named otherwise (e.g.
  sac_env2_s0=results/kept_checkpoints/sac_huber_env2/sac_huber_env2_s0.csv).
  Its last N episodes are used; its trials must be --trials, and it must have been flown from
  --seed (the CSV does not record the seed; the committed ones are from 1000). The run is named
  by the file (<run>.csv), and whether its final checkpoint is RUN/checkpoint.bin is taken from
  the episodes of the shipped policy models/<run>.policy (models/manifest.csv), "—" without one.
A run given twice (a RUN_DIR and a CSV of one name, or two of either) is refused (exit 2).
It writes
  OUT/spread.csv   per group (<method>_env<N>) and test: the final checkpoint's success per seed,
                   its SD and range between seeds, and the SD and range of success over each
                   seed's last N checkpoints, averaged over the seeds
  OUT/spread.md    the same, with each run's success at each checkpoint
  OUT/final_rank.csv  whether the final checkpoint ranks lower among the last N than chance
                   would place it (final_rank_test), per test and over both

The final checkpoint is the last kept one; the table says whether it is byte-identical to
RUN/checkpoint.bin (it is when training ended on a kept episode). SDs are sample SDs (n - 1),
so need 2 values. Every checkpoint flies the same trial seeds, so the checkpoint-to-checkpoint
differences are the policy's, not new trial draws; the binomial SE sqrt(p(1 - p)/trials) at the
row's mean success is given as the scale of trial-sampling noise for one fixed policy.

Resumable (eval_kept_checkpoints.py reuses complete files).
Usage: checkpoint_spread.py OUT RUN [RUN ...] [--last 5] [--trials 100] [--seed 1000]
  (RUN: a RUN_DIR or a RUN.csv, e.g. results/kept_checkpoints/results_preset/*.csv SWEEP/train/*)
"""
import argparse
import csv
import filecmp
import math
import os
import re
import subprocess
import sys

import numpy as np
import scipy.stats

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import sweep_runs  # noqa: E402

DIRECTIONS = ("air_water", "water_air")


def read_kept(path, trials=None):
    """{direction: [(episode, success %)]} of an eval_kept_checkpoints.py CSV, by episode; exit 2
    naming the file when it is not one, or (trials given) was flown with other trials."""
    out = {d: [] for d in DIRECTIONS}
    try:
        with open(path, newline="") as f:
            rows = list(csv.DictReader(f))
    except OSError as e:
        sweep_runs.fail(f"checkpoint_spread: {path}: cannot read ({e.strerror})")
    need = ("episode", "direction", "trials", "success_pct")
    if not rows or any(k not in rows[0] for k in need):
        sweep_runs.fail(f"checkpoint_spread: {path}: not a kept_checkpoints.csv (needs rows with {', '.join(need)})")
    for i, r in enumerate(rows, 2):
        try:
            if r["direction"] not in out:
                raise ValueError(f"direction {r['direction']!r}")
            if trials is not None and int(r["trials"]) != trials:
                sweep_runs.fail(f"checkpoint_spread: {path} line {i}: {r['trials']} trials, not --trials {trials}")
            out[r["direction"]].append((int(r["episode"]), float(r["success_pct"])))
        except (TypeError, ValueError) as e:
            sweep_runs.fail(f"checkpoint_spread: {path} line {i}: {e}")
    return {d: sorted(v) for d, v in out.items()}


def last_episodes(kept, n):
    """The rows of the last N episodes, as eval_kept_checkpoints.py --last N keeps them."""
    keep = set(sorted({e for v in kept.values() for e, _ in v})[-n:])
    return {d: [(e, v) for e, v in s if e in keep] for d, s in kept.items()}


def shipped_episodes(name):
    """(episodes trained, policy path) of models/<name>.policy in models/manifest.csv, or None."""
    path, policy = os.path.join(ROOT, "models", "manifest.csv"), f"models/{name}.policy"
    if os.path.isfile(path):
        with open(path, newline="") as f:
            for r in csv.DictReader(f):
                if r.get("policy") == policy:
                    return int(r["episodes"]), policy
    return None


def sd(x):
    return float(np.std(x, ddof=1)) if len(x) >= 2 else None


def spread_rows(groups, trials):
    """groups: {group: [(run, {direction: [(episode, success %)]})]} -> one dict per group and test."""
    rows = []
    for group, members in groups.items():
        for d in DIRECTIONS:
            series = [(run, kept[d]) for run, kept in members if kept[d]]
            if not series:
                continue
            final = [s[-1][1] for _, s in series]
            within = [[v for _, v in s] for _, s in series]
            w_sd = [sd(w) for w in within]
            p = float(np.mean([v for w in within for v in w])) / 100
            rows.append(dict(group=group, direction=d, seeds=len(series), runs=" ".join(r for r, _ in series),
                             final=final, between_sd=sd(final), between_range=max(final) - min(final) if len(final) >= 2 else None,
                             checkpoints=min(len(w) for w in within),
                             within_sd=float(np.mean(w_sd)) if None not in w_sd else None,
                             within_range=float(np.mean([max(w) - min(w) for w in within])),
                             binomial_se=100 * math.sqrt(p * (1 - p) / trials)))
    return rows


def final_rank_test(series):
    """Is the final checkpoint worse than the others of its series? series: lists of success %,
    in episode order (the last is the final). Series that do not vary are left out. Under the null
    hypothesis that the final is exchangeable with the other checkpoints of its series (its
    position a random one of the N), the final's mid-rank (1 = lowest) is each of the series' N
    mid-ranks with probability 1/N, independently between series. Returns the number of varying
    series; how many have the final at their minimum (ties included), that count's null mean and
    exact P(count >= observed) (Poisson-binomial); and the sum of the finals' mid-ranks, its null
    mean and exact one-sided P(sum <= observed), by convolution. None when no series varies."""
    lowest_p, rank_dists, lowest, rank_sum = [], [], 0, 0.0
    for v in series:
        if len(v) < 2 or min(v) == max(v):
            continue
        ranks = scipy.stats.rankdata(v)  # mid-ranks of ties
        lowest += v[-1] == min(v)
        lowest_p.append(sum(x == min(v) for x in v) / len(v))
        rank_sum += ranks[-1]
        rank_dists.append([int(round(2 * r)) for r in ranks])  # doubled: integers
    if not rank_dists:
        return None
    count = np.ones(1)  # distribution of the number of finals at their minimum
    for q in lowest_p:
        count = np.convolve(count, [1 - q, q])
    total = np.ones(1)  # distribution of the doubled rank sum
    for ranks in rank_dists:
        total = np.convolve(total, np.bincount(ranks) / len(ranks))
    obs2 = int(round(2 * rank_sum))
    return dict(series=len(rank_dists), lowest=int(lowest), lowest_expected=float(sum(lowest_p)),
                p_lowest=float(count[int(lowest):].sum()), rank_sum=float(rank_sum),
                rank_sum_expected=float(sum(np.mean(r) / 2 for r in rank_dists)),
                p_rank=float(total[:obs2 + 1].sum()))


def fmt(v):
    return "—" if v is None else f"{v:.1f}"


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("out")
    ap.add_argument("runs", nargs="+", metavar="RUN", help="a RUN_DIR or a per-run kept_checkpoints CSV (RUN.csv or NAME=FILE.csv)")
    ap.add_argument("--last", type=int, default=5, help="kept checkpoints per run, the last N (default 5)")
    ap.add_argument("--trials", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1000)
    a = ap.parse_args(argv)
    if a.last < 2:
        sweep_runs.fail(f"checkpoint_spread: --last {a.last}: need at least 2 checkpoints for a spread")
    # Per run in the order given: (name, group, RUN_DIR Run or None for a CSV, CSV path or None).
    runs = []
    for arg in a.runs:
        if arg.endswith(".csv"):
            # NAME=FILE.csv names the run (a series kept under another experiment's file name)
            name, _, path = arg.rpartition("=") if "=" in arg else (os.path.basename(arg)[:-len(".csv")], "", arg)
            if not re.fullmatch(r"\w+", name):
                sweep_runs.fail(f"checkpoint_spread: {arg}: run name {name!r} is not a name (letters, digits, _)")
            m = re.fullmatch(r"(.+)_s\d+", name)
            runs.append((name, m.group(1) if m else name, None, os.path.normpath(path)))
        elif arg.endswith(".policy"):
            sweep_runs.fail(f"checkpoint_spread: {arg}: a policy file has no kept checkpoints; give the run's "
                            "kept-checkpoint CSV (results/kept_checkpoints/results_preset/<run>.csv)")
        else:
            r = sweep_runs.resolve(arg)
            if r is not None:
                runs.append((r.name, r.group, r, None))
    sweep_runs.check_distinct([(run.path if run else path, [name]) for name, _, run, path in runs])
    if not runs:
        sweep_runs.fail("checkpoint_spread: no finished run among the RUN_DIRs and CSVs")
    groups, kept_of, final_same = {}, {}, {}
    for name, group, r, path in runs:
        if r is None:
            kept = last_episodes(read_kept(path, a.trials), a.last)
            kept_of[name] = kept
            last = max(e for v in kept.values() for e, _ in v)
            shipped = shipped_episodes(name)
            final_same[name] = (last, "—" if shipped is None else
                                f"{'yes' if shipped[0] == last else 'no'} ({shipped[1]}: {shipped[0]} episodes)")
            groups.setdefault(group, []).append((name, kept))
            continue
        out = os.path.join(a.out, "kept", r.name)
        cmd = ["/usr/bin/python3", os.path.join(HERE, "eval_kept_checkpoints.py"), r.path, "--out", out,
               "--config", r.config, "--last", str(a.last), "--trials", str(a.trials), "--seed", str(a.seed)]
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sweep_runs.fail(f"checkpoint_spread: {' '.join(cmd)} failed ({p.returncode}):\n{p.stdout}{p.stderr}")
        kept = read_kept(os.path.join(out, "kept_checkpoints.csv"))
        kept_of[r.name] = kept
        last = max(e for v in kept.values() for e, _ in v)
        same = filecmp.cmp(os.path.join(r.path, "checkpoints", f"ep{last:05d}.bin"),
                           os.path.join(r.path, "checkpoint.bin"), shallow=False)
        final_same[r.name] = (last, "yes" if same else "no")
        groups.setdefault(r.group, []).append((r.name, kept))
    rows = spread_rows(groups, a.trials)
    os.makedirs(a.out, exist_ok=True)  # no RUN_DIR made OUT/kept/ when all runs are CSVs

    with open(os.path.join(a.out, "spread.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["group", "direction", "seeds", "runs", "final_success_pct", "between_seed_sd", "between_seed_range",
                    "checkpoints", "within_seed_sd_mean", "within_seed_range_mean", "binomial_se"])
        for r in rows:
            w.writerow([r["group"], r["direction"], r["seeds"], r["runs"], " ".join(f"{v:.0f}" for v in r["final"]),
                        *(fmt(r[k]).replace("—", "") for k in ("between_sd", "between_range")), r["checkpoints"],
                        *(fmt(r[k]).replace("—", "") for k in ("within_sd", "within_range", "binomial_se"))])
    lines = ["# Spread of Table II success: between seeds and between checkpoints of one seed", "",
             f"Success % over {a.trials} Table II trials (seeds {a.seed}–{a.seed + a.trials - 1}). Between seeds: the final",
             "checkpoints of the seeds. Within a seed: its last kept checkpoints (episodes below), the SD",
             "and range over them, averaged over the seeds. SDs are sample SDs; \"—\": one value only.", "",
             "| group | test | seeds | final success per seed | between-seed SD | between-seed range | checkpoints per seed "
             "| within-seed SD (mean) | within-seed range (mean) | binomial SE |",
             "|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        per = ", ".join(f"{v:.0f}" for v in r["final"])
        lines.append(f"| {r['group']} | {r['direction'].replace('_', ' → ')} | {r['seeds']} | {per} | {fmt(r['between_sd'])} | "
                     f"{fmt(r['between_range'])} | {r['checkpoints']} | {fmt(r['within_sd'])} | {fmt(r['within_range'])} | "
                     f"{fmt(r['binomial_se'])} |")
    lines += ["", "Each run's success at its checkpoints (episode: success %):", "",
              "| run | test | checkpoints | final = checkpoint.bin |", "|---|---|---|---|"]
    for name, _, _, _ in runs:
        last, same = final_same[name]
        for d in DIRECTIONS:
            pts = ", ".join(f"{e}: {v:.0f}" for e, v in kept_of[name][d])
            lines.append(f"| {name} | {d.replace('_', ' → ')} | {pts} | ep{last:05d}: {same} |")
    tests = [(label, final_rank_test([[v for _, v in kept_of[name][d]] for name, _, _, _ in runs for d in ds]))
             for label, ds in (("air → water", ("air_water",)), ("water → air", ("water_air",)), ("both", DIRECTIONS))]
    tests = [(label, t) for label, t in tests if t]  # a test none of whose series varies has no row
    with open(os.path.join(a.out, "final_rank.csv"), "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["test", "varying_series", "final_lowest", "final_lowest_expected", "p_lowest",
                    "final_rank_sum", "final_rank_sum_expected", "p_rank"])
        for label, t in tests:
            w.writerow([label, t["series"], t["lowest"], f"{t['lowest_expected']:.2f}", f"{t['p_lowest']:.2g}",
                        f"{t['rank_sum']:.1f}", f"{t['rank_sum_expected']:.1f}", f"{t['p_rank']:.2g}"])
    lines += ["", "Is the final checkpoint worse than the other late ones? Over each run's series (the table above)",
              "that varies, the final's rank among its checkpoints (1 = lowest, ties at mid-rank), against the null",
              "hypothesis that the final is exchangeable with the other checkpoints of its series. Exact one-sided",
              "p-values: P(at least this many finals at their minimum) and P(a rank sum this low or lower). Checkpoints",
              "of one run are neither independent nor free of trends, so this is a description of these series, not",
              "a test of training in general (final_rank.csv).", "",
              "| test | series that vary | finals at their minimum (null mean) | p | sum of final ranks (null mean) | p |",
              "|---|---|---|---|---|---|"]
    for label, t in tests:
        lines.append(f"| {label} | {t['series']} | {t['lowest']} ({t['lowest_expected']:.1f}) | {t['p_lowest']:.2g} | "
                     f"{t['rank_sum']:.1f} ({t['rank_sum_expected']:.1f}) | {t['p_rank']:.2g} |")
    lines += ["", f"The binomial SE is sqrt(p(1 − p)/{a.trials}) at the row's mean success p over all its checkpoints.",
              "Every checkpoint flies the same trial seeds, so differences between checkpoints are the policy's.", "",
              "A run from a CSV (its directory gone) says whether its final checkpoint is checkpoint.bin by the "
              "episodes its shipped policy was trained (models/manifest.csv); \"—\": no policy shipped.", "",
              "Command (a RUN is a `huauv train --out` directory or a committed per-run CSV, "
              "results/kept_checkpoints/results_preset/<run>.csv; SWEEP/train/* is every run of "
              "`seed_sweep.sh SWEEP` (retired; the layout is still read) or of the workflow, those still training skipped):", "", "```bash",
              "scripts/analysis/checkpoint_spread.py " + " ".join(argv if argv is not None else sys.argv[1:]), "```", ""]
    with open(os.path.join(a.out, "spread.md"), "w") as f:
        f.write("\n".join(lines))
    for r in rows:
        print(f"{r['group']:14s} {r['direction']:9s} seeds {r['seeds']}  final {[round(v) for v in r['final']]}  "
              f"between SD {fmt(r['between_sd'])}  within SD {fmt(r['within_sd'])} (range {fmt(r['within_range'])})")
    for label, t in tests:
        print(f"final checkpoint, {label}: lowest in {t['lowest']} of {t['series']} varying series "
              f"(null {t['lowest_expected']:.1f}, p {t['p_lowest']:.2g}); rank sum {t['rank_sum']:.1f} "
              f"(null {t['rank_sum_expected']:.1f}, p {t['p_rank']:.2g})")
    print(f"wrote {a.out}/spread.csv, spread.md and final_rank.csv")
    return 0


if __name__ == "__main__":
    sys.exit(main())
