#!/usr/bin/python3
"""CTest report_scipy: `huauv report --seeds-csv` on per-seed CSV fixtures with known values.

Checks the report's numbers against values worked by hand (in the comments) and against
scipy.stats: the IQM (trim_mean 0.25), the Wilson interval of each evaluation
(binomtest(...).proportion_ci(method='wilson')), the probability of improvement
(mannwhitneyu U / (n m)) and the bootstrap interval endpoints (bootstrap(method='percentile'),
by the rank check of tests/fewseed_stats_check.py: two random streams, so each endpoint must sit
at rank p of scipy's replicates within 5 Monte-Carlo sd). Then: the paper-inside flags, the
verdicts with and without a measured cause, the duplicate refusal (exit 2, both files named),
bad input (exit 2), and the per-seed figures of scripts/publish/plot_figures.py.

Usage: report_check.py HUAUV_BINARY OUT_DIR
"""
import csv
import os
import shutil
import subprocess
import sys

import numpy as np
from scipy import stats

HUAUV, OUT = sys.argv[1], sys.argv[2]
ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
shutil.rmtree(OUT, ignore_errors=True)
os.makedirs(OUT)
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


HEADER = ["env", "test", "method", "file", "trials", "t_air_mean", "t_air_std", "t_under_mean", "t_under_std",
          "success_pct", "policy"]


def write_csv(path, rows):
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(HEADER)
        for env, test, method, seed, pct, t_air in rows:
            name = f"env{env}_{test.lower().replace('-', '_')}_{method.split()[0].lower()}"
            name += "" if seed is None else f"_s{seed}"
            w.writerow([env, test, method, name + ".h5", 100, f"{t_air:.4f}", "0.0000", "5.0000", "0.0000",
                        f"{pct:.2f}", "lee" if method == "LEE" else "deterministic"])


def report(*args):
    return subprocess.run([HUAUV, "report", *args], capture_output=True, text=True)


