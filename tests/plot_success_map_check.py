#!/usr/bin/python3
"""CTest: scripts/publish/plot_success_map.py draws a PNG from small `huauv eval --grid` files, its
fractions are those of the files, and it refuses a file that is not a complete grid (exit 2).

Usage: plot_success_map_check.py HUAUV OUT_DIR
"""
import contextlib
import io
import os
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "scripts", "publish", "plot_success_map.py")
sys.path.insert(0, os.path.join(ROOT, "scripts", "publish"))
import plot_seeds  # noqa: E402
import plot_success_map  # noqa: E402

huauv, out_dir = sys.argv[1], sys.argv[2]
os.makedirs(out_dir, exist_ok=True)
cfg = os.path.join(ROOT, "configs", "experiments", "table2", "lee_env2_air_water.yaml")

# env 2 at a 4 m pitch: the 9 lattice cells of {-4, 0, 4}^2 (each at least 2.8 m from a riser
# axis), 16 riser sides and the Table II water pose; two trial seeds stand in for two
# training seeds.
files = []
for seed in (1000, 2000):
    path = os.path.join(out_dir, f"grid_{seed}.h5")
    r = subprocess.run([huauv, "eval", cfg, "--seed", str(seed), "--out", path, "--grid", "{spacing: 4, trials: 1}"],
                       capture_output=True, text=True)
    assert r.returncode == 0, r.stdout + r.stderr
    files.append(path)

out = os.path.join(out_dir, "map")
if os.path.exists(out + ".png"):
    os.remove(out + ".png")
r = subprocess.run(["/usr/bin/python3", SCRIPT, *files, "--out", out], capture_output=True, text=True)
assert r.returncode == 0, r.stdout + r.stderr
with open(out + ".png", "rb") as f:
    png = f.read()
assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 20000, len(png)

# The printed fraction solved is the mean over the files of their attributes, and its interval
# the bootstrap of plot_seeds.py over the same values.
for name in ("air_water", "water_air"):
    vals = []
    for p in files:
        with h5py.File(p, "r") as f:
            assert f.attrs["complete"] == 1 and f.attrs["pairs_" + name] == 9 + 16 + 1
            vals.append(float(f.attrs["solved_fraction_" + name]))
    lo, hi = plot_seeds.bootstrap_mean_interval(vals)
    line = next(l for l in r.stdout.splitlines() if l.startswith(name + ":"))
    want = f"{name}: solved {100 * np.mean(vals):.1f} % of 26 pairs over 2 file(s)  95 % interval [{100 * lo:.1f}, {100 * hi:.1f}] %"
    assert line.startswith(want), (line, want)

# Refused (in-process, to spare a matplotlib start each): an incomplete file, a file of
# another kind, and grids that differ.
def refused(args):
    err = io.StringIO()
    with contextlib.redirect_stderr(err):
        rc = plot_success_map.main(args)
    return rc, err.getvalue()


with h5py.File(files[1], "r+") as f:
    f.attrs["complete"] = 0
rc, err = refused([files[1], "--out", out])
assert rc == 2 and "incomplete" in err, err
other = os.path.join(out_dir, "eval.h5")
subprocess.run([huauv, "eval", cfg, "--trials", "1", "--no-trajectories", "--out", other], check=True, capture_output=True)
rc, err = refused([other])
assert rc == 2 and "not a `huauv eval --grid` file" in err, err
coarse = os.path.join(out_dir, "coarse.h5")
subprocess.run([huauv, "eval", cfg, "--out", coarse, "--grid", "{spacing: 4, trials: 1, riser_sides: false}"], check=True,
               capture_output=True)
rc, err = refused([files[0], coarse])
assert rc == 2 and "pairs differ" in err, err
print("plot_success_map_check: ok")
