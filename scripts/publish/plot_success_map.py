#!/usr/bin/python3
"""Success map of `huauv eval --grid` files: success per cell over the tank (x-y), one panel per
direction (start medium), with the risers, the fixed pose and the Table II pairs drawn in.

One file: each cell is coloured by its success fraction over the pair's trials. Several files
(the same grid for several training seeds, or several trial seeds): the mean of the per-file
success fractions per cell, and the fraction of the grid solved (pairs whose every trial
arrived) with a percentile bootstrap interval of its mean over the files (50000 resamples,
numpy seed 0, as scripts/publish/plot_seeds.py and lib/common/fewseed_stats; below 4 files the
interval is marked "few").

Writes OUT.png (OUT defaults to the first file's path without .h5, plus _map) and prints one
summary line per direction.

Usage: plot_success_map.py GRID.h5 [GRID.h5 ...] [--out OUT] [--title TEXT]
"""
import argparse
import os
import sys

import h5py
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib import patches  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_seeds import MIN_SEEDS_FOR_BOOTSTRAP, bootstrap_mean_interval  # noqa: E402

DIRECTIONS = {0: "air_water", 1: "water_air"}
TITLES = {0: "start in air → target under water", 1: "start under water → target in air"}
SOURCE_LATTICE = 0


class InputError(Exception):
    pass


def _s(v):
    """A string attribute: huauv writes fixed-length ones (h5py: bytes), older binaries str."""
    return v.decode() if isinstance(v, bytes) else str(v)


def read_object(_, o):
    """Reads an object's attributes and data (visititems: returns None, or the walk stops)."""
    for k in o.attrs:
        o.attrs[k]
    if isinstance(o, h5py.Dataset):
        o[()]


def intact(f):
    """Every attribute and dataset of an open file reads (else OSError): damaged bytes fail a
    checksum (files of io_format_version 2 and later), so a damaged file is made again rather than reused."""
    read_object("/", f)
    f.visititems(read_object)
    return True


def read_grid(path):
    """One grid file as a dict of numpy arrays and attributes; InputError naming the file."""
    try:
        f = h5py.File(path, "r")
    except OSError as e:
        raise InputError(f"{path}: cannot open ({e})") from None
    try:
        with f:
            return _grid(path, f)
    except (OSError, KeyError, ValueError, RuntimeError) as e:  # a read or a checksum failed: damaged
        raise InputError(f"{path}: cannot read ({e})") from None


def _grid(path, f):
    a = f.attrs
    if _s(a.get("kind", "")) != "grid":
        raise InputError(f"{path}: not a `huauv eval --grid` file (kind = {_s(a.get('kind', '?'))!r})")
    if int(a.get("complete", 0)) != 1:
        raise InputError(f"{path}: incomplete (complete = 0): an interrupted or failed grid evaluation")
    p = f["pairs"]
    g = {k: p[k][:] for k in ("direction", "cell", "start", "target", "source", "test", "trials",
                              "success_fraction", "solved")}
    tests = _s(a["tests"]).split(",") if _s(a["tests"]) else []
    g.update(path=path, scenario=_s(a["scenario"]), method=_s(a["method"]), seed=int(a["seed"]),
             vary=_s(a["vary"]), air=np.asarray(a["air"]), water=np.asarray(a["water"]),
             risers=np.asarray(a["risers"]).reshape(-1, 3), half=float(a["tank_half_width"]),
             spacing=float(a["spacing"]), tests=tests, trials_per_pair=int(a["trials_per_pair"]),
             checkpoint=_s(a["checkpoint"]))
    for d in DIRECTIONS.values():
        if f"solved_fraction_{d}" in a:
            g[f"solved_fraction_{d}"] = float(a[f"solved_fraction_{d}"])
    return g


def check_same_grid(grids):
    first = grids[0]
    for g in grids[1:]:
        for k in ("direction", "start", "target"):
            if g[k].shape != first[k].shape or not np.array_equal(g[k], first[k]):
                raise InputError(f"{g['path']}: its pairs differ from {first['path']}'s (another grid spec or scenario)")


def summarize(grids):
    """Per direction: files, mean solved fraction, its interval (or None), mean success per cell."""
    out = {}
    first = grids[0]
    for d, name in DIRECTIONS.items():
        sel = first["direction"] == d
        if not sel.any():
            continue
        solved = np.array([g["solved"][sel].mean() for g in grids])
        success = np.array([g["success_fraction"][sel] for g in grids])
        ci = bootstrap_mean_interval(solved) if len(grids) >= 2 else None
        out[d] = dict(name=name, sel=sel, solved=solved, mean=float(solved.mean()), ci=ci,
                      cell_success=success.mean(axis=0), trial_success=float(success.mean()))
    return out