def read(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


rng = np.random.default_rng(7)
sac10 = rng.integers(0, 101, 10).astype(float)  # 10 seeds: a variant row, success % with ties
ddpg7 = rng.integers(0, 101, 7).astype(float)   # 7 seeds
t10 = rng.lognormal(3.0, 0.5, 10)
# Two CSVs, as results/table2_seeds.csv and results/seed_sweep/new_seeds.csv.
a = os.path.join(OUT, "a.csv")
b = os.path.join(OUT, "b.csv")
write_csv(a, [(1, "Air-Water", "DDPG", 0, 100, 10.0), (1, "Air-Water", "DDPG", 1, 98, 11.0),
              (1, "Air-Water", "SAC", 0, 100, 12.0), (1, "Air-Water", "SAC", 1, 100, 13.0),
              (1, "Air-Water", "LEE", None, 100, 14.0),
              (1, "Water-Air", "DDPG", 0, 100, 15.0), (1, "Water-Air", "DDPG", 1, 100, 15.0),
              (2, "Air-Water", "DDPG", 0, 8, 18.0), (2, "Air-Water", "DDPG", 1, 89, 11.0),
              (2, "Air-Water", "DDPG", 2, 78, 10.9), (2, "Air-Water", "SAC", 0, 5, 13.0),
              (2, "Air-Water", "SAC", 1, 80, 31.0), (2, "Air-Water", "SAC", 2, 6, 16.0),
              (2, "Air-Water", "SAC", 3, 7, 12.9), (2, "Water-Air", "SAC", 0, 0, 1.0),
              (2, "Water-Air", "SAC", 1, 0, 1.0), (2, "Water-Air", "LEE", None, 0, 0.0)])
write_csv(b, [(1, "Air-Water", "DDPG", 2, 88, 12.0), (1, "Water-Air", "DDPG", 2, 100, 15.0),
              (2, "Air-Water", "DDPG", 3, 78, 10.9)]
          + [(2, "Air-Water", "SAC critic_loss=mse", s, v, t) for s, (v, t) in enumerate(zip(sac10, t10))]
          + [(2, "Air-Water", "DDPG tau=0.001", s, v, 20.0) for s, v in enumerate(ddpg7)])
causes = os.path.join(OUT, "causes.csv")
with open(causes, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["env", "test", "method", "cause"])
    w.writerow(["2", "Water-Air", "SAC", "the policies break the y symmetry, as measured (a test, with a comma)"])
out = os.path.join(OUT, "rep")
os.makedirs(out)
r = report("--seeds-csv", a, "--seeds-csv", b, "--causes", causes, "--out", out)
check(r.returncode == 0, f"report rc {r.returncode}: {r.stderr}")
for f in ("table2.md", "table2.csv", "table2_per_seed.csv", "table2_improvement.csv"):
    check(os.path.exists(os.path.join(out, f)), f"{f} written")
for f in ("table2_seeds.csv", "provenance.md"):  # only from eval files
    check(not os.path.exists(os.path.join(out, f)), f"{f} not written from CSVs")
rows = {(x["env"], x["test"], x["method"]): x for x in read(os.path.join(out, "table2.csv"))}
per = read(os.path.join(out, "table2_per_seed.csv"))
imp = {(x["env"], x["test"], x["method_x"], x["method_y"]): x for x in read(os.path.join(out, "table2_improvement.csv"))}
md = open(os.path.join(out, "table2.md")).read()
check(len([k for k in rows if k[2] in ("DDPG", "SAC", "LEE")]) == 12, "12 Table II rows, present or not")


def row(env, test, method):
    return rows[(str(env), test, method)]


def close(a, b, tol=1e-4):
    return abs(float(a) - float(b)) <= tol


# --- by hand ---------------------------------------------------------------------------------
# env 2 A-W DDPG {8, 89, 78, 78}: sorted 8, 78, 78, 89, IQM = (78 + 78) / 2 = 78, mean 63.25.
# Its IQM interval is [8, 89]: IQM = 8 needs three or four of the four draws to be 8,
# P = 4 (1/4)^3 (3/4) + (1/4)^4 = 13/256 = 5.1 % > 2.5 %; likewise 89 at the top.
x = row(2, "Air-Water", "DDPG")
check(close(x["success_iqm"], 78) and close(x["success_mean"], 63.25), f"env2 A-W DDPG IQM/mean {x}")
check(x["interval_kind"] == "IQM" and close(x["ci_lo"], 8) and close(x["ci_hi"], 89), f"IQM interval {x}")
check(x["paper_inside"] == "1" and x["seed_values"] == "8;89;78;78", f"paper 54 inside [8, 89]: {x}")
# env 1 A-W DDPG {100, 98, 88}, 3 seeds: no IQM; the mean's interval is [88, 100], each all-same
# resample having probability 1/27 = 3.7 % > 2.5 %. Paper 96 inside.
x = row(1, "Air-Water", "DDPG")
check(x["success_iqm"] == "" and x["interval_kind"] == "mean", f"3 seeds: mean interval, no IQM {x}")
check(close(x["ci_lo"], 88) and close(x["ci_hi"], 100) and x["paper_inside"] == "1", f"[88, 100] {x}")
check("too few" in x["seed_count_note"], "3 seeds flagged too few")
# env 1 A-W SAC {100, 100}: the interval is the point [100, 100]; paper 72 outside.
x = row(1, "Air-Water", "SAC")
check(close(x["ci_lo"], 100) and close(x["ci_hi"], 100) and x["paper_inside"] == "0", f"SAC [100, 100] {x}")
# LEE, one evaluation of 100/100: the Wilson interval, lower end n / (n + z^2) =
# 100 / (100 + 1.959964^2) = 0.963007; env 2 0/100: upper end z^2 / (n + z^2) = 0.036994.
x = row(1, "Air-Water", "LEE")
check(x["interval_kind"] == "Wilson" and close(x["ci_lo"], 96.3007) and close(x["ci_hi"], 100), f"LEE Wilson {x}")
x = row(2, "Water-Air", "LEE")
check(close(x["ci_lo"], 0) and close(x["ci_hi"], 3.6994) and x["paper_inside"] == "1", f"LEE 0/100 Wilson {x}")
# env 1 W-A DDPG {100, 100, 100} against 97: outside [100, 100], inside each seed's Wilson
# interval [96.30, 100]: within trial noise, so no "Unexplained".
check(row(1, "Water-Air", "DDPG")["paper_inside"] == "0", "env1 W-A DDPG outside")
line = next(l for l in md.splitlines() if l.startswith("- **env 1 Water-Air DDPG**"))
check("within the trial-to-trial noise" in line and "Unexplained" not in line, line)
line = next(l for l in md.splitlines() if l.startswith("- **env 1 Air-Water SAC**"))
check("**outside** our interval [100.0, 100.0]" in line and "Unexplained" in line, line)
line = next(l for l in md.splitlines() if l.startswith("- **env 2 Water-Air SAC**"))
check("Measured cause: the policies break the y symmetry, as measured (a test, with a comma)" in line, line)
line = next(l for l in md.splitlines() if l.startswith("- **env 2 Air-Water DDPG**"))
check("lies inside our interval [8.0, 89.0]" in line, line)
# Probability of improvement, env 2 A-W DDPG {8, 89, 78, 78} over SAC {5, 80, 6, 7}: 8 beats
# 5, 6, 7 (3); 89 beats all (4); each 78 beats 5, 6, 7 (3 + 3): 13 of 16 = 0.8125.
x = imp[("2", "Air-Water", "DDPG", "SAC")]
check(close(x["p_improvement"], 0.8125, 1e-6) and x["seeds_x"] == "4" and x["seeds_y"] == "4", f"PoI {x}")
# SAC {100, 100} against LEE {100}: all ties, 0.5, and every resample too.
x = imp[("1", "Air-Water", "SAC", "LEE")]
check(close(x["p_improvement"], 0.5, 1e-6) and close(x["ci_lo"], 0.5, 1e-6) and close(x["ci_hi"], 0.5, 1e-6), f"{x}")
# Rows that are not in one (env, test) are never paired.
check(not any(k[0] == "1" and k[2] == "DDPG" and k[3] == "SAC critic_loss=mse" for k in imp), "pairs within a test")
# Table II order with the variants after their method, and a variant labelled by its key.
order = [x["method"] for x in read(os.path.join(out, "table2.csv")) if x["env"] == "2" and x["test"] == "Air-Water"]
check(order == ["DDPG", "DDPG tau=0.001", "SAC", "SAC critic_loss=mse", "LEE"], f"row order {order}")
check(row(2, "Air-Water", "SAC critic_loss=mse")["variant"] == "critic_loss=mse", "variant column")

# --- against scipy ---------------------------------------------------------------------------
B, TAIL = 50000, 0.025


def rank_ok(dist, c, p):
    tol = 5 * np.sqrt(p * (1 - p) * (2 / B)) + 1e-12
    below, at_or_below = np.mean(dist < c - 5e-5), np.mean(dist <= c + 5e-5)  # c is printed to 4 decimals
    return below <= p + tol and at_or_below >= p - tol


def iqm_axis(s, axis=-1):
    return stats.trim_mean(s, 0.25, axis=axis)


def poi_axis(x, y, axis=-1):
    x = np.moveaxis(x, axis, -1)[..., :, None]
    y = np.moveaxis(y, axis, -1)[..., None, :]
    return np.mean((x > y) + 0.5 * (x == y), axis=(-2, -1))


kw = dict(n_resamples=B, confidence_level=1 - 2 * TAIL, method="percentile")
for label, vals, seed in (("SAC critic_loss=mse", sac10, 1), ("DDPG tau=0.001", ddpg7, 2)):
    x = row(2, "Air-Water", label)
    check(close(x["success_iqm"], stats.trim_mean(vals, 0.25)), f"{label} IQM {x['success_iqm']} vs scipy")
    check(close(x["success_mean"], np.mean(vals)), f"{label} mean")
    res = stats.bootstrap((vals,), iqm_axis, random_state=np.random.default_rng(seed), **kw)
    for c, p in ((float(x["ci_lo"]), TAIL), (float(x["ci_hi"]), 1 - TAIL)):
        check(rank_ok(res.bootstrap_distribution, c, p), f"{label} IQM endpoint {c} at scipy rank != {p}")
    res = stats.bootstrap((vals,), np.mean, random_state=np.random.default_rng(seed + 10), **kw)
    for c, p in ((float(x["mean_ci_lo"]), TAIL), (float(x["mean_ci_hi"]), 1 - TAIL)):
        check(rank_ok(res.bootstrap_distribution, c, p), f"{label} mean endpoint {c} at scipy rank != {p}")
    print(f"{label}: mean {x['success_mean']} [{x['mean_ci_lo']}, {x['mean_ci_hi']}], scipy "
          f"[{res.confidence_interval.low:.4f}, {res.confidence_interval.high:.4f}]")
check(row(2, "Air-Water", "SAC critic_loss=mse")["seed_count_note"] == "10 seeds", "10 seeds: no warning")
n_wilson = 0
for p in per:
    k, n = int(p["successes"]), int(p["trials"])
    check(close(k, float(p["value"]) * n / 100), f"successes {p}")
    ci = stats.binomtest(k, n).proportion_ci(method="wilson")
    check(close(p["wilson_lo"], 100 * ci.low) and close(p["wilson_hi"], 100 * ci.high), f"Wilson {p} vs {ci}")
    n_wilson += 1
check(n_wilson == len(sac10) + len(ddpg7) + 20, f"{n_wilson} per-seed lines")
for (env, test, mx, my), x in imp.items():
    xs = [float(p["value"]) for p in per if p["env"] == env and p["test"] == test and p["method"] == mx]
    ys = [float(p["value"]) for p in per if p["env"] == env and p["test"] == test and p["method"] == my]
    u = stats.mannwhitneyu(xs, ys).statistic / (len(xs) * len(ys))
    check(close(x["p_improvement"], u, 1e-6), f"PoI {mx} > {my}: {x['p_improvement']} vs U/(nm) {u}")
xs = sac10
ys = ddpg7
res = stats.bootstrap((xs, ys), poi_axis, random_state=np.random.default_rng(5), **kw)
x = imp[("2", "Air-Water", "DDPG tau=0.001", "SAC critic_loss=mse")]
check(close(x["p_improvement"], 1 - poi_axis(xs, ys), 1e-6), "PoI of the swapped pair is 1 - P")
dist = 1 - res.bootstrap_distribution  # P(ddpg7 > sac10) = 1 - P(sac10 > ddpg7)
for c, p in ((float(x["ci_lo"]), TAIL), (float(x["ci_hi"]), 1 - TAIL)):
    check(rank_ok(dist, c, p), f"PoI endpoint {c} at scipy rank != {p}")
# Times: the mean over seeds.
t = [float(p["t_air_mean"]) for p in per if p["method"] == "SAC critic_loss=mse"]
check(np.allclose(t, np.round(t10, 4)), "per-seed t_air")
check(close(row(2, "Air-Water", "SAC critic_loss=mse")["t_air_mean"], np.mean(np.round(t10, 4))), "t_air mean")

# --- reproducible: the same inputs in another order give the same files -------------------------
out2 = os.path.join(OUT, "rep2")
os.makedirs(out2)
r = report("--seeds-csv", b, "--seeds-csv", a, "--causes", causes, "--out", out2)
check(r.returncode == 0, r.stderr)
for f in ("table2.csv", "table2_per_seed.csv", "table2_improvement.csv"):
    same = open(os.path.join(out, f)).read() == open(os.path.join(out2, f)).read()
    check(same, f"{f} independent of the input order")

# --- refusals --------------------------------------------------------------------------------
dup = os.path.join(OUT, "dup.csv")
write_csv(dup, [(2, "Air-Water", "DDPG", 3, 50, 10.0)])
r = report("--seeds-csv", a, "--seeds-csv", b, "--seeds-csv", dup, "--out", out)
check(r.returncode == 2, f"duplicate seed: rc {r.returncode}")
check("seed 3" in r.stderr and b + ":4" in r.stderr and dup + ":2" in r.stderr, f"both files named: {r.stderr}")
r = report("--seeds-csv", a, "--seeds-csv", a, "--out", out)
check(r.returncode == 2 and "given twice" in r.stderr, f"one CSV twice (LEE rows too): {r.stderr}")
bad = os.path.join(OUT, "bad.csv")
for text, needle in [("env,test,method,file,trials\n1,Air-Water,DDPG,x.h5,100\n", "missing column 'success_pct'"),
                     ("env,test,method,file,trials,success_pct\n1,Air-Water,DDPG,x.h5,100,abc\n",
                      "bad.csv:2: column 'success_pct': 'abc' is not a number"),
                     ("env,test,method,file,trials,success_pct\n1,Air-Water,DDPG,x.h5,100,33.33\n",
                      "is not a whole number of 100 trials")]:
    with open(bad, "w") as f:
        f.write(text)
    r = report("--seeds-csv", bad, "--out", out)
    check(r.returncode == 2 and needle in r.stderr, f"bad CSV: rc {r.returncode}, {r.stderr!r}, want {needle!r}")
r = report("--seeds-csv", a)
check(r.returncode == 2 and "--out" in r.stderr, f"--out needed: {r.stderr}")
r = report("--seeds-csv", a + ".missing", "--out", out)
check(r.returncode == 2 and "--seeds-csv " + a + ".missing: no such file" in r.stderr, f"missing CSV: {r.stderr}")
# The report must not overwrite its own input.
shutil.copy(a, os.path.join(out, "table2_per_seed.csv"))
r = report("--seeds-csv", os.path.join(out, "table2_per_seed.csv"), "--out", out)
check(r.returncode == 2, f"input as output: rc {r.returncode} {r.stderr}")

# --- the per-seed figures, one per env ------------------------------------------------------------
r = report("--seeds-csv", a, "--seeds-csv", b, "--out", out)
check(r.returncode == 0, r.stderr)
r = subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "scripts", "publish", "plot_figures.py"), out],
                   capture_output=True, text=True)
check(r.returncode == 0, f"plot_figures: {r.stderr}")
for env in (1, 2):
    for ext, magic in (("png", b"\x89PNG"), ("pdf", b"%PDF-")):
        p = os.path.join(out, "figures", f"fig_seeds_env{env}.{ext}")
        check(os.path.exists(p) and open(p, "rb").read(5).startswith(magic), f"{p}")

if failures:
    print(f"report_check: {len(failures)} failure(s)")
    sys.exit(1)
print("report_check: ok")
