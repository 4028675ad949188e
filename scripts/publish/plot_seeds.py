#!/usr/bin/python3
"""Per-seed figure: for each row (e.g. a Table II test), every seed's value as a dot per method,
with our 95 % interval and the paper's value marked (docs/statistics.md).

Input CSV, one line per (row, method, seed):
  row, method, seed, value   required
  paper                      optional: the paper's value for (row, method); empty if none
  ci_lo, ci_hi               optional: our interval for (row, method), e.g. from `huauv report`
                             (lib/common/fewseed_stats). Where absent, the script computes the
                             same definition, a percentile bootstrap of the mean over seeds
                             (50000 resamples, numpy seed 0); its endpoints then differ from the
                             C++ ones by Monte-Carlo error only.
  estimate, interval_kind    optional: the point the interval belongs to and what it is (`huauv
                             report`: the IQM from 4 seeds up, else the mean; "IQM", "mean",
                             "Wilson"); where absent, the mean of the seeds
Other columns are ignored (table2_per_seed.csv of `huauv report` has more).
Writes OUT.png and OUT.pdf (OUT defaults to the CSV path without .csv); with --group COL, one
figure per value V of column COL, OUT_V.png and OUT_V.pdf (e.g. --group env: one per env).

Usage: plot_seeds.py SEEDS.csv [--out OUT] [--group COL] [--ylabel TEXT] [--title TEXT]
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

REQUIRED = ("row", "method", "seed", "value")
RESAMPLES = 50000
MIN_SEEDS_FOR_BOOTSTRAP = 4  # lib/common/fewseed_stats.hpp kMinSeedsForBootstrap


class InputError(Exception):
    pass


def _number(text, path, line, col, allow_empty=False):
    text = (text or "").strip()
    if text == "" and allow_empty:
        return None
    try:
        v = float(text)
    except ValueError:
        raise InputError(f"{path}:{line}: column '{col}': '{text}' is not a number") from None
    if not math.isfinite(v):
        raise InputError(f"{path}:{line}: column '{col}': '{text}' is not finite")
    return v


def read_csv(path):
    """Rows of the CSV as dicts with typed values; raises InputError naming file, line, column."""
    with open(path, newline="") as f:
        reader = csv.DictReader(f)
        cols = [c.strip() for c in (reader.fieldnames or [])]
        missing = [c for c in REQUIRED if c not in cols]
        if missing:
            raise InputError(f"{path}: missing column(s) {', '.join(missing)} (have: {', '.join(cols)})")
        has_ci = "ci_lo" in cols and "ci_hi" in cols
        out = []
        for i, rec in enumerate(reader, start=2):
            rec = {k.strip(): v for k, v in rec.items() if k is not None}
            out.append({
                "fields": rec,
                "estimate": _number(rec.get("estimate"), path, i, "estimate", allow_empty=True),
                "interval_kind": (rec.get("interval_kind") or "").strip(),
                "row": rec["row"].strip(),
                "method": rec["method"].strip(),
                "seed": rec["seed"].strip(),
                "value": _number(rec["value"], path, i, "value"),
                "paper": _number(rec.get("paper"), path, i, "paper", allow_empty=True),
                "ci_lo": _number(rec.get("ci_lo"), path, i, "ci_lo", allow_empty=True) if has_ci else None,
                "ci_hi": _number(rec.get("ci_hi"), path, i, "ci_hi", allow_empty=True) if has_ci else None,
            })
    if not out:
        raise InputError(f"{path}: no data lines")
    return out


def bootstrap_mean_interval(values, resamples=RESAMPLES, seed=0, confidence=0.95):
    """Percentile bootstrap interval of the mean (numpy's linear percentile, as scipy's)."""
    x = np.asarray(values, dtype=float)
    rng = np.random.default_rng(seed)
    means = x[rng.integers(0, len(x), (resamples, len(x)))].mean(axis=1)
    tail = 50 * (1 - confidence)
    return tuple(np.percentile(means, [tail, 100 - tail]))


def _ordered(items):
    seen = []
    for it in items:
        if it not in seen:
            seen.append(it)
    return seen


def plot_seeds(records, out, ylabel="value", title=None):
    """Draws the figure from read_csv's records; returns the two paths written."""
    rows = _ordered(r["row"] for r in records)
    methods = _ordered(r["method"] for r in records)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    ncols = min(3, len(rows))
    nrows = math.ceil(len(rows) / ncols)
    fig, axes = plt.subplots(nrows, ncols, figsize=(3.6 * ncols, 3.2 * nrows), squeeze=False)
    computed = False
    legend = {}  # label -> first artist drawn with it, for one legend over all panels
    for k, row in enumerate(rows):
        ax = axes[k // ncols][k % ncols]
        for j, method in enumerate(methods):
            recs = [r for r in records if r["row"] == row and r["method"] == method]
            if not recs:
                continue
            vals = np.array([r["value"] for r in recs])
            color = colors[j % len(colors)]
            # Deterministic spread of the seeds around the method's position.
            jitter = np.linspace(-0.15, 0.15, len(vals)) if len(vals) > 1 else np.zeros(1)
            legend.setdefault("seed", ax.scatter(j + jitter, vals, s=18, color=color, alpha=0.8, zorder=3))
            lo = next((r["ci_lo"] for r in recs if r["ci_lo"] is not None), None)
            hi = next((r["ci_hi"] for r in recs if r["ci_hi"] is not None), None)
            if (lo is None or hi is None) and len(vals) >= 2:
                lo, hi = bootstrap_mean_interval(vals)
                computed = True
            if lo is not None and hi is not None:
                est = next((r["estimate"] for r in recs if r["estimate"] is not None), None)
                kind = next((r["interval_kind"] for r in recs if r["interval_kind"]), "")
                center = vals.mean() if est is None else est
                # A percentile interval need not contain its point; the bar still spans [lo, hi].
                bar = ax.errorbar([j + 0.3], [center], yerr=[[max(0.0, center - lo)], [max(0.0, hi - center)]],
                                  fmt="o", color="black", ms=4, capsize=4, lw=1.2, zorder=4)
                if est is None:
                    legend.setdefault("mean, our 95 % CI", bar)
                else:
                    legend.setdefault("our estimate and 95 % interval", bar)
                if kind:
                    ax.annotate(kind, (j + 0.3, hi), textcoords="offset points", xytext=(0, 3), ha="center", fontsize=6)
            paper = next((r["paper"] for r in recs if r["paper"] is not None), None)
            if paper is not None:
                line, = ax.plot([j - 0.3, j + 0.45], [paper, paper], color="red", lw=1.5, zorder=5)
                legend.setdefault("paper", line)
        # The seed count under each method; "few" below the bootstrap threshold.
        counts = [sum(1 for r in records if r["row"] == row and r["method"] == m) for m in methods]
        ax.set_xticks(range(len(methods)))
        ax.set_xticklabels([f"{m}\nn={c}" + (" (few)" if 0 < c < MIN_SEEDS_FOR_BOOTSTRAP else "")
                            for m, c in zip(methods, counts)], fontsize=8)
        ax.set_xlim(-0.6, len(methods) - 0.4)
        ax.set_title(row, fontsize=9)
        ax.set_ylabel(ylabel, fontsize=8)
        ax.grid(axis="y", alpha=0.3)
    for k in range(len(rows), nrows * ncols):
        axes[k // ncols][k % ncols].axis("off")
    labels = list(legend)
    if computed:  # at least one interval was not given in the CSV
        labels = [lab.replace("our 95 % CI", "95 % bootstrap CI") for lab in labels]
    handles = list(legend.values())
    fig.legend(handles, labels, loc="lower center", ncol=len(labels), fontsize=8, frameon=False)
    if title:
        fig.suptitle(title, fontsize=10)
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    paths = []
    for ext in ("png", "pdf"):
        paths.append(f"{out}.{ext}")
        # No creation date in the PDF, so that regenerating the same table gives the same files.
        fig.savefig(paths[-1], dpi=130, bbox_inches="tight", metadata={"CreationDate": None} if ext == "pdf" else None)
    plt.close(fig)
    return paths


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("csv", help="per-seed CSV (row, method, seed, value[, paper, ci_lo, ci_hi])")
    ap.add_argument("--out", help="output path without extension (default: the CSV's)")
    ap.add_argument("--group", help="one figure per value of this column, OUT_<value>.png/.pdf")
    ap.add_argument("--ylabel", default="value")
    ap.add_argument("--title")
    args = ap.parse_args(argv)
    try:
        records = read_csv(args.csv)
        groups = group_records(records, args.group, args.csv) if args.group else {None: records}
    except (InputError, OSError) as e:
        print(f"plot_seeds: {e}", file=sys.stderr)
        return 2
    out = args.out or os.path.splitext(args.csv)[0]
    for value, recs in groups.items():
        title = args.title if value is None else f"{args.title or args.group} {value}"
        for p in plot_seeds(recs, out if value is None else f"{out}_{value}", ylabel=args.ylabel, title=title):
            print(f"wrote {p}")
    return 0


def group_records(records, column, path):
    """Records split by the value of `column`, in first-seen order; InputError if it is missing."""
    if column not in records[0]["fields"]:
        raise InputError(f"{path}: no column '{column}' to group by")
    groups = {}
    for r in records:
        value = r["fields"][column].strip()
        if not value or not all(c.isalnum() or c in "-_." for c in value):
            raise InputError(f"{path}: column '{column}': '{value}' cannot name a file")
        groups.setdefault(value, []).append(r)
    return groups


if __name__ == "__main__":
    sys.exit(main())
