#!/usr/bin/python3
"""Splits the training episodes of train.h5 files into their flight segments, by medium, and
reports how often each kind of segment reached its target.

A training episode flies to one target after another (docs/model.md §5): segment k of an episode flies
to its (k+1)-th target, and an episode with n arrivals has flown n segments to the end and
ended inside segment n (collision or time-out). The targets alternate between water and air,
the first in water on even episodes and in air on odd ones (NavEnv::reset_training, tested in
NavEnv.TrainingTargetsAlternateMedium). Segment 0 starts at the start pose in air. Segment k > 0
starts where the previous target was, unless task.teleport_on_arrival sends the vehicle back to
the start pose. So the kinds are
  start->water, start->air       segment 0, or any segment after a teleport
  water->air, air->water         later segments, flown on from the previous target
Water->air segments are the training experience of the Table II water->air test, and
start->water that of the air->water one.

Usage:
  scripts/analysis/training_segments.py TRAIN_DIR_OR_H5 ... [--block 500] [--episodes train|eval|all]
"""
import argparse
import os
import sys

os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")  # read files that a live run is writing
import h5py
import numpy as np
import yaml

KINDS = ("start->water", "start->air", "water->air", "air->water")
CAUSES = ("none", "range", "floor", "ceiling", "contact")  # lib/env/nav_env.hpp CollisionCause


def segment_counts(episode, arrivals, collision, cause, teleport):
    """Per kind: segments started, segments that arrived, and how the unfinished last ones ended."""
    started = {k: 0 for k in KINDS}
    arrived = {k: 0 for k in KINDS}
    ended = {k: {c: 0 for c in ("timeout",) + CAUSES[1:]} for k in KINDS}
    for e, n, col, cc in zip(episode, arrivals, collision, cause):
        for k in range(int(n) + 1):
            water = (int(e) + k) % 2 == 0
            if k == 0 or teleport:
                kind = "start->water" if water else "start->air"
            else:
                kind = "air->water" if water else "water->air"
            started[kind] += 1
            if k < n:
                arrived[kind] += 1
            else:
                ended[kind]["timeout" if not col else CAUSES[int(cc)]] += 1
    return started, arrived, ended


def load(path):
    if os.path.isdir(path):
        path = os.path.join(path, "train.h5")
    try:
        with h5py.File(path, "r") as f:
            if f.attrs.get("kind", b"") not in (b"train", "train"):
                sys.exit(f"training_segments: {path} is not a training file (kind {f.attrs.get('kind')!r})")
            e = f["episodes"]
            cols = {c: e[c][:] for c in ("episode", "arrivals", "collision", "collision_cause", "eval")}
            cfg = yaml.safe_load(f.attrs["config"]) or {}
    except (OSError, KeyError, ValueError, RuntimeError) as err:  # not HDF5, truncated, or damaged
        print(f"training_segments: {path}: cannot read ({err})", file=sys.stderr)
        sys.exit(2)
    teleport = bool((cfg.get("task") or {}).get("teleport_on_arrival", False))
    return path, cols, teleport


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="training directories or their train.h5 files")
    ap.add_argument("--block", type=int, default=500, help="episodes per row (default 500)")
    ap.add_argument("--episodes", choices=("train", "eval", "all"), default="train",
                    help="the exploring episodes (default), the deterministic every-10th ones, or both")
    a = ap.parse_args()
    if a.block <= 0:
        sys.exit("training_segments: --block must be positive")

    print("| run | episodes | kind | segments | arrived (%) | unfinished: time-out / range / floor / ceiling / contact |")
    print("|---|---|---|---|---|---|")
    for run in a.runs:
        path, c, teleport = load(run)
        keep = {"train": c["eval"] == 0, "eval": c["eval"] == 1, "all": np.ones_like(c["eval"], bool)}[a.episodes]
        name = os.path.basename(os.path.dirname(os.path.abspath(path))) + (" (teleport)" if teleport else "")
        last = int(c["episode"].max()) + 1 if len(c["episode"]) else 0
        ep = c["episode"]
        rows = [(f"{lo}–{min(lo + a.block, last) - 1}", keep & (ep >= lo) & (ep < lo + a.block))
                for lo in range(0, last, a.block)]
        if len(rows) > 1:
            rows.append((f"all {int(keep.sum())}", keep))
        for span, m in rows:
            started, arrived, ended = segment_counts(ep[m], c["arrivals"][m], c["collision"][m],
                                                     c["collision_cause"][m], teleport)
            for kind in KINDS:
                if started[kind] == 0:
                    continue
                pct = 100.0 * arrived[kind] / started[kind]
                end = " / ".join(str(v) for v in ended[kind].values())
                print(f"| {name} | {span} | {kind} | {started[kind]} | {arrived[kind]} ({pct:.1f}) | {end} |")


if __name__ == "__main__":
    main()
