#!/usr/bin/python3
"""CTest: scripts/agent_maps.py and scripts/checkpoint_spread.py against numbers worked by hand.

- agent_maps.py on a seed_sweep.sh layout of three runs, one still training (no .done marker,
  skipped), whose grid files are already in OUT/grid (two tiny hand-written 4-pair grids, and
  one for the Lee baseline), so no evaluation runs (--bin /bin/false would fail it): the
  fraction solved per run and direction, the mean over the two seeds and its bootstrap interval,
  which for two values is their [min, max] (of the 4 equally likely resamples, one gives each
  value and two their mean, so the 2.5 and 97.5 percentiles are the values themselves).
- checkpoint_spread.spread_rows on two seeds' checkpoint series: SDs and ranges by hand.
- refusals with exit code 2: a RUN_DIR that is not a run, eval_kept_checkpoints.py --last 0.

Usage: agent_maps_check.py OUT_DIR
"""
import csv
import math
import os
import shutil
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPTS = os.path.join(ROOT, "scripts")
sys.path.insert(0, SCRIPTS)
import checkpoint_spread  # noqa: E402

out = sys.argv[1]
shutil.rmtree(out, ignore_errors=True)
sweep, maps = os.path.join(out, "sweep"), os.path.join(out, "maps")
os.makedirs(os.path.join(sweep, ".done"))
os.makedirs(os.path.join(maps, "grid"))


def grid_file(path, method, solved, success):
    """A complete 4-pair grid: pairs 0, 1 air -> water, pairs 2, 3 water -> air, 3 trials each."""
    with h5py.File(path, "w") as f:
        a = f.attrs
        a["kind"], a["complete"], a["scenario"], a["method"], a["seed"] = "grid", 1, "env1", method, 1000
        a["vary"], a["tests"], a["checkpoint"] = "water", "", ""
        a["air"], a["water"], a["risers"] = [0.0, 0.0, 2.5], [2.0, 3.0, -1.0], np.zeros(0)
        a["tank_half_width"], a["spacing"], a["trials_per_pair"] = 4.9, 1.0, 3
        p = f.create_group("pairs")
        cell = np.array([[-1.0, 0.0], [1.0, 0.0], [-1.0, 0.0], [1.0, 0.0]])
        water = np.c_[cell, -np.ones(4)]
        air = np.tile([0.0, 0.0, 2.5], (4, 1))
        p["direction"] = np.array([0, 0, 1, 1], dtype=np.int32)
        p["cell"] = cell
        p["start"] = np.r_[air[:2], water[2:]]
        p["target"] = np.r_[water[:2], air[2:]]
        p["source"] = np.zeros(4, dtype=np.int32)
        p["test"] = -np.ones(4, dtype=np.int32)
        p["trials"] = np.full(4, 3, dtype=np.int32)
        p["success_fraction"] = np.array(success, dtype=float)
        p["solved"] = np.array(solved, dtype=np.int8)


# Seed 2 solves 2/2 air -> water and 1/2 water -> air; seed 5 solves 1/2 and 0/2.
runs = {"ddpg_env1_s2": ([1, 1, 1, 0], [1, 1, 1, 1 / 3]), "ddpg_env1_s5": ([1, 0, 0, 0], [1, 2 / 3, 0, 1 / 3]),
        "ddpg_env1_s7": None}
for name, g in runs.items():
    d = os.path.join(sweep, "train", name)
    os.makedirs(d)
    with open(os.path.join(d, "config.yaml"), "w") as f:
        f.write(f"# stored\nscenario:\n  name: env1\nmethod: ddpg\nseed: {name[-1]}\n")
    open(os.path.join(d, "checkpoint.bin"), "wb").close()
    if g is not None:  # s7 is still training: no marker
        open(os.path.join(sweep, ".done", name), "w").close()
        grid_file(os.path.join(maps, "grid", f"{name}.h5"), "ddpg", *g)
grid_file(os.path.join(maps, "grid", "lee_env1.h5"), "lee", [1, 1, 1, 1], [1, 1, 1, 1])

cmd = ["/usr/bin/python3", os.path.join(SCRIPTS, "agent_maps.py"), maps,
       *(os.path.join(sweep, "train", n) for n in runs), "--bin", "/bin/false"]
