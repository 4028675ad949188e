#!/usr/bin/python3
"""Ships trained agents under models/: exports each run's deterministic policy
(`huauv export-policy`, docs/policy_format.md), evaluates it on its scenario's Table II tests
with the protocol (100 trials, seeds 1000-1099) and writes its rows of models/manifest.csv.

  RUN_DIR[=CONFIG]   a training run directory (config.yaml, checkpoint.bin); CONFIG is the
                     experiment file it was trained from, default
                     configs/experiments/table2/METHOD_envN.yaml for a run named
                     METHOD_envN_sSEED (the retired seed_sweep.sh's names)

For each run it writes models/NAME.policy and, per test, evaluates
  huauv eval --policy models/NAME.policy --test TEST --trials 100 --seed 1000
(the policy's embedded config: what a fresh clone runs) and the same with CONFIG given; the two
must give identical /eval datasets, else the script stops (the run is not that CONFIG's
experiment). The manifest keeps the rows of other policies; a policy's rows are replaced.

A run with a checkpoint chosen on validation pairs (`huauv select`: RUN_DIR/selection.yaml) ships
that one, RUN_DIR/selected.bin; the manifest's `selected` and `validation_score` columns give the
chosen checkpoint and its score (empty for a run shipped from its final checkpoint), and whether
the run finished is read from its final checkpoint.

A run that has not trained the episodes of CONFIG (train.episodes, as `huauv config show` resolves
it) and of its own config.yaml is refused with exit 2 before anything is written: its manifest
row would stand for CONFIG's experiment. --allow-unfinished ships it anyway (the manifest's
`episodes` column then says how far it got).

Example (the headline agents of the `results` preset):
  scripts/publish/ship_models.py RUNS/train/ddpg_env1_s2 RUNS/train/ddpg_env2_s3
"""
import argparse
import csv
import hashlib
import os
import re
import shutil
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from table2_from_models import scores  # noqa: E402  (the manifest's score columns of an eval file)

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
FIELDS = ["policy", "method", "env", "config", "train_seed", "episodes", "commit", "bytes", "sha256", "test",
          "trials", "seed", "success_pct", "t_air_mean", "t_air_std", "t_under_mean", "t_under_std",
          "collisions", "timeouts", "eval_seconds", "selected", "validation_score"]
TESTS = ["air_water", "water_air"]


def run(cmd):
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"ship_models: {' '.join(cmd)} failed (rc {r.returncode}):\n{r.stdout}{r.stderr}")
    return r.stdout + r.stderr


def eval_file(binary, args, out):
    log = run([binary, "eval", *args, "--out", out, "--no-trajectories"])
    secs = re.search(r"env steps in ([0-9.]+) s", log)
    return h5py.File(out, "r"), float(secs.group(1)) if secs else float("nan")


def export_policy(binary, checkpoint, out):
    """`huauv export-policy CHECKPOINT --out OUT`; its summary's (method, episodes, seed, commit)."""
    info = run([binary, "export-policy", checkpoint, "--out", out])
    p = re.search(r"\): (\w+) actor .*; trained (\d+) episodes, seed (\d+), huauv .*commit ([\w-]+)\)", info)
    if not p:
        sys.exit(f"ship_models: cannot read the export summary: {info}")
    return p.groups()


def read_selection(run_dir):
    """RUN_DIR/selection.yaml of `huauv select` as {selected, score}, or None."""
    path = os.path.join(run_dir, "selection.yaml")
    if not os.path.exists(path):
        return None
    text = open(path).read()
    sel, score = re.search(r"^selected: (\S+)$", text, re.M), re.search(r"^score: (\S+)$", text, re.M)
    if not sel or not score or not os.path.exists(os.path.join(run_dir, "selected.bin")):
        sys.exit(f"ship_models: {path}: no selected/score, or no selected.bin beside it (rerun huauv select)")
    return {"selected": sel.group(1), "score": score.group(1)}


