#!/usr/bin/python3
"""CTest: scripts/publish/table2_from_models.py on the shipped ddpg_env1_s2.policy (--no-lee), against
its rows of models/manifest.csv (the numbers scripts/publish/ship_models.py recorded from its checkpoint).

- The two eval files OUT/eval/env1_{air_water,water_air}_ddpg_s2.h5 exist, are complete, and
  hold the manifest's success count; nothing else (no .tmp) is left in OUT/eval.
- OUT/table2_seeds.csv (huauv report) has exactly those two rows, with the manifest's values.
- A rerun evaluates nothing: both files keep their mtime. A file marked incomplete
  (complete = 0) is evaluated again; the other is still reused.
- A manifest row the evaluation does not reproduce (water_air success 99 % instead of 100 %),
  with both eval files already there: air_water is reused, water_air evaluated again, then exit 1
  naming the policy and test; no report, and no water_air file left that looks finished.
- Refusals, exit 2 with the culprit named and OUT not created: an unknown --only name, a missing
  models dir, a manifest row whose file is missing, a policy file that is not the manifest's
  (sha256), a --bin that is not there.

Usage: table2_from_models_check.py OUT_DIR HUAUV
"""
import csv
import os
import shutil
import subprocess
import sys

import h5py

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
SCRIPT = os.path.join(ROOT, "scripts", "publish", "table2_from_models.py")
out, huauv = sys.argv[1], sys.argv[2]
shutil.rmtree(out, ignore_errors=True)
os.makedirs(out)
res = os.path.join(out, "res")
fails = []


def check(cond, what, log=""):
    print(("ok   " if cond else "FAIL ") + what + ("" if cond or not log else "\n" + log))
    if not cond:
        fails.append(what)


def run(*args, models=None):
    cmd = [SCRIPT, *args, "--bin", huauv, "--no-lee"]
    if models:
        cmd += ["--models", models]
    r = subprocess.run(cmd, capture_output=True, text=True)
    return r.returncode, r.stdout + r.stderr


manifest = [r for r in csv.DictReader(open(os.path.join(ROOT, "models", "manifest.csv")))
            if r["policy"] == "models/ddpg_env1_s2.policy"]
rows = {r["test"]: r for r in manifest}
check(sorted(rows) == ["air_water", "water_air"], "the manifest has both tests of ddpg_env1_s2")
files = {t: os.path.join(res, "eval", f"env1_{t}_ddpg_s2.h5") for t in rows}

rc, log = run(res, "--only", "ddpg_env1_s2")
check(rc == 0, f"first run exits 0 (rc {rc})", log)
for t, f in files.items():
    with h5py.File(f, "r") as h:
        su = h["eval/success"][()]
        check(h.attrs["complete"] == 1 and len(su) == 100, f"{t}: complete, 100 trials")
        # success_pct has 2 decimals of 100 trials: a whole count.
        want = round(float(rows[t]["success_pct"]))
        check(int(su.sum()) == want, f"{t}: {int(su.sum())} successes, the manifest {want}")
check(sorted(os.listdir(os.path.join(res, "eval"))) == sorted(os.path.basename(f) for f in files.values()),
      f"OUT/eval holds exactly the two eval files: {os.listdir(os.path.join(res, 'eval'))}")

seeds = list(csv.DictReader(open(os.path.join(res, "table2_seeds.csv"))))
check(len(seeds) == 2, f"table2_seeds.csv has 2 rows ({len(seeds)})")
label = {"air_water": "Air-Water", "water_air": "Water-Air"}
for t, m in rows.items():
    s = [r for r in seeds if r["test"] == label[t]]
    check(len(s) == 1, f"table2_seeds.csv: one {label[t]} row")
    if len(s) == 1:
        s = s[0]
        got = (s["env"], s["method"], s["file"], s["trials"], s["success_pct"],
               s["t_air_mean"], s["t_air_std"], s["t_under_mean"], s["t_under_std"])
        want = ("1", "DDPG", f"env1_{t}_ddpg_s2.h5", "100", m["success_pct"],
                m["t_air_mean"], m["t_air_std"], m["t_under_mean"], m["t_under_std"])
        check(got == want, f"table2_seeds.csv {label[t]}: {got} == the manifest's {want}")

mtimes = {t: os.stat(f).st_mtime_ns for t, f in files.items()}
rc, log = run(res, "--only", "ddpg_env1_s2")
check(rc == 0 and "0 evaluated, 2 reused" in log, f"rerun: 0 evaluated, 2 reused (rc {rc})", log)
check(all(os.stat(f).st_mtime_ns == mtimes[t] for t, f in files.items()), "rerun: both eval files untouched")