r = subprocess.run(cmd, capture_output=True, text=True)
assert r.returncode == 0, r.stdout + r.stderr
assert "skipped" in r.stderr and "ddpg_env1_s7" in r.stderr, r.stderr
with open(os.path.join(maps, "agent_maps.csv")) as f:
    rows = {(x["level"], x["run"] or x["group"], x["direction"]): x for x in csv.DictReader(f)}
want = {  # (level, run or group, direction): solved %, interval, trial success %
    ("run", "ddpg_env1_s2", "air_water"): ("100.0", "", "", "100.0"),
    ("run", "ddpg_env1_s2", "water_air"): ("50.0", "", "", "66.7"),
    ("run", "ddpg_env1_s5", "air_water"): ("50.0", "", "", "83.3"),
    ("run", "ddpg_env1_s5", "water_air"): ("0.0", "", "", "16.7"),
    ("group", "ddpg_env1", "air_water"): ("75.0", "50.0", "100.0", "91.7"),
    ("group", "ddpg_env1", "water_air"): ("25.0", "0.0", "50.0", "41.7"),
    ("lee", "lee_env1", "air_water"): ("100.0", "", "", "100.0"),
    ("lee", "lee_env1", "water_air"): ("100.0", "", "", "100.0"),
}
assert set(rows) == set(want), sorted(rows)
for k, v in want.items():
    got = tuple(rows[k][c] for c in ("solved_pct", "ci_lo_pct", "ci_hi_pct", "trial_success_pct"))
    assert got == v, (k, got, v)
    assert rows[k]["pairs"] == "2", rows[k]
assert rows[("group", "ddpg_env1", "air_water")]["seeds"] == "2 5"
with open(os.path.join(maps, "agent_maps.md")) as f:
    md = f.read()
assert "| ddpg_env1 | air → water | 2 | 2 | s2: 100.0, s5: 50.0 | **75.0** | [50.0, 100.0] few | 100.0 |" in md, md
for name in ("ddpg_env1_map.png", "lee_env1_map.png"):
    with open(os.path.join(maps, name), "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n", name

# Spread: seed A 60, 80, 100 (SD 20, range 40), seed B 90, 90, 90 (SD 0): within SD 10, range 20;
# finals 100 and 90: between SD sqrt(2 * 5^2 / 1) = 7.07, range 10; mean success 85 %:
# binomial SE sqrt(0.85 * 0.15 / 100) = 3.57 points. One seed: no between-seed SD or range.
a = {"air_water": [(600, 60.0), (700, 80.0), (800, 100.0)], "water_air": [(600, 0.0), (700, 0.0), (800, 0.0)]}
b = {"air_water": [(600, 90.0), (700, 90.0), (800, 90.0)], "water_air": []}
rows = checkpoint_spread.spread_rows({"g": [("A", a), ("B", b)]}, 100)
assert len(rows) == 2, rows
r0, r1 = rows
assert r0["direction"] == "air_water" and r0["seeds"] == 2 and r0["final"] == [100.0, 90.0]
assert math.isclose(r0["between_sd"], math.sqrt(50.0)) and r0["between_range"] == 10.0
assert math.isclose(r0["within_sd"], 10.0) and r0["within_range"] == 20.0
assert math.isclose(r0["binomial_se"], 100 * math.sqrt(0.85 * 0.15 / 100))
assert r1["direction"] == "water_air" and r1["seeds"] == 1 and r1["between_sd"] is None and r1["between_range"] is None
assert r1["within_sd"] == 0.0 and r1["binomial_se"] == 0.0

# Refusals, exit code 2 and the path named.
bad = os.path.join(out, "not_a_run")
os.makedirs(os.path.join(bad, "checkpoints"))
r = subprocess.run(["/usr/bin/python3", os.path.join(SCRIPTS, "agent_maps.py"), maps, bad], capture_output=True, text=True)
assert r.returncode == 2 and "not_a_run: not a training run" in r.stderr, (r.returncode, r.stderr)
open(os.path.join(bad, "checkpoints", "ep00100.bin"), "wb").close()
open(os.path.join(bad, "config.yaml"), "w").write("scenario: env1\n")
r = subprocess.run(["/usr/bin/python3", os.path.join(SCRIPTS, "eval_kept_checkpoints.py"), bad, "--last", "0",
                    "--out", os.path.join(out, "kept")], capture_output=True, text=True)
assert r.returncode == 2 and "--last 0" in r.stderr, (r.returncode, r.stderr)
print("agent_maps_check: ok")
