#!/usr/bin/python3
"""scripts/publish/ship_models.py refuses a run that did not train its config's episodes (exit 2, before
writing anything) unless --allow-unfinished, and ships a finished one (issue 29).

  ship_models_check.py WORKDIR HUAUV_BIN
"""
import csv
import os
import shutil
import subprocess
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
work, binary = sys.argv[1], sys.argv[2]
shutil.rmtree(work, ignore_errors=True)
os.makedirs(work)
ship = [sys.executable, os.path.join(ROOT, "scripts/publish/ship_models.py"), "--bin", binary, "--trials", "2"]


def sh(cmd, rc=0):
    r = subprocess.run(cmd, capture_output=True, text=True)
    assert r.returncode == rc, f"{cmd}: rc {r.returncode}, wanted {rc}\n{r.stdout}{r.stderr}"
    return r.stdout + r.stderr


# A 2-episode run of the quick config (30 episodes): the experiment file says 30.
cfg = os.path.join(work, "quick30.yaml")
open(cfg, "w").write(sh([binary, "config", "show", "quick"]))
run = os.path.join(work, "runs", "ddpg_env1_s0")
sh([binary, "train", cfg, "--episodes", "2", "--out", run])
models = os.path.join(work, "models")
out = sh([*ship, "--models", models, f"{run}={cfg}"], rc=2)
assert "trained 2 episodes, but " + cfg + " asks for 30" in out, out
assert "--allow-unfinished" in out, out
assert not os.path.exists(os.path.join(models, "ddpg_env1_s0.policy")), "refused, yet a policy was written"
assert not os.path.exists(os.path.join(models, "manifest.csv")), "refused, yet a manifest was written"

# With the flag it is shipped, and the manifest says how far it got.
sh([*ship, "--models", models, "--allow-unfinished", f"{run}={cfg}"])
rows = list(csv.DictReader(open(os.path.join(models, "manifest.csv"))))
assert [r["episodes"] for r in rows] == ["2", "2"], rows

# An interrupted run (its own config.yaml asks for more) is refused too, whatever CONFIG says.
run2 = os.path.join(work, "runs", "ddpg_env1_s1")
sh([binary, "train", cfg, "--episodes", "2", "--seed", "1", "--out", run2])
text = open(os.path.join(run2, "config.yaml")).read().replace("episodes: 2\n", "episodes: 9\n", 1)
open(os.path.join(run2, "config.yaml"), "w").write(text)
cfg2 = os.path.join(work, "quick2.yaml")
open(cfg2, "w").write(open(cfg).read().replace("episodes: 30\n", "episodes: 2\n", 1))
out = sh([*ship, "--models", models, f"{run2}={cfg2}"], rc=2)
assert "config.yaml asks for 9" in out and cfg2 not in out.split("but", 1)[1], out

# A finished run ships without the flag.
run3 = os.path.join(work, "runs", "ddpg_env1_s2")
sh([binary, "train", cfg2, "--seed", "2", "--out", run3])
sh([*ship, "--models", models, f"{run3}={cfg2}"])
rows = list(csv.DictReader(open(os.path.join(models, "manifest.csv"))))
assert sorted({r["policy"].split("/")[-1] for r in rows}) == ["ddpg_env1_s0.policy", "ddpg_env1_s2.policy"], rows

# A finished run beside an unfinished one: the refusal writes nothing, not even the finished one.
models2 = os.path.join(work, "models2")
sh([*ship, "--models", models2, f"{run3}={cfg2}", f"{run}={cfg}"], rc=2)
assert not os.listdir(models2), os.listdir(models2)
# A run with a checkpoint chosen on validation pairs (huauv select) ships selected.bin, and the
# manifest records the pick and its score; whether it finished is read from checkpoint.bin.
run4 = os.path.join(work, "runs", "ddpg_env1_s4")
sh([binary, "train", cfg2, "--seed", "4", "--out", run4, "--keep-checkpoints-every", "1"])
sh([binary, "select", run4, "--pairs", "2"])
sel = dict(line.split(": ", 1) for line in open(os.path.join(run4, "selection.yaml")).read().splitlines()
           if ": " in line and not line.startswith("#"))
models3 = os.path.join(work, "models3")
sh([*ship, "--models", models3, f"{run4}={cfg2}"])
rows = list(csv.DictReader(open(os.path.join(models3, "manifest.csv"))))
assert [(r["selected"], r["validation_score"]) for r in rows] == [(sel["selected"], sel["score"])] * 2, (rows, sel)
assert [r["episodes"] for r in rows] == ["2", "2"], rows
ref = os.path.join(work, "ref.policy")
sh([binary, "export-policy", os.path.join(run4, "selected.bin"), "--out", ref])
assert open(ref, "rb").read() == open(os.path.join(models3, "ddpg_env1_s4.policy"), "rb").read(), "not selected.bin's policy"
print("ship_models_check: ok")