def plot(grids, out, title=None):
    first = grids[0]
    summ = summarize(grids)
    dirs = list(summ)
    fig, axes = plt.subplots(1, len(dirs), figsize=(5.0 * len(dirs), 5.4), squeeze=False)
    cmap = plt.get_cmap("RdYlGn")
    half = first["half"]
    side = 0.8 * min(first["spacing"], 1.0)
    for ax, d in zip(axes[0], dirs):
        s = summ[d]
        sel = s["sel"]
        ax.add_patch(patches.Rectangle((-half, -half), 2 * half, 2 * half, fill=False, lw=1.5, color="black"))
        for x, y, r in first["risers"]:
            ax.add_patch(patches.Circle((x, y), r, color="0.45", zorder=2))
        cells, src, test = first["cell"][sel], first["source"][sel], first["test"][sel]
        for (x, y), v, k, t in zip(cells, s["cell_success"], src, test):
            color = cmap(float(v))
            if k == SOURCE_LATTICE:
                ax.add_patch(patches.Rectangle((x - side / 2, y - side / 2), side, side, color=color, zorder=3))
            else:
                ax.add_patch(patches.Circle((x, y), 0.3 * side / 0.8, color=color, ec="black", lw=0.5, zorder=3))
            if t >= 0:
                ax.add_patch(patches.Circle((x, y), 0.32, fill=False, ec="blue", lw=2.0, zorder=4))
                ax.annotate("Table II", (x, y), xytext=(0, 14), textcoords="offset points", ha="center",
                            fontsize=7, color="blue", zorder=5,
                            bbox=dict(boxstyle="round,pad=0.15", fc="white", ec="none", alpha=0.85))
        # The fixed end of the pairs: the air pose, or for vary=target and water -> air the water pose.
        fixed = first["water"] if (first["vary"] == "target" and d == 1) else first["air"]
        ax.plot(fixed[0], fixed[1], marker="^", ms=11, color="black", mec="white", zorder=6)
        ax.set_xlim(-half - 0.2, half + 0.2)
        ax.set_ylim(-half - 0.2, half + 0.2)
        ax.set_aspect("equal")
        ax.set_xlabel("x (m)")
        ax.set_ylabel("y (m)")
        n = len(grids)
        stat = f"solved {100 * s['mean']:.0f} %"
        if s["ci"] is not None:
            few = ", few" if n < MIN_SEEDS_FOR_BOOTSTRAP else ""
            stat += f", 95 % CI [{100 * s['ci'][0]:.0f}, {100 * s['ci'][1]:.0f}] over {n} files{few}"
        end = "targets" if d == 0 or first["vary"] == "target" else "starts"
        z = first["water"][2] if d == 0 or first["vary"] == "water" else first["air"][2]
        ax.set_title(f"{TITLES[d]}\n{end} at z = {z:g} m, fixed pose ▲ ({fixed[0]:g}, {fixed[1]:g}, {fixed[2]:g})\n{stat}",
                     fontsize=9)
    sm = plt.cm.ScalarMappable(cmap=cmap, norm=plt.Normalize(0, 1))
    fig.colorbar(sm, ax=axes[0].tolist(), shrink=0.8, label="success fraction" + (" (mean over files)" if len(grids) > 1 else ""))
    fig.suptitle(title or f"{first['method']} on {first['scenario']}: {first['trials_per_pair']} trial(s) per pair "
                 f"(■ lattice, ● riser side / test pose)", fontsize=10)
    path = f"{out}.png"
    fig.savefig(path, dpi=110, bbox_inches="tight")
    plt.close(fig)
    return path, summ


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("files", nargs="+", help="`huauv eval --grid` HDF5 files of one grid")
    ap.add_argument("--out", help="output path without extension (default: FIRST_map)")
    ap.add_argument("--title")
    args = ap.parse_args(argv)
    try:
        grids = [read_grid(p) for p in args.files]
        check_same_grid(grids)
    except InputError as e:
        print(f"plot_success_map: {e}", file=sys.stderr)
        return 2
    out = args.out or os.path.splitext(args.files[0])[0] + "_map"
    path, summ = plot(grids, out, args.title)
    for s in summ.values():
        ci = f"  95 % interval [{100 * s['ci'][0]:.1f}, {100 * s['ci'][1]:.1f}] %" if s["ci"] is not None else ""
        print(f"{s['name']}: solved {100 * s['mean']:.1f} % of {int(s['sel'].sum())} pairs over {len(grids)} file(s)"
              f"{ci}; trial success {100 * s['trial_success']:.1f} %")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
