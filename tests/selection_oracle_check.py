#!/usr/bin/python3
"""scripts/analysis/selection_oracle.py: one row per checkpoint that `huauv select` scored, the
picked row's map equal to an independent grid evaluation of selected.bin, the best-on-map column
the maximum of the map means, and a run without selection.csv refused naming the file.

  selection_oracle_check.py WORKDIR HUAUV_BIN
"""
import csv
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
sys.path.insert(0, os.path.join(ROOT, "scripts", "publish"))
import plot_success_map as psm  # noqa: E402

work, binary = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
spec = "{spacing: 4, trials: 1}"


def sh(cmd, rc=0):
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == rc, f"{cmd}: rc {r.returncode}, wanted {rc}\n{r.stdout}{r.stderr}"
    return r.stdout + r.stderr


run = os.path.join(work, "tiny")
sh([binary, "train", "quick", "--episodes", "3", "--keep-checkpoints-every", "1", "--out", run])
sh([binary, "select", run, "--pairs", "3"])
oracle = [sys.executable, os.path.join(ROOT, "scripts/analysis/selection_oracle.py")]
out = os.path.join(work, "oracle")
sh([*oracle, out, run, "--grid", spec, "--bin", binary])

rows = list(csv.DictReader(open(os.path.join(out, "selection_oracle.csv"))))
sel = list(csv.DictReader(open(os.path.join(run, "selection.csv"))))
assert [r["episode"] for r in rows] == [s["episode"] for s in sel], (rows, sel)
picked = [r for r in rows if r["picked"] == "1"]
assert len(picked) == 1, rows

# The picked checkpoint's map, flown independently from selected.bin (select's copy of it).
ref = os.path.join(work, "selected_grid.h5")
sh([binary, "eval", os.path.join(run, "config.yaml"), "--checkpoint", os.path.join(run, "selected.bin"),
    "--seed", "1000", f"--grid={spec}", "--out", ref])
m = {s["name"]: 100 * s["mean"] for s in psm.summarize([psm.read_grid(ref)]).values()}
assert (float(picked[0]["map_air_water"]), float(picked[0]["map_water_air"])) == \
    (round(m["air_water"], 1), round(m["water_air"], 1)), (picked, m)

# The best-on-map column of the table is the largest map mean (the later checkpoint on a tie).
best = max(rows, key=lambda r: (float(r["map_mean"]), int(r["episode"])))
md = open(os.path.join(out, "selection_oracle.md")).read()
row = [ln for ln in md.splitlines() if ln.startswith("| tiny |")]
assert len(row) == 1, md
cells = [c.strip() for c in row[0].strip("|").split("|")]
assert cells[3] == f"{best['episode']}: {best['map_air_water']} / {best['map_water_air']}", (cells, best)

# Rerun: every grid file is reused (resumable), the table unchanged.
mtimes = {f: os.path.getmtime(os.path.join(out, "tiny", f)) for f in os.listdir(os.path.join(out, "tiny"))}
sh([*oracle, out, run, "--grid", spec, "--bin", binary])
assert mtimes == {f: os.path.getmtime(os.path.join(out, "tiny", f)) for f in os.listdir(os.path.join(out, "tiny"))}

# A run that was never selected is refused, naming its missing selection.csv.
bare = os.path.join(work, "bare")
sh([binary, "train", "quick", "--episodes", "1", "--out", bare])
msg = sh([*oracle, os.path.join(work, "oracle2"), bare, "--grid", spec, "--bin", binary], rc=2)
assert os.path.join(bare, "selection.csv") in msg and "huauv select" in msg, msg
print("selection_oracle_check: ok")