def configured_episodes(binary, config):
    """train.episodes of CONFIG as `huauv config show` resolves it."""
    text = run([binary, "config", "show", config])
    m = re.search(r"^train:\n(?:  .*\n)*?  episodes: (\d+)$", text, re.M)
    if not m:
        sys.exit(f"ship_models: cannot read train.episodes from `huauv config show {config}`")
    return int(m.group(1))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("runs", nargs="+", help="RUN_DIR[=CONFIG]")
    ap.add_argument("--bin", default=os.environ.get("HUAUV_BIN", os.path.join(ROOT, "build/apps/huauv")))
    ap.add_argument("--models", default=os.path.join(ROOT, "models"))
    ap.add_argument("--trials", type=int, default=100)
    ap.add_argument("--seed", type=int, default=1000)
    ap.add_argument("--allow-unfinished", action="store_true",
                    help="ship runs that trained fewer episodes than their CONFIG (or config.yaml) asks")
    a = ap.parse_args()
    os.makedirs(a.models, exist_ok=True)
    manifest = os.path.join(a.models, "manifest.csv")
    rows = list(csv.DictReader(open(manifest))) if os.path.exists(manifest) else []
    tmp = tempfile.mkdtemp(prefix="ship_models_")
    # First every run is exported into tmp and checked, so that a refusal writes nothing.
    ready, unfinished = [], []
    for spec in a.runs:
        run_dir, _, config = spec.partition("=")
        name = os.path.basename(os.path.normpath(run_dir))
        m = re.fullmatch(r"(ddpg|sac|td3)_env(\d+)_s(\d+)", name)
        if not config:
            if not m:
                sys.exit(f"ship_models: {run_dir}: name is not METHOD_envN_sSEED; give RUN_DIR=CONFIG")
            config = os.path.join(ROOT, f"configs/experiments/table2/{m.group(1)}_env{m.group(2)}.yaml")
        policy = os.path.join(a.models, name + ".policy")
        exported = os.path.join(tmp, name + ".policy")
        method, episodes, train_seed, commit = export_policy(a.bin, os.path.join(run_dir, "checkpoint.bin"), exported)
        selection = read_selection(run_dir)
        if selection:  # ship the chosen checkpoint; `episodes` (finished?) stays the final one's
            export_policy(a.bin, os.path.join(run_dir, "selected.bin"), exported)
        wanted = {config: configured_episodes(a.bin, config)}
        own_config = os.path.join(run_dir, "config.yaml")
        if os.path.exists(own_config):
            wanted[own_config] = configured_episodes(a.bin, own_config)
        short = [f"{c} asks for {n}" for c, n in wanted.items() if int(episodes) < n]
        if short and not a.allow_unfinished:
            unfinished.append(f"ship_models: {run_dir}: trained {episodes} episodes, but {' and '.join(short)}: an "
                              "unfinished run; finish it with `huauv train ... --resume`, or pass --allow-unfinished")
        ready.append((name, config, policy, exported, method, episodes, train_seed, commit, selection))
    if unfinished:
        print("\n".join(unfinished), file=sys.stderr)
        sys.exit(2)
    for name, config, policy, exported, method, episodes, train_seed, commit, selection in ready:
        shutil.copyfile(exported, policy)
        data = open(policy, "rb").read()
        rows = [r for r in rows if r["policy"] != os.path.relpath(policy, ROOT)]
        for test in TESTS:
            proto = ["--test", test, "--trials", str(a.trials), "--seed", str(a.seed)]
            own, secs = eval_file(a.bin, ["--policy", policy, *proto], os.path.join(tmp, f"{name}_{test}.h5"))
            given, _ = eval_file(a.bin, [config, "--policy", policy, *proto], os.path.join(tmp, f"{name}_{test}_cfg.h5"))
            for k in own["eval"]:
                if not np.array_equal(own["eval"][k][()], given["eval"][k][()]):
                    sys.exit(f"ship_models: {name} {test}: /eval/{k} differs between the embedded config and "
                             f"{config}: the run is not that config's experiment")
            sc = scores(os.path.join(tmp, f"{name}_{test}.h5"))
            rows.append({
                "policy": os.path.relpath(policy, ROOT), "method": method, "env": own.attrs["scenario"].decode(),
                "config": os.path.relpath(os.path.abspath(config), ROOT), "train_seed": train_seed,
                "episodes": episodes, "commit": commit, "bytes": len(data),
                "sha256": hashlib.sha256(data).hexdigest(), "test": test, "trials": sc["trials"], "seed": a.seed,
                "success_pct": f"{sc['success_pct']:.2f}",
                **{k: f"{sc[k]:.4f}" for k in ("t_air_mean", "t_air_std", "t_under_mean", "t_under_std")},
                "collisions": sc["collisions"], "timeouts": sc["timeouts"],
                "eval_seconds": f"{secs:.2f}",
                "selected": selection["selected"] if selection else "",
                "validation_score": selection["score"] if selection else ""})
            print(f"{name} {test}: success {rows[-1]['success_pct']} %  t_air {rows[-1]['t_air_mean']}  "
                  f"t_under {rows[-1]['t_under_mean']}  ({secs:.2f} s)")
    rows.sort(key=lambda r: (r["policy"], TESTS.index(r["test"]) if r["test"] in TESTS else 9))
    with open(manifest, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=FIELDS, lineterminator="\n")
        w.writeheader()
        w.writerows(rows)
    print(f"ship_models: wrote {manifest} ({len(rows)} rows)")


if __name__ == "__main__":
    main()
