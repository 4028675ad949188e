#!/usr/bin/python3
"""CTest: lib/common/fewseed_stats against scipy.stats (Debian's python3-scipy).

Usage: fewseed_stats_check.py BUILD/tests/fewseed_stats_dump

Deterministic definitions (trimmed mean, Wilson, Mann-Whitney U, quantiles) must agree to
rounding. The bootstrap intervals come from two different random streams (the project's
xoshiro256** and numpy's PCG64), so they are compared within Monte-Carlo tolerance: a C++
endpoint meant to be the p-quantile of its B1 replicates must sit at rank p of scipy's B2
replicates, up to 5 standard deviations of sqrt(p (1-p) (1/B1 + 1/B2)) (the quantile error
of the C++ side plus the empirical-cdf error of scipy's, both binomial). Both sides are seeded,
so the test is deterministic; the same check on scipy's *basic* interval shows it can fail.
"""
import json
import subprocess
import sys

import numpy as np
from scipy import special, stats

DUMP = sys.argv[1]
failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL:", what)


def ask(requests):
    """One answer per request line from the C++ helper."""
    text = "\n".join(requests) + "\n"
    out = subprocess.run([DUMP], input=text, capture_output=True, text=True)
    if out.returncode != 0:
        sys.exit(f"fewseed_stats_dump failed ({out.returncode}): {out.stderr}")
    answers = [json.loads(line)["result"] for line in out.stdout.splitlines()]
    assert len(answers) == len(requests), (len(answers), len(requests))
    return answers


def fmt(values):
    return " ".join(repr(float(v)) for v in values)


rng = np.random.default_rng(20211206)  # fixed: the check is deterministic

# --- trimmed mean / IQM: scipy.stats.trim_mean(x, 0.25), which is rliable's aggregate_iqm --------
samples = []
for n in range(1, 41):
    samples.append(rng.normal(50, 30, n))
    samples.append(rng.integers(0, 6, n).astype(float) * 20)  # many ties, like k/100 success rates
reqs = [f"iqm {fmt(x)}" for x in samples] + [f"trim 0.1 {fmt(x)}" for x in samples]
got = ask(reqs)
for x, g in zip(samples, got[: len(samples)]):
    ref = stats.trim_mean(x, 0.25)
    check(abs(g - ref) <= 1e-12 * max(1.0, abs(ref)), f"iqm n={len(x)}: {g} vs trim_mean {ref}")
for x, g in zip(samples, got[len(samples):]):
    ref = stats.trim_mean(x, 0.1)
    check(abs(g - ref) <= 1e-12 * max(1.0, abs(ref)), f"trim 0.1 n={len(x)}: {g} vs {ref}")

# --- the fractional IQM: 2 * integral of the empirical quantile function over [1/4, 3/4] -------
def iqm_fractional(x):
    s = np.sort(x)
    n = len(s)
    edges = np.arange(n + 1) / n
    w = np.clip(np.minimum(edges[1:], 0.75) - np.maximum(edges[:-1], 0.25), 0, None)
    return float(np.sum(w * s) / 0.5)

got = ask([f"iqm_frac {fmt(x)}" for x in samples])
for x, g in zip(samples, got):
    ref = iqm_fractional(x)
    check(abs(g - ref) <= 1e-12 * max(1.0, abs(ref)), f"iqm_frac n={len(x)}: {g} vs {ref}")
    if len(x) % 4 == 0:
        check(abs(g - stats.trim_mean(x, 0.25)) <= 1e-12 * max(1.0, abs(g)), f"iqm_frac = iqm at n={len(x)}")

# --- quantiles (numpy's default linear) and the normal quantile (scipy.special.ndtri) ----------
qs = [0.0, 0.025, 0.1, 0.5, 0.77, 0.975, 1.0]
qsamples = [rng.normal(0, 1, n) for n in (1, 2, 3, 7, 50, 1001)]
reqs = [f"quantile {q} {fmt(x)}" for x in qsamples for q in qs]
for (x, q), g in zip([(x, q) for x in qsamples for q in qs], ask(reqs)):
    ref = np.percentile(x, 100 * q)
    check(abs(g - ref) <= 1e-13, f"quantile n={len(x)} p={q}: {g} vs {ref}")
ps = [1e-300, 1e-12, 1e-4, 0.01, 0.02425, 0.025, 0.3, 0.5, 0.8, 0.95, 0.975, 0.995, 1 - 1e-9]
for p, g in zip(ps, ask([f"ndtri {p!r}" for p in ps])):
    ref = special.ndtri(p)
    check(abs(g - ref) <= 4e-15 * max(1.0, abs(ref)), f"ndtri({p}): {g!r} vs {ref!r}")

