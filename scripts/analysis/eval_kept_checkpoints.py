#!/usr/bin/python3
"""Evaluates every checkpoint a training run kept (train.keep_checkpoints_every) on both test
directions of its scenario, and summarises the success rate along training.

  TRAIN_DIR/config.yaml            the run's resolved config: its scenario's named tests
                                   air_water and water_air, flown with `huauv eval --test` (a
                                   config written before named tests: start -> target, and the
                                   reverse); or --config, e.g. the experiment config
                                   the run was trained from (`scenario: env1`: its named tests)
  TRAIN_DIR/checkpoints/ep*.bin    the kept checkpoints

writes, into --out (default TRAIN_DIR/kept_eval):
  epNNNNN_<air_water|water_air>.h5  one `huauv eval` file per checkpoint and direction
  kept_checkpoints.csv              episode, direction, success %, t_air and t_under mean and std
  kept_checkpoints.png / .pdf       success % against the training episode

With --mirror it evaluates the mirror image of the two tests instead (y -> -y of start and
target; the tank, risers, start pose and vehicle are symmetric under it, see
results/sensitivity.md, "Mirror test"), into epNNNNN_<direction>_mirror.h5,
kept_checkpoints_mirror.csv and kept_checkpoints_mirror.png / .pdf.

--last N evaluates only the last N kept checkpoints.

Resumable: an eval file that is complete with the requested trials is not run again.
Example:
  scripts/analysis/eval_kept_checkpoints.py out/kept/sac_env1_s0 --paper 72 75
"""
import argparse
import csv
import os
import subprocess
import sys

import h5py
import numpy as np
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def read_object(_, o):
    """Reads an object's attributes and data (visititems: returns None, or the walk stops)."""
    for k in o.attrs:
        o.attrs[k]
    if isinstance(o, h5py.Dataset):
        o[()]


def complete(path, trials):
    """A finished eval of `trials` trials whose every attribute and dataset reads (a damaged file
    fails a checksum and is made again)."""
    try:
        with h5py.File(path, "r") as f:
            if int(f.attrs["complete"]) != 1 or int(f.attrs["trials_completed"]) != trials:
                return False
            read_object("/", f)  # damaged bytes fail a checksum: the file is made again
            f.visititems(read_object)
            return True
    except (OSError, KeyError, ValueError, RuntimeError):  # h5py: RuntimeError for some HDF5 errors
        return False


