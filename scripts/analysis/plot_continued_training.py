#!/usr/bin/python3
"""Success and SAC temperature along the test trials of evaluations run with the authors' test
protocol (`eval.continue_training: true`), where the networks keep training during the test.

  RUN_DIR/eval/env<e>_<air_water|water_air>_<method>_s<k>.h5   `huauv eval` files; those whose
                                                              `policy` attribute is
                                                              continued_training are plotted

writes RUN_DIR/figures/continued_training.png and .pdf: one column per env and direction; the
top row is the success rate over a moving window of 10 trials for every method and seed, the
bottom row the SAC temperature alpha after each trial (it restarts at 1, as in the authors'
scripts). Trials 0, 10, 20, ... act deterministically and do not train (the authors'
`ep % 10 == 0` episodes).
Example:
  scripts/analysis/plot_continued_training.py out/continued
"""
import argparse
import glob
import os
import re
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

NAME = re.compile(r"env(\d)_(air_water|water_air)_(ddpg|sac|td3)_s(\d+)\.h5$")
PANELS = [(1, "air_water"), (1, "water_air"), (2, "air_water"), (2, "water_air")]
COLOURS = {"ddpg": "tab:blue", "sac": "tab:red", "td3": "tab:green"}
STYLES = ["-", "--", ":", "-."]
WINDOW = 10


def moving_success(success):
    out = np.full(len(success), np.nan)
    for i in range(WINDOW - 1, len(success)):
        out[i] = 100.0 * success[i - WINDOW + 1:i + 1].mean()
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run_dir")
    args = ap.parse_args()
    files = sorted(glob.glob(os.path.join(args.run_dir, "eval", "*.h5")))
    runs = []
    for path in files:
        m = NAME.search(os.path.basename(path))
        if not m:
            continue
        with h5py.File(path, "r") as f:
            if f.attrs.get("policy", b"") not in ("continued_training", b"continued_training"):
                continue
            if "alpha" not in f["eval"]:
                sys.exit(f"{path}: no /eval/alpha column; rerun it with this huauv")
            runs.append(dict(env=int(m.group(1)), direction=m.group(2), method=m.group(3), seed=int(m.group(4)),
                             success=f["eval/success"][:].astype(float), alpha=f["eval/alpha"][:]))
    if not runs:
        sys.exit(f"{args.run_dir}/eval: no continued_training evaluation files")

    fig, axes = plt.subplots(2, 4, figsize=(16, 6.5), sharex=True, gridspec_kw=dict(height_ratios=[2, 1]))
    for col, (env, direction) in enumerate(PANELS):
        top, bottom = axes[0, col], axes[1, col]
        for r in (r for r in runs if r["env"] == env and r["direction"] == direction):
            style = STYLES[r["seed"] % len(STYLES)]
            label = f"{r['method'].upper()} seed {r['seed']} ({r['success'].mean() * 100:.0f} %)"
            x = np.arange(len(r["success"]))
            top.plot(x, moving_success(r["success"]), style, color=COLOURS[r["method"]], label=label)
            if r["method"] == "sac":
                bottom.plot(x, r["alpha"], style, color=COLOURS["sac"], label=f"seed {r['seed']}")
        arrow = "air → water" if direction == "air_water" else "water → air"
        top.set_title(f"env {env}, {arrow}")
        top.set_ylim(-3, 103)
        top.grid(alpha=0.3)
        if top.lines:
            top.legend(fontsize=7, loc="lower right")
        bottom.set_yscale("log")
        bottom.grid(alpha=0.3)
        bottom.set_xlabel("test trial")
        if col == 0:
            top.set_ylabel(f"success over the last {WINDOW} trials (%)")
            bottom.set_ylabel("SAC α after the trial")
    fig.suptitle("The authors' test protocol: the networks keep training during the 100 test trials "
                 "(trials 0, 10, 20, … deterministic)")
    fig.tight_layout()
    out_dir = os.path.join(args.run_dir, "figures")
    os.makedirs(out_dir, exist_ok=True)
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out_dir, f"continued_training.{ext}"), dpi=120)
    print(f"wrote {out_dir}/continued_training.png and .pdf ({len(runs)} evaluation files)")


if __name__ == "__main__":
    main()
