#!/usr/bin/python3
"""What tests/viewer/view_check.mjs compares the page against, read with h5py (not huauv's own
reader): trial and step counts, positions, the target, grid pairs, training episodes.
Usage: h5_facts.py FILE.h5 [TRIAL:STEP ...]  -> JSON on stdout; STEP may be "mid" or "last" of
the trial. h5_facts.py --multi '{"FILE.h5": [PICKS], ...}' -> {FILE: facts, ...} in one run."""
import json
import sys

import h5py
import numpy as np


def facts(path, picks):
    out = {}
    with h5py.File(path, "r") as f:
        kind = f.attrs["kind"]
        kind = kind.decode() if isinstance(kind, bytes) else str(kind)
        out["kind"] = kind
        out["start"] = [float(x) for x in f.attrs.get("start", [])]
        out["target"] = [float(x) for x in f.attrs.get("target", [])]
        if kind == "eval":
            e = f["eval"]
            out["trials"] = int(e["trial"].shape[0])
            out["steps"] = [int(x) for x in e["steps"][:]]
            out["outcome"] = [int(x) for x in e["outcome"][:]]
            if "trajectory" in f:
                t = f["trajectory"]
                trial, step, pos = t["trial"][:], t["step"][:], t["position"][:]
                ranges, time = t["ranges"][:], t["time"][:]
                out["rows"] = int(trial.shape[0])
                out["positions"], out["hits"], out["time"] = {}, {}, {}
                for p in picks:
                    i, k = p.split(":")
                    i = int(i)
                    k = {"mid": out["steps"][i] // 2, "last": out["steps"][i]}.get(k) if k in ("mid", "last") else int(k)
                    p = f"{i}:{k}"
                    r = np.nonzero((trial == i) & (step == k))[0]
                    if len(r) == 1:
                        out["positions"][p] = [float(x) for x in pos[r[0]]]
                        # beams with a return: below the no-return reading of 20 m
                        out["hits"][p] = int((ranges[r[0]] < 20).sum())
                        out["time"][p] = float(time[r[0]])
        elif kind == "grid":
            d = f["pairs"]["direction"][:]
            out["pairs"] = int(d.shape[0])
            out["pairs_by_direction"] = {str(int(k)): int((d == k).sum()) for k in np.unique(d)}
            out["trials_per_pair"] = int(f.attrs["trials_per_pair"])
            out["trial_rows"] = int(f["trials"]["pair"].shape[0])
            # the first pair, for the test that flies it again as an eval (the replay of a cell)
            p0 = int(f["pairs"]["pair"][0])
            rows = f["trials"]["pair"][:] == p0
            out["pair0"] = {
                "start": [float(x) for x in f["pairs"]["start"][0]],
                "target": [float(x) for x in f["pairs"]["target"][0]],
                "outcome": [int(x) for x in f["trials"]["outcome"][:][rows]],
                "steps": [int(x) for x in f["trials"]["steps"][:][rows]],
            }
            out["seed"] = int(f.attrs["seed"])
        elif kind == "train":
            ep = f["episodes"]
            out["episodes"] = int(ep["episode"].shape[0])
            out["eval_episodes"] = int(ep["eval"][:].sum())
    return out


def main():
    if sys.argv[1] == "--multi":
        json.dump({f: facts(f, p) for f, p in json.loads(sys.argv[2]).items()}, sys.stdout)
    else:
        json.dump(facts(sys.argv[1], sys.argv[2:]), sys.stdout)


if __name__ == "__main__":
    main()
