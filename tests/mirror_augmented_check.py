#!/usr/bin/python3
"""CTest mirror_augmented_check: scripts/analysis/mirror_augmented_table.py on hand-made per-seed CSVs.

Two sides of one test pooled into one evaluation of 200 trials: the successes add up, and the
times' mean and population std equal numpy's over the two sides' trials put together (each side's
mean and std computed from made-up trial times, as huauv eval does). The side gap is worked by
hand; the pooled rows reach huauv report's table; a seed given twice and an unknown test exit 2.
Usage: mirror_augmented_check.py WORKDIR HUAUV_BIN
"""
import csv
import os
import shutil
import subprocess
import sys

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
SCRIPT = os.path.join(os.path.dirname(HERE), "scripts", "analysis", "mirror_augmented_table.py")
W, BIN = sys.argv[1], sys.argv[2]
shutil.rmtree(W, ignore_errors=True)
os.makedirs(W)
HEAD = ["env", "test", "method", "file", "trials", "t_air_mean", "t_air_std", "t_under_mean", "t_under_std",
        "success_pct", "policy"]
rng = np.random.default_rng(3)
trials = {}  # (file) -> (t_air array, t_under array)


def line(test, method, file, successes, n=100):
    ta, tu = rng.uniform(5, 60, n), rng.uniform(0, 40, n)
    trials[file] = (ta, tu)
    return ["2", test, method, file, str(n), f"{ta.mean():.4f}", f"{ta.std():.4f}", f"{tu.mean():.4f}",
            f"{tu.std():.4f}", f"{successes:.2f}", "deterministic"]


def write(name, rows):
    p = os.path.join(W, name)
    with open(p, "w", newline="") as f:
        w = csv.writer(f, lineterminator="\n")
        w.writerow(HEAD)
        w.writerows(rows)
    return p


# Unaugmented: seeds 0, 1 on the Table II side; their mirror side in a --plain-mirror CSV (test
# column = direction, as results/mirror/); an env-1 row and a DDPG row that must be ignored.
plain = write("plain.csv", [line("Water-Air", "SAC", "env2_water_air_sac_s0.h5", 0),
                            line("Water-Air", "SAC", "env2_water_air_sac_s1.h5", 30),
                            ["1"] + line("Water-Air", "SAC", "env1_water_air_sac_s0.h5", 99)[1:],
                            line("Water-Air", "DDPG", "env2_water_air_ddpg_s0.h5", 12)])
plain_m = write("plain_m.csv", [line("Water-Air", "SAC", "env2_water_air_sac_s0.h5", 90),
                                line("Water-Air", "SAC", "env2_water_air_sac_s1.h5", 50)])
# Augmented (a workflow report's CSV): seed 0 on both sides, the mirror side by its config's test name.
aug = write("aug.csv", [line("Water-Air", "SAC", "env2_water_air_sac_s0.h5", 60),
                        line("water_air_mirror", "SAC", "env2_water_air_mirror_sac_s0.h5", 70)])
out = os.path.join(W, "out")
r = subprocess.run([SCRIPT, out, "--augmented", aug, "--plain", plain, "--plain-mirror", plain_m, "--bin", BIN],
                   capture_output=True, text=True)
assert r.returncode == 0, r.stderr
rows = list(csv.DictReader(open(os.path.join(out, "seeds.csv"))))
got = {(x["method"], x["test"], x["seed"]): x for x in rows}
assert len(rows) == 3 * 2 + 3, [(x["method"], x["test"], x["seed"]) for x in rows]
assert ("DDPG", "Water-Air", "0") not in got and all(x["env"] == "2" for x in rows)
# Pooled successes: (0 + 90) / 200, (30 + 50) / 200, (60 + 70) / 200.
for (m, s, want) in (("SAC", "0", "45.00"), ("SAC", "1", "40.00"), ("SAC mirror_augmentation=true", "0", "65.00")):
    p = got[(m, "Water-Air both sides", s)]
    assert p["trials"] == "200" and p["success_pct"] == want, (m, s, p)
assert got[("SAC", "Water-Air-mirror", "1")]["success_pct"] == "50.00"
# Times of the pooled augmented seed 0 against numpy over the 200 trials.
p = got[("SAC mirror_augmentation=true", "Water-Air both sides", "0")]
for i, col in enumerate(("t_air", "t_under")):
    both = np.concatenate([trials["env2_water_air_sac_s0.h5"][i], trials["env2_water_air_mirror_sac_s0.h5"][i]])
    assert abs(float(p[col + "_mean"]) - both.mean()) < 2e-4, (col, p[col + "_mean"], both.mean())
    assert abs(float(p[col + "_std"]) - both.std()) < 2e-4, (col, p[col + "_std"], both.std())
# Side gaps: |0 - 90| and |30 - 50| (mean 55), |60 - 70|.
gaps = {(x["method"], x["seed"]): x["gap_pct"] for x in csv.DictReader(open(os.path.join(out, "side_gap.csv")))}
assert gaps == {("SAC", "0"): "90.00", ("SAC", "1"): "20.00", ("SAC mirror_augmentation=true", "0"): "10.00"}, gaps
means = [(x["method"], x["test"], x["seeds"], x["mean_gap_pct"]) for x in csv.DictReader(open(os.path.join(out, "side_gap_mean.csv")))]
assert means == [("SAC", "Water-Air", "2", "55.00"), ("SAC mirror_augmentation=true", "Water-Air", "1", "10.00")], means
md = open(os.path.join(out, "table2.md")).read()
assert "| 2 | Water-Air both sides | SAC | 2 | 0: 45, 1: 40 |" in md, md[:2000]
# Refusals.
dup = write("dup.csv", [line("Water-Air", "SAC", "env2_water_air_sac_s0.h5", 1)])
r = subprocess.run([SCRIPT, os.path.join(W, "o2"), "--augmented", aug, "--plain", plain, dup, "--bin", BIN],
                   capture_output=True, text=True)
assert r.returncode == 2 and "seed 0: given twice" in r.stderr and "dup.csv:2" in r.stderr, (r.returncode, r.stderr)
bad = write("bad.csv", [line("Air-Air", "SAC", "env2_air_air_sac_s0.h5", 1)])
r = subprocess.run([SCRIPT, os.path.join(W, "o3"), "--augmented", bad, "--plain", plain, "--bin", BIN],
                   capture_output=True, text=True)
assert r.returncode == 2 and "bad.csv:2: test 'Air-Air' is not" in r.stderr, (r.returncode, r.stderr)
print("mirror_augmented_check: PASS")
