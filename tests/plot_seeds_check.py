#!/usr/bin/python3
"""CTest: scripts/publish/plot_seeds.py draws PNG + PDF from a small generated per-seed CSV, and stops
with exit code 2 and a message naming the file, line and column on bad input.

Usage: plot_seeds_check.py OUT_DIR
"""
import csv
import os
import subprocess
import sys

import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "scripts", "publish", "plot_seeds.py")
sys.path.insert(0, os.path.join(ROOT, "scripts", "publish"))
import plot_seeds  # noqa: E402

out_dir = sys.argv[1]
os.makedirs(out_dir, exist_ok=True)
rng = np.random.default_rng(0)

# 4 Table II-like rows x 3 methods; seed counts 1, 3 and 8; one method without a paper value;
# the first row carries intervals in the CSV (as `huauv report` would), the others do not.
path = os.path.join(out_dir, "seeds.csv")
with open(path, "w", newline="") as f:
    w = csv.writer(f)
    w.writerow(["row", "method", "seed", "value", "paper", "ci_lo", "ci_hi"])
    for r, row in enumerate(["env1 air->water", "env1 water->air", "env2 air->water", "env2 water->air"]):
        for method, n, paper in [("ddpg", 3, 80), ("sac", 8, 95), ("lee", 1, "")]:
            vals = np.clip(rng.normal(70, 20, n), 0, 100).round()
            lo, hi = (vals.min(), vals.max()) if r == 0 else ("", "")
            for s, v in enumerate(vals):
                w.writerow([row, method, s, v, paper, lo, hi])

prefix = os.path.join(out_dir, "seeds")
for ext in ("png", "pdf"):
    if os.path.exists(f"{prefix}.{ext}"):
        os.remove(f"{prefix}.{ext}")
res = subprocess.run(["/usr/bin/python3", SCRIPT, path, "--ylabel", "success (%)"], capture_output=True, text=True)
assert res.returncode == 0, res.stderr
with open(f"{prefix}.png", "rb") as f:
    png = f.read()
with open(f"{prefix}.pdf", "rb") as f:
    pdf = f.read()
assert png.startswith(b"\x89PNG\r\n\x1a\n") and len(png) > 10000, len(png)
assert pdf.startswith(b"%PDF-") and len(pdf) > 5000, len(pdf)

# The fallback interval: x = {0, 1} resamples to means 0, 0.5, 1 with probabilities 1/4, 1/2,
# 1/4, so its percentile interval is [0, 1]; constant seeds give a point.
assert plot_seeds.bootstrap_mean_interval([0.0, 1.0]) == (0.0, 1.0)
assert plot_seeds.bootstrap_mean_interval([3.0, 3.0, 3.0]) == (3.0, 3.0)

# Bad input: exit 2, message naming what is wrong.
bad = os.path.join(out_dir, "bad.csv")
for text, needle in [("row,method,value\nr,m,1\n", "missing column(s) seed"),
                     ("row,method,seed,value\nr,m,0,1\nr,m,1,abc\n", "bad.csv:3: column 'value'"),
                     ("row,method,seed,value,paper\nr,m,0,1,nan\n", "column 'paper'")]:
    with open(bad, "w") as f:
        f.write(text)
    res = subprocess.run(["/usr/bin/python3", SCRIPT, bad], capture_output=True, text=True)
    assert res.returncode == 2 and needle in res.stderr, (res.returncode, res.stderr)
print(f"plot_seeds_check: PNG {len(png)} B, PDF {len(pdf)} B, bad input rejected")
