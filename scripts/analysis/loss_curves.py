#!/usr/bin/python3
"""Critic loss and mean Q along training, runs of two or more groups side by side (issue 33:
bf16 against fp32 on the same seeds and streams).

  loss_curves.py --group LABEL=RUN_DIR [RUN_DIR ...] --group LABEL=... [--block 100]
                 --csv OUT.csv [--figure OUT.png]

Each RUN_DIR is a `huauv train --out` directory; its train.h5 gives /episodes/critic_loss and
/episodes/mean_q (per episode, the mean over the episode's updates; episodes without updates,
before agent.warmup and the greedy evaluation episodes, are left out). The CSV has one row per run and block of `--block` episodes:
group, run, first episode of the block, episodes with updates, mean critic loss, mean Q. It ends
with one summary row per group and block (run "all"): the median over its runs of the block
means, and their minimum and maximum. The figure has the critic loss (log scale) and mean Q,
one line per run, a colour per group; a label "ROW: NAME" puts its group in figure row ROW.
Example:
  scripts/analysis/loss_curves.py --group "DDPG fp32=OUT/train/ddpg_env1_fp32_s0" ... \\
      --group "DDPG bf16=OUT/train/ddpg_env1_bf16_s0" ... --csv loss.csv --figure loss.png
"""
import argparse
import csv
import os
import sys

import h5py
import numpy as np


def read_run(run_dir):
    path = os.path.join(run_dir, "train.h5")
    if not os.path.isfile(path):
        sys.exit(f"loss_curves: {path}: not found (give `huauv train --out` directories)")
    with h5py.File(path, "r") as f:
        e = f["episodes"]
        for k in ("critic_loss", "mean_q", "updates"):
            if k not in e:
                sys.exit(f"loss_curves: {path}: no /episodes/{k}")
        # /episodes/updates counts the run's updates so far: an episode's own are the difference
        # (0 before agent.warmup and in the greedy evaluation episodes).
        total = np.asarray(e["updates"][:], np.int64)
        own = np.diff(np.concatenate([[0], total]))
        return np.asarray(e["critic_loss"][:], float), np.asarray(e["mean_q"][:], float), own


def blocks(loss, q, updates, size):
    out = []
    for b in range(0, len(loss), size):
        m = updates[b:b + size] > 0
        n = int(m.sum())
        lm = float(loss[b:b + size][m].mean()) if n else float("nan")
        qm = float(q[b:b + size][m].mean()) if n else float("nan")
        out.append((b, n, lm, qm))
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--group", action="append", nargs="+", required=True, metavar="LABEL=RUN_DIR")
    ap.add_argument("--block", type=int, default=100)
    ap.add_argument("--csv", required=True)
    ap.add_argument("--figure")
    a = ap.parse_args()
    if a.block < 1:
        sys.exit("loss_curves: --block must be >= 1")
    groups = []
    for g in a.group:
        if "=" not in g[0]:
            sys.exit(f"loss_curves: --group {g[0]!r}: give LABEL=RUN_DIR [RUN_DIR ...]")
        label, first = g[0].split("=", 1)
        groups.append((label, [first] + g[1:]))
    rows, curves = [], []
    for label, runs in groups:
        per_run = []
        for r in runs:
            loss, q, upd = read_run(r)
            bl = blocks(loss, q, upd, a.block)
            per_run.append(bl)
            curves.append((label, r, loss, q, upd))
            rows += [[label, os.path.basename(os.path.normpath(r)), b, n, f"{lm:.6g}", f"{qm:.6g}"] for b, n, lm, qm in bl]
        for i in range(max(len(p) for p in per_run)):
            vals = [p[i] for p in per_run if i < len(p) and p[i][1] > 0]
            if not vals:
                continue
            lv, qv = np.array([v[2] for v in vals]), np.array([v[3] for v in vals])
            rows.append([label, "all", vals[0][0], len(vals),
                         f"{np.median(lv):.6g} [{lv.min():.6g}, {lv.max():.6g}]",
                         f"{np.median(qv):.6g} [{qv.min():.6g}, {qv.max():.6g}]"])
    tmp = a.csv + ".tmp"
    with open(tmp, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["group", "run", "first_episode", "episodes_with_updates", "critic_loss", "mean_q"])
        w.writerows(rows)
    os.replace(tmp, a.csv)
    if a.figure:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
        colours = ["tab:blue", "tab:red", "tab:green", "tab:orange", "tab:purple"]
        # "ROW: LABEL" puts a group in the figure row ROW (e.g. "DDPG: fp32", "DDPG: bf16").
        row_of = lambda lab: lab.split(": ", 1)[0] if ": " in lab else ""
        row_names = list(dict.fromkeys(row_of(lab) for lab, _ in groups))
        fig, ax = plt.subplots(len(row_names), 2, figsize=(11, 3.6 * len(row_names)), squeeze=False)
        for gi, (label, _) in enumerate(groups):
            axr = ax[row_names.index(row_of(label))]
            first = True
            for lab, r, loss, q, upd in curves:
                if lab != label:
                    continue
                m = upd > 0
                ep = np.arange(len(loss))[m]
                kw = dict(color=colours[gi % len(colours)], lw=0.7, alpha=0.75, label=label if first else None)
                axr[0].plot(ep, loss[m], **kw)
                axr[1].plot(ep, q[m], **kw)
                first = False
        for axr in ax:
            axr[0].set_yscale("log")
            axr[0].set_ylabel("critic loss (episode mean)")
            axr[1].set_ylabel("mean Q (episode mean)")
            for x in axr:
                x.set_xlabel("episode")
                x.legend()
        fig.tight_layout()
        tmpf = a.figure + ".tmp.png"
        fig.savefig(tmpf, dpi=110)
        os.replace(tmpf, a.figure)
    print(f"wrote {a.csv}" + (f" and {a.figure}" if a.figure else ""))


if __name__ == "__main__":
    main()