with h5py.File(files["water_air"], "r+") as h:
    h.attrs["complete"] = 0  # as if the run had been killed without huauv's rename
mtimes["water_air"] = os.stat(files["water_air"]).st_mtime_ns
rc, log = run(res, "--only", "ddpg_env1_s2")
check(rc == 0 and "1 evaluated, 1 reused" in log, f"incomplete water_air: 1 evaluated, 1 reused (rc {rc})", log)
check(os.stat(files["air_water"]).st_mtime_ns == mtimes["air_water"], "air_water still untouched")
check(os.stat(files["water_air"]).st_mtime_ns != mtimes["water_air"], "water_air written again")
with h5py.File(files["water_air"], "r") as h:
    check(h.attrs["complete"] == 1 and int(h["eval/success"][()].sum()) == 100, "water_air complete again, 100/100")

# A manifest the evaluation does not reproduce: a models dir with the policy and an edited row.
bad = os.path.join(out, "models_bad")
os.makedirs(bad)
shutil.copy(os.path.join(ROOT, "models", "ddpg_env1_s2.policy"), bad)
with open(os.path.join(ROOT, "models", "manifest.csv")) as f:
    rd = csv.DictReader(f)
    fields, lines = rd.fieldnames, list(rd)
for r in lines:
    if r["policy"] == "models/ddpg_env1_s2.policy" and r["test"] == "water_air":
        r["success_pct"] = "99.00"
with open(os.path.join(bad, "manifest.csv"), "w", newline="") as f:
    w = csv.DictWriter(f, fieldnames=fields, lineterminator="\n")
    w.writeheader()
    w.writerows(lines)
res_bad = os.path.join(out, "res_bad")
os.makedirs(os.path.join(res_bad, "eval"))
for f in files.values():  # air_water is reused; water_air no longer matches, so it runs again
    shutil.copy(f, os.path.join(res_bad, "eval"))
rc, log = run(res_bad, "--only", "ddpg_env1_s2", models=bad)
check(rc == 1 and "water_air: " + os.path.join(res_bad, "eval", "env1_water_air_ddpg_s2.h5") + " differs" in log
      and "ddpg_env1_s2 water_air does not reproduce" in log and "100/100" in log and "99/100" in log,
      f"edited manifest row: exit 1 naming ddpg_env1_s2 water_air and both counts (rc {rc})", log)
check(not os.path.exists(os.path.join(res_bad, "table2_seeds.csv")), "edited manifest row: no report")
check(not os.path.exists(os.path.join(res_bad, "eval", "env1_water_air_ddpg_s2.h5")),
      "edited manifest row: the water_air file that differs is gone, none looks finished")

# Refusals: exit 2, the culprit named, before OUT exists.
nowhere = os.path.join(out, "refused")
only_manifest = os.path.join(out, "models_no_files")
os.makedirs(only_manifest)
shutil.copy(os.path.join(ROOT, "models", "manifest.csv"), only_manifest)
changed = os.path.join(out, "models_changed")
os.makedirs(changed)
shutil.copy(os.path.join(ROOT, "models", "manifest.csv"), changed)
with open(os.path.join(changed, "ddpg_env1_s2.policy"), "wb") as f:
    f.write(b"version https://git-lfs.github.com/spec/v1\n")
for what, args, models, named in [
        ("unknown --only", ["--only", "ddpg_env9_s0"], None, "--only ddpg_env9_s0"),
        ("missing models dir", [], os.path.join(out, "no_models"), os.path.join(out, "no_models")),
        ("manifest row without its file", [], only_manifest, os.path.join(only_manifest, "ddpg_env1_s2.policy")),
        ("policy file not the manifest's", ["--only", "ddpg_env1_s2"], changed,
         os.path.join(changed, "ddpg_env1_s2.policy") + ": sha256")]:
    rc, log = run(nowhere, *args, models=models)
    check(rc == 2 and named in log and not os.path.exists(nowhere), f"{what}: exit 2 naming {named} (rc {rc})", log)
r = subprocess.run([SCRIPT, nowhere, "--only", "ddpg_env1_s2", "--no-lee", "--bin", os.path.join(out, "no_huauv")],
                   capture_output=True, text=True)
check(r.returncode == 2 and "--bin" in r.stderr and not os.path.exists(nowhere),
      f"missing --bin: exit 2 naming it (rc {r.returncode})", r.stderr)

print(f"{len(fails)} failure(s)")
sys.exit(1 if fails else 0)