def direction_name(start):
    return "air_water" if start[2] > 0 else "water_air"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("train_dir")
    ap.add_argument("--out", help="output directory (default TRAIN_DIR/kept_eval)")
    ap.add_argument("--trials", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1000, help="trial i uses seed S + i (Table II: 1000)")
    ap.add_argument("--config", help="config to evaluate with (default TRAIN_DIR/config.yaml)")
    ap.add_argument("--paper", type=float, nargs=2, metavar=("A2W", "W2A"),
                    help="the paper's success %% for air->water and water->air, drawn as lines")
    ap.add_argument("--last", type=int, metavar="N", help="only the last N kept checkpoints")
    ap.add_argument("--mirror", action="store_true", help="evaluate the tests reflected in y (y -> -y)")
    ap.add_argument("--bin", default=os.environ.get("HUAUV_BIN", os.path.join(ROOT, "build", "apps", "huauv")))
    a = ap.parse_args()

    ckpt_dir = os.path.join(a.train_dir, "checkpoints")
    if not os.path.isdir(ckpt_dir):
        sys.exit(f"eval_kept_checkpoints: {ckpt_dir} does not exist (train with --keep-checkpoints-every N, or train.keep_checkpoints_every: N)")
    kept = sorted(n for n in os.listdir(ckpt_dir) if n.startswith("ep") and n.endswith(".bin"))
    if not kept:
        sys.exit(f"eval_kept_checkpoints: no ep*.bin in {ckpt_dir}")
    if a.last is not None:
        if a.last < 1:
            print(f"eval_kept_checkpoints: --last {a.last}: must be at least 1", file=sys.stderr)
            sys.exit(2)
        kept = kept[-a.last:]
    config = a.config or os.path.join(a.train_dir, "config.yaml")
    with open(config) as f:
        scen = yaml.safe_load(f)["scenario"]
    if isinstance(scen, str):  # an experiment config naming a built-in scenario, which has both named tests
        if a.mirror:
            print(f"eval_kept_checkpoints: --mirror needs a resolved config (its poses); {config} names scenario {scen}",
                  file=sys.stderr)
            sys.exit(2)
        tests = {"air_water": None, "water_air": None}
        pairs = [(d, None, None) for d in tests]
    else:
        tests = scen.get("tests") or {}
        if "air_water" in tests and "water_air" in tests:
            pairs = [(d, tests[d]["start"], tests[d]["target"]) for d in ("air_water", "water_air")]
        else:  # a config.yaml of a run trained before scenarios had named tests
            start, target = scen["start"], scen["target"]
            pairs = [(direction_name(s), s, t) for s, t in ((start, target), (target, start))]
    if a.mirror:
        pairs = [(d, *([p[0], 0.0 - p[1], p[2]] for p in (s, t))) for d, s, t in pairs]
    suffix = "_mirror" if a.mirror else ""
    out = a.out or os.path.join(a.train_dir, "kept_eval")
    os.makedirs(out, exist_ok=True)

    rows = []
    ran = 0
    for name in kept:
        episode = int(name[2:-4])
        for d, s, t in pairs:
            h5 = os.path.join(out, f"ep{episode:05d}_{d}{suffix}.h5")
            if not complete(h5, a.trials):
                # The named test when there is one; the mirror image has no name.
                where = ["--test", d] if tests and not a.mirror else \
                    ["--start", ",".join(map(str, s)), "--target", ",".join(map(str, t))]
                cmd = [a.bin, "eval", config, "--checkpoint", os.path.join(ckpt_dir, name), "--trials", str(a.trials),
                       "--seed", str(a.seed), *where, "--no-trajectories", "--out", h5]
                r = subprocess.run(cmd, capture_output=True, text=True)
                if r.returncode != 0:
                    sys.exit(f"eval_kept_checkpoints: {' '.join(cmd)} failed ({r.returncode}):\n{r.stdout}{r.stderr}")
                ran += 1
            with h5py.File(h5, "r") as f:
                g = f["eval"]
                ta, tu = g["t_air"][:], g["t_under"][:]
                rows.append(dict(episode=episode, direction=d, trials=len(ta), success_pct=float(np.mean(g["success"][:]) * 100),
                                 t_air_mean=ta.mean(), t_air_std=ta.std(), t_under_mean=tu.mean(), t_under_std=tu.std()))
            print(f"ep {episode:5d} {d:9s} success {rows[-1]['success_pct']:5.1f} %", flush=True)

    csv_path = os.path.join(out, f"kept_checkpoints{suffix}.csv")
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.2f}" if isinstance(v, float) else v) for k, v in r.items()})

    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, ax = plt.subplots(figsize=(7, 3.6))
    for i, d in enumerate(["air_water", "water_air"]):
        ep = [r["episode"] for r in rows if r["direction"] == d]
        sp = [r["success_pct"] for r in rows if r["direction"] == d]
        label = d.replace("_", " \u2192 ")
        ax.plot(ep, sp, marker="o", ms=3, color=f"C{i}", label=f"{label} (ours)")
        if a.paper:
            ax.axhline(a.paper[i], color=f"C{i}", ls="--", lw=1, label=f"{label} (paper)")
    ax.set_xlabel("training episode of the checkpoint")
    ax.set_ylabel(f"success over {a.trials} trials (%)")
    ax.set_ylim(-3, 103)
    what = "mirror-image Table II test (y \u2192 \u2212y)" if a.mirror else "Table II test"
    ax.set_title(f"{os.path.basename(os.path.normpath(a.train_dir))}: {what} along training", fontsize=10)
    ax.legend(fontsize=8, loc="best")
    ax.grid(alpha=0.3)
    fig.tight_layout()
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"kept_checkpoints{suffix}.{ext}"), dpi=150)
    print(f"wrote {csv_path} and kept_checkpoints{suffix}.png/.pdf ({ran} evaluations run, {len(rows) - ran} reused)")


if __name__ == "__main__":
    main()