# --- Wilson: scipy.stats.binomtest(k, n).proportion_ci(method='wilson') ------------------------
cases = [(k, n, c) for n in (1, 2, 5, 10, 37, 100, 1000) for k in sorted({0, 1, n // 3, n // 2, n - 1, n})
         for c in (0.9, 0.95, 0.99)]
for (k, n, c), g in zip(cases, ask([f"wilson {k} {n} {c}" for k, n, c in cases])):
    ci = stats.binomtest(k, n).proportion_ci(confidence_level=c, method="wilson")
    check(abs(g[0] - ci.low) <= 1e-14 and abs(g[1] - ci.high) <= 1e-14,
          f"wilson {k}/{n} @{c}: {g} vs [{ci.low}, {ci.high}]")

# --- probability of improvement: mannwhitneyu(x, y).statistic / (n m) --------------------------
pairs = []
for n, m in [(1, 1), (2, 3), (3, 3), (4, 7), (10, 10), (25, 13)]:
    pairs.append((rng.normal(0, 1, n), rng.normal(0.3, 1, m)))
    pairs.append((rng.integers(0, 4, n).astype(float), rng.integers(0, 4, m).astype(float)))  # ties
for (x, y), g in zip(pairs, ask([f"poi {len(x)} {fmt(x)} {fmt(y)}" for x, y in pairs])):
    u = stats.mannwhitneyu(x, y, alternative="greater").statistic
    ref = u / (len(x) * len(y))
    check(abs(g - ref) <= 1e-14, f"poi n={len(x)} m={len(y)}: {g} vs U/(nm) = {ref}")

# --- bootstrap percentile intervals vs scipy.stats.bootstrap(method='percentile') --------------
B = 50000
TAIL = 0.025


def rank_ok(dist, c, p, b1, b2):
    """Whether c is the p-quantile of the replicates `dist`, within 5 Monte-Carlo sd.
    With ties (a discrete statistic) c may be any point whose cdf jump straddles p."""
    tol = 5 * np.sqrt(p * (1 - p) * (1 / b1 + 1 / b2))
    below, at_or_below = np.mean(dist < c), np.mean(dist <= c)
    return below <= p + tol and at_or_below >= p - tol, (below, at_or_below, tol)


def check_interval(name, got, res):
    dist = res.bootstrap_distribution
    for c, p in ((got[0], TAIL), (got[1], 1 - TAIL)):
        ok, info = rank_ok(dist, c, p, B, dist.size)
        check(ok, f"{name}: C++ endpoint {c} has scipy rank {info[:2]} not {p} +- {info[2]:.4f}")
    ranks = [f"{np.mean(dist <= c):.4f}" for c in got]
    print(f"{name}: C++ [{got[0]:.5g}, {got[1]:.5g}] (scipy ranks {', '.join(ranks)})  scipy "
          f"[{res.confidence_interval.low:.5g}, {res.confidence_interval.high:.5g}]")


def iqm_axis(s, axis=-1):
    return stats.trim_mean(s, 0.25, axis=axis)


def poi_axis(x, y, axis=-1):
    x = np.moveaxis(x, axis, -1)[..., :, None]
    y = np.moveaxis(y, axis, -1)[..., None, :]
    return np.mean((x > y) + 0.5 * (x == y), axis=(-2, -1))


# Skewed seeds (lognormal), large enough that the percentile and basic intervals differ clearly.
x30 = rng.lognormal(3.0, 0.8, 30)
xs20 = rng.integers(0, 101, 20).astype(float)  # success percentages with ties
y20 = rng.integers(0, 101, 20).astype(float) + 15
got = ask([f"boot_mean 7 {B} {fmt(x30)}", f"boot_iqm 7 {B} {fmt(x30)}", f"boot_iqm 7 {B} {fmt(xs20)}",
           f"boot_poi 7 {B} 20 {fmt(xs20)} {fmt(y20)}", f"summary 7 {B} {fmt(x30)}"])
kw = dict(n_resamples=B, confidence_level=1 - 2 * TAIL, method="percentile")
res_mean = stats.bootstrap((x30,), np.mean, random_state=np.random.default_rng(1), **kw)
check_interval("bootstrap mean, 30 lognormal seeds", got[0], res_mean)
res_iqm = stats.bootstrap((x30,), iqm_axis, random_state=np.random.default_rng(2), **kw)
check_interval("bootstrap IQM, 30 lognormal seeds", got[1], res_iqm)
res_iqm20 = stats.bootstrap((xs20,), iqm_axis, random_state=np.random.default_rng(3), **kw)
check_interval("bootstrap IQM, 20 tied seeds", got[2], res_iqm20)
res_poi = stats.bootstrap((xs20, y20), poi_axis, random_state=np.random.default_rng(4), **kw)
check_interval("bootstrap P(X > Y), 20 vs 20 seeds", got[3], res_poi)
# The summary's intervals are the single-statistic ones on the same resampling seed, bit for bit.
summary = got[4]
check(summary["mean_ci"] == got[0] and summary["iqm_ci"] == got[1], "summary intervals = bootstrap_interval's")
check(summary["iqm"] == stats.trim_mean(x30, 0.25) and abs(summary["mean"] - np.mean(x30)) < 1e-12,
      "summary mean / IQM")

# Power: scipy's basic interval (2 theta - percentiles) on the same skewed data must fail the
# rank check, or the tolerance would be too loose to tell the methods apart.
res_basic = stats.bootstrap((x30,), np.mean, random_state=np.random.default_rng(1), **{**kw, "method": "basic"})
basic = [res_basic.confidence_interval.low, res_basic.confidence_interval.high]
ok, info = rank_ok(res_mean.bootstrap_distribution, basic[0], TAIL, B, B)
print(f"basic interval [{basic[0]:.5g}, {basic[1]:.5g}]: lower end at scipy rank {info[1]:.4f} "
      f"(percentile wants {TAIL} +- {info[2]:.4f})")
check(not ok, f"the rank check tells a basic interval {basic} from a percentile one")

# Determinism: the same request twice gives the same bits; another seed gives other bits.
again = ask([f"boot_mean 7 {B} {fmt(x30)}", f"boot_mean 8 {B} {fmt(x30)}"])
check(again[0] == got[0], "same resampling seed, same interval")
check(again[1] != got[0], "another resampling seed, another interval")

if failures:
    sys.exit(f"{len(failures)} check(s) failed")
print("fewseed_stats_check: all checks passed")
