#!/usr/bin/python3
"""CTest: scripts/analysis/agent_maps.py and scripts/analysis/checkpoint_spread.py against numbers worked by hand.

- agent_maps.py in one command on
  - a seed_sweep.sh layout of three runs, one still training (no .done marker, skipped): group
    ddpg_env1;
  - a policy file (a real one: a 2-episode env-2 training with tiny networks, exported) and a
    workflow-layout run (done.json; its sibling without done.json is still training, skipped):
    group ddpg_env2, the policy's method, env and seed read from its payload;
  with every grid file already in OUT/grid (tiny hand-written 4-pair grids, and one per env for
  the Lee baseline), so no evaluation runs (--bin /bin/false would fail it): the fraction solved
  per run and direction, the mean over the two seeds of a group and its bootstrap interval,
  which for two values is their [min, max] (of the 4 equally likely resamples, one gives each
  value and two their mean, so the 2.5 and 97.5 percentiles are the values themselves).
- agent_maps.py evaluating that policy for real on a small grid: its grid file holds the very
  trials of `huauv eval CONFIG --checkpoint RUN/checkpoint.bin --grid` of the run it came from,
  and a second call reuses it.
- checkpoint_spread.spread_rows on two seeds' checkpoint series: SDs and ranges by hand; and
  checkpoint_spread.py over a per-run CSV (a run whose directory is gone) and a workflow-layout
  RUN_DIR whose kept-checkpoint evaluations are hand-written files: spread.csv by hand;
  checkpoint_spread.final_rank_test (is the final checkpoint the worst?): exact permutation
  p-values worked by hand, and final_rank.csv of that run.
- refusals with exit code 2: a RUN_DIR that is not a run, eval_kept_checkpoints.py --last 0,
  a run given as its dir and as its policy (by name, and by the policy's source when renamed),
  a policy whose name contradicts its payload, a run given as a CSV and as a dir, a policy given
  to checkpoint_spread.py, a CSV of other trials.

Usage: agent_maps_check.py OUT_DIR HUAUV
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
SCRIPTS = os.path.join(ROOT, "scripts", "analysis")
sys.path.insert(0, SCRIPTS)
import checkpoint_spread  # noqa: E402
import sweep_runs  # noqa: E402

out, huauv = sys.argv[1], sys.argv[2]
shutil.rmtree(out, ignore_errors=True)
sweep, maps = os.path.join(out, "sweep"), os.path.join(out, "maps")
os.makedirs(os.path.join(sweep, ".done"))
os.makedirs(os.path.join(maps, "grid"))


def grid_file(path, method, solved, success, scenario="env1"):
    """A complete 4-pair grid: pairs 0, 1 air -> water, pairs 2, 3 water -> air, 3 trials each."""
    with h5py.File(path, "w") as f:
        a = f.attrs
        a["kind"], a["complete"], a["scenario"], a["method"], a["seed"] = "grid", 1, scenario, method, 1000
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


def run_ok(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == 0, (cmd, r.stdout + r.stderr)
    return r


def script(name, *args):
    return ["/usr/bin/python3", os.path.join(SCRIPTS, name), *map(str, args)]


# A real policy of an earlier session: env 2, training seed 4 (2 episodes, tiny networks, a kept
# checkpoint every episode), exported as ship_models.py names it.
train = os.path.join(out, "train")
tiny = os.path.join(train, "ddpg_env2_s4")
quick2 = os.path.join(ROOT, "configs", "experiments", "table2", "quick", "ddpg_env2.yaml")
run_ok([huauv, "train", quick2, "--out", tiny, "--seed", "4", "--episodes", "2", "--keep-checkpoints-every", "1"])
models = os.path.join(out, "models")
os.makedirs(models)
policy = os.path.join(models, "ddpg_env2_s4.policy")
run_ok([huauv, "export-policy", os.path.join(tiny, "checkpoint.bin"), "--out", policy])

# A workflow layout (scripts/workflow.sh): manifest.csv names each run's config; a run is finished
# once train/<run>/done.json exists. s9 finished, s8 still training.
wf = os.path.join(out, "wf")
os.makedirs(os.path.join(wf, "configs"))
with open(os.path.join(wf, "manifest.csv"), "w") as f:
    f.write("kind,name,experiment,overrides,seed,run_dir,config,evals\n")
    for n, g in (("ddpg_env2_s9", "ddpg_env2"), ("ddpg_env2_s8", "ddpg_env2"), ("ddpg_env1_s9", "ddpg_env1")):
        f.write(f"train,{n},table2/{g}.yaml,,{n[-1]},train/{n},configs/{g}_wf.yaml,\n")
for g in ("ddpg_env1", "ddpg_env2"):
    with open(os.path.join(wf, "configs", f"{g}_wf.yaml"), "w") as f:
        f.write(f"scenario: {g[-4:]}\nmethod: ddpg\n")
for n in ("ddpg_env2_s9", "ddpg_env2_s8", "ddpg_env1_s9"):
    d = os.path.join(wf, "train", n)
    os.makedirs(os.path.join(d, "checkpoints"))
    with open(os.path.join(d, "config.yaml"), "w") as f:
        f.write(f"scenario:\n  name: {n[5:9]}\nmethod: ddpg\nseed: {n[-1]}\n")
    with open(os.path.join(d, "checkpoint.bin"), "wb") as f:
        f.write(b"final")
    if n != "ddpg_env2_s8":
        with open(os.path.join(d, "done.json"), "w") as f:
            f.write(f'{{"run": "{n}"}}\n')
wf9 = os.path.join(wf, "train", "ddpg_env2_s9")
r9 = sweep_runs.resolve(wf9)
assert r9.config == os.path.join(wf, "configs", "ddpg_env2_wf.yaml") and r9.group == "ddpg_env2", vars(r9)
rp = sweep_runs.resolve(policy)
assert (rp.name, rp.group, rp.method, rp.scenario, rp.seed, rp.source, rp.config) == \
    ("ddpg_env2_s4", "ddpg_env2", "ddpg", "env2", 4, "ddpg_env2_s4", None), vars(rp)

# Policy s4 solves 1/2 air -> water, 0/2 water -> air; s9 0/2 and 2/2. Lee env 2: 1/2 and 1/2.
grid_file(os.path.join(maps, "grid", "ddpg_env2_s4.h5"), "ddpg", [1, 0, 0, 0], [1, 1 / 3, 0, 1 / 3], "env2")
grid_file(os.path.join(maps, "grid", "ddpg_env2_s9.h5"), "ddpg", [0, 0, 1, 1], [2 / 3, 0, 1, 1], "env2")
grid_file(os.path.join(maps, "grid", "lee_env2.h5"), "lee", [1, 0, 1, 0], [1, 0, 1, 2 / 3], "env2")

r = run_ok(script("agent_maps.py", maps, *(os.path.join(sweep, "train", n) for n in runs), policy, wf9,
                  os.path.join(wf, "train", "ddpg_env2_s8"), "--bin", "/bin/false"))
assert "skipped" in r.stderr and "ddpg_env1_s7" in r.stderr, r.stderr
assert "ddpg_env2_s8/done.json (still training)" in r.stderr, r.stderr
assert "(0 grid evaluations run)" in r.stdout, r.stdout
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
    # Trial success: s4 (1 + 1/3) / 2, (0 + 1/3) / 2; s9 (2/3 + 0) / 2, 1; group: their means.
    ("run", "ddpg_env2_s4", "air_water"): ("50.0", "", "", "66.7"),
    ("run", "ddpg_env2_s4", "water_air"): ("0.0", "", "", "16.7"),
    ("run", "ddpg_env2_s9", "air_water"): ("0.0", "", "", "33.3"),
    ("run", "ddpg_env2_s9", "water_air"): ("100.0", "", "", "100.0"),
    ("group", "ddpg_env2", "air_water"): ("25.0", "0.0", "50.0", "50.0"),
    ("group", "ddpg_env2", "water_air"): ("50.0", "0.0", "100.0", "58.3"),
    ("lee", "lee_env2", "air_water"): ("50.0", "", "", "50.0"),
    ("lee", "lee_env2", "water_air"): ("50.0", "", "", "83.3"),
}
assert set(rows) == set(want), sorted(rows)
for k, v in want.items():
    got = tuple(rows[k][c] for c in ("solved_pct", "ci_lo_pct", "ci_hi_pct", "trial_success_pct"))
    assert got == v, (k, got, v)
    assert rows[k]["pairs"] == "2", rows[k]
assert rows[("group", "ddpg_env1", "air_water")]["seeds"] == "2 5"
assert rows[("group", "ddpg_env2", "air_water")]["seeds"] == "4 9"
with open(os.path.join(maps, "agent_maps.md")) as f:
    md = f.read()
assert "| ddpg_env1 | air → water | 2 | 2 | s2: 100.0, s5: 50.0 | **75.0** | [50.0, 100.0] few | 100.0 |" in md, md
assert "| ddpg_env2 | water → air | 2 | 2 | s4: 0.0, s9: 100.0 | **50.0** | [0.0, 100.0] few | 50.0 |" in md, md
for name in ("ddpg_env1_map.png", "lee_env1_map.png", "ddpg_env2_map.png", "lee_env2_map.png"):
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

# The final checkpoint's rank. Series 1, 2, 3, 4, 0: the final is the unique minimum (null
# probability 1/5, mid-rank 1 of 1..5); 5, 5, 5, 5, 5 does not vary and is left out; 3, 3, 1, 3, 1:
# the final ties the minimum (null probability 2/5; mid-ranks 4, 4, 1.5, 4, 1.5, the final's 1.5).
# Both finals at their minimum: P = 1/5 * 2/5 = 0.08, null mean 0.6. Rank sum 2.5, null mean 3 + 3;
# P(sum <= 2.5) needs ranks 1 and 1.5: 1/5 * 2/5 = 0.08.
t = checkpoint_spread.final_rank_test([[1, 2, 3, 4, 0], [5, 5, 5, 5, 5], [3, 3, 1, 3, 1]])
assert t["series"] == 2 and t["lowest"] == 2 and math.isclose(t["lowest_expected"], 0.6), t
assert math.isclose(t["p_lowest"], 0.08) and t["rank_sum"] == 2.5 and math.isclose(t["rank_sum_expected"], 6.0), t
assert math.isclose(t["p_rank"], 0.08), t
# A final at the top: 0, 50, 100 has rank 3, P(rank sum <= 3) = 1, none at the minimum (P = 1).
t = checkpoint_spread.final_rank_test([[0, 50, 100]])
assert t["lowest"] == 0 and t["p_lowest"] == 1.0 and t["rank_sum"] == 3.0 and math.isclose(t["p_rank"], 1.0), t
assert checkpoint_spread.final_rank_test([[7, 7], [1]]) is None

# The policy flown for real on a small grid: the same trials as its checkpoint's grid with the
# experiment config, every dataset equal; the second call reuses both grid files.
spec = "--grid={spacing: 3, trials: 1}"
real = os.path.join(out, "maps_real")
r = run_ok(script("agent_maps.py", real, policy, spec, "--bin", huauv))
assert "(2 grid evaluations run)" in r.stdout, r.stdout  # the policy's and Lee env 2's
ck = os.path.join(out, "ck_grid.h5")
run_ok([huauv, "eval", quick2, "--checkpoint", os.path.join(tiny, "checkpoint.bin"), "--seed", "1000", spec, "--out", ck])
with h5py.File(os.path.join(real, "grid", "ddpg_env2_s4.h5"), "r") as fp, h5py.File(ck, "r") as fc:
    assert fp.attrs["method"] == b"ddpg" and fp.attrs["scenario"] == b"env2" and int(fp.attrs["seed"]) == 1000
    n = 0
    for grp in ("pairs", "trials"):
        for k in fc[grp]:
            assert np.array_equal(fp[grp][k][()], fc[grp][k][()]), (grp, k)
            n += 1
    assert n > 20 and len(fc["trials/seed"]) == len(fc["pairs/pair"]) > 0, n  # one trial per pair
    solved = {d: 100 * fc["pairs/solved"][fc["pairs/direction"][()] == i].mean() for i, d in enumerate(("air_water", "water_air"))}
with open(os.path.join(real, "agent_maps.csv")) as f:
    got = {x["direction"]: x["solved_pct"] for x in csv.DictReader(f) if x["level"] == "run"}
assert got == {d: f"{v:.1f}" for d, v in solved.items()}, (got, solved)
r = run_ok(script("agent_maps.py", real, policy, spec, "--bin", "/bin/false"))
assert "(0 grid evaluations run)" in r.stdout, r.stdout

# Spread over a committed-style per-run CSV (directory gone) and a workflow RUN_DIR whose kept
# evaluations are hand-written, complete files (eval_kept_checkpoints.py reuses them); each has
# three kept checkpoints, and --last 2 keeps 900 and 1000 (episode 800's 6 % and 0 % would show). ddpg_env1_s2 is shipped (models/manifest.csv: 1000
# episodes), so its final checkpoint is checkpoint.bin by episodes.
#   air -> water: s2 100, 88; s9 90, 96. Finals 88, 96: between SD 8 / sqrt 2 = 5.66, range 8;
#     within SD (12 + 6) / sqrt 2 / 2 = 6.36, range (12 + 6) / 2 = 9; mean 93.5 %: SE
#     sqrt(0.935 * 0.065 / 100) = 2.47 points.
#   water -> air: s2 100, 100; s9 100, 50. Finals 100, 50: SD 50 / sqrt 2 = 35.36, range 50;
#     within SD (0 + 35.36) / 2 = 17.68, range 25; mean 87.5 %: SE 3.31.
csvs = os.path.join(out, "committed")
os.makedirs(csvs)
s2csv = os.path.join(csvs, "ddpg_env1_s2.csv")
with open(s2csv, "w") as f:
    f.write("episode,direction,trials,success_pct,t_air_mean,t_air_std,t_under_mean,t_under_std\n")
    for ep, aw, wa in ((800, 6, 100), (900, 100, 100), (1000, 88, 100)):
        f.write(f"{ep},air_water,100,{aw}.00,11.0,0.1,30.0,2.0\n{ep},water_air,100,{wa}.00,17.0,0.5,3.0,0.0\n")
wf_s9 = os.path.join(wf, "train", "ddpg_env1_s9")
spread = os.path.join(out, "spread")
kept9 = os.path.join(spread, "kept", "ddpg_env1_s9")
os.makedirs(kept9)
for ep, aw, wa in ((800, 0, 0), (900, 90, 100), (1000, 96, 50)):
    with open(os.path.join(wf_s9, "checkpoints", f"ep{ep:05d}.bin"), "wb") as f:
        f.write(b"final" if ep == 1000 else b"earlier")
    for d, k in (("air_water", aw), ("water_air", wa)):
        with h5py.File(os.path.join(kept9, f"ep{ep:05d}_{d}.h5"), "w") as f:
            f.attrs["complete"], f.attrs["trials_completed"] = 1, 100
            f["eval/success"] = np.r_[np.ones(k), np.zeros(100 - k)].astype(np.int8)
            f["eval/t_air"], f["eval/t_under"] = np.full(100, 10.0), np.full(100, 20.0)
r = run_ok(script("checkpoint_spread.py", spread, s2csv, wf_s9, "--last", "2"))
with open(os.path.join(spread, "spread.csv")) as f:
    sp = f.read().splitlines()
assert sp[1:] == ["ddpg_env1,air_water,2,ddpg_env1_s2 ddpg_env1_s9,88 96,5.7,8.0,2,6.4,9.0,2.5",
                  "ddpg_env1,water_air,2,ddpg_env1_s2 ddpg_env1_s9,100 50,35.4,50.0,2,17.7,25.0,3.3"], sp
with open(os.path.join(spread, "spread.md")) as f:
    md = f.read()
assert "| ddpg_env1_s2 | air → water | 900: 100, 1000: 88 | ep01000: yes (models/ddpg_env1_s2.policy: 1000 episodes) |" in md, md
assert "| ddpg_env1_s9 | water → air | 900: 100, 1000: 50 | ep01000: yes |" in md, md
# Final ranks: air -> water s2 100 then 88 (lowest), s9 90 then 96: one of two at the minimum,
# P(>= 1) = 1 - 1/4, rank sum 1 + 2 = 3 = the null mean, P(<= 3) = 3/4; water -> air only s9
# varies (100, 50): P = 1/2 both ways; both: 2 of 3, P(>= 2) = 4/8, rank sum 4, P(<= 4) = 4/8.
with open(os.path.join(spread, "final_rank.csv")) as f:
    fr = f.read().splitlines()
assert fr[1:] == ["air → water,2,1,1.00,0.75,3.0,3.0,0.75", "water → air,1,1,0.50,0.5,1.0,1.5,0.5",
                  "both,3,2,1.50,0.5,4.0,4.5,0.5"], fr

# NAME=FILE.csv: the same series under another file name counts as run NAME (same rows).
other = os.path.join(csvs, "some_other_file.csv")
shutil.copy(s2csv, other)
r = run_ok(script("checkpoint_spread.py", spread, f"ddpg_env1_s2={other}", wf_s9, "--last", "2"))  # s9's files reused
with open(os.path.join(spread, "spread.csv")) as f:
    assert f.read().splitlines() == sp, "NAME=FILE.csv differs from the file named NAME.csv"
r = subprocess.run(script("checkpoint_spread.py", os.path.join(out, "sp3"), f"bad-name={other}"), capture_output=True, text=True)
assert r.returncode == 2 and "run name 'bad-name' is not a name" in r.stderr, (r.returncode, r.stderr)

# Refusals, exit code 2 and the path named.
r = subprocess.run(script("agent_maps.py", os.path.join(out, "m2"), tiny, policy, "--bin", "/bin/false"),
                   capture_output=True, text=True)
assert r.returncode == 2 and f"run ddpg_env2_s4 given twice: as {tiny} and as {policy}" in r.stderr, (r.returncode, r.stderr)
renamed = os.path.join(models, "agent.policy")  # its payload's source still names the run dir
shutil.copy(policy, renamed)
r = subprocess.run(script("agent_maps.py", os.path.join(out, "m2"), renamed, tiny, "--bin", "/bin/false"),
                   capture_output=True, text=True)
assert r.returncode == 2 and f"run ddpg_env2_s4 given twice: as {renamed} and as {tiny}" in r.stderr, (r.returncode, r.stderr)
misnamed = os.path.join(models, "sac_env2_s4.policy")
shutil.copy(policy, misnamed)
r = subprocess.run(script("agent_maps.py", os.path.join(out, "m2"), misnamed, "--bin", "/bin/false"),
                   capture_output=True, text=True)
assert r.returncode == 2 and "sac_env2_s4.policy: named sac_env2_s4 but its payload is method ddpg, scenario env2, " \
    "training seed 4" in r.stderr, (r.returncode, r.stderr)
twice = os.path.join(csvs, "ddpg_env1_s9.csv")
shutil.copy(s2csv, twice)
r = subprocess.run(script("checkpoint_spread.py", os.path.join(out, "sp2"), wf_s9, twice), capture_output=True, text=True)
assert r.returncode == 2 and f"run ddpg_env1_s9 given twice: as {wf_s9} and as {twice}" in r.stderr, (r.returncode, r.stderr)
assert not os.path.exists(os.path.join(out, "sp2")), "refused before any evaluation"
r = subprocess.run(script("checkpoint_spread.py", os.path.join(out, "sp2"), policy), capture_output=True, text=True)
assert r.returncode == 2 and "ddpg_env2_s4.policy: a policy file has no kept checkpoints" in r.stderr, (r.returncode, r.stderr)
r = subprocess.run(script("checkpoint_spread.py", os.path.join(out, "sp2"), s2csv, "--trials", "50"),
                   capture_output=True, text=True)
assert r.returncode == 2 and "ddpg_env1_s2.csv line 2: 100 trials, not --trials 50" in r.stderr, (r.returncode, r.stderr)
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
