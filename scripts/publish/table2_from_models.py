#!/usr/bin/python3
"""Table II from the shipped policies (models/, models/manifest.csv), in one command, no training.

  table2_from_models.py OUT [--models models] [--only NAME ...] [--bin build/apps/huauv] [--no-lee]

For each policy the manifest lists (or each NAME, e.g. ddpg_env1_s2), both of its tests with the
Table II protocol (docs/model.md §5: 100 trials, seeds 1000-1099):
  huauv eval --policy MODELS/NAME.policy --test TEST --trials 100 --seed 1000
into OUT/eval/env{N}_{test}_{method}_s{seed}.h5, the workflow's layout (scripts/reproduce_table2.sh);
the four LEE rows from configs/experiments/table2/lee_env*.yaml into OUT/eval/env{N}_{test}_lee.h5
unless --no-lee; then `huauv report OUT --out OUT` (OUT/table2.md, table2.csv, table2_seeds.csv,
provenance.md). The report covers every file in OUT/eval, also those of earlier calls.

Each evaluation must reproduce its manifest row: the success count exactly, collisions and
time-outs exactly, the means and SDs of t_air and t_under to the manifest's 4 decimals. If one
differs, the script stops with exit 1 naming the policy and test, and writes no report.

A complete eval file (attribute complete == 1, same test and protocol) is reused, so a rerun is
fast; one that no longer matches the manifest (a policy shipped again) is evaluated again. Each
evaluation is written to OUT/eval/NAME.h5.tmp and renamed once checked, so a killed run leaves
nothing that looks finished.

Exit codes: 0 done; 1 an evaluation differs from the manifest, or huauv failed; 2 bad input (an
unknown --only name, a missing models dir or manifest, a manifest row whose file is missing or
differs from its sha256).
"""
import argparse
import csv
import hashlib
import os
import re
import subprocess
import sys

import h5py
import numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
TESTS = ["air_water", "water_air"]
TRIALS, SEED = 100, 1000  # the Table II protocol
NEEDED = ["policy", "method", "env", "train_seed", "sha256", "test", "trials", "seed", "success_pct",
          "t_air_mean", "t_air_std", "t_under_mean", "t_under_std", "collisions", "timeouts"]
TIMES = ["t_air_mean", "t_air_std", "t_under_mean", "t_under_std"]


def refuse(msg):
    print(f"table2_from_models: {msg}", file=sys.stderr)
    sys.exit(2)


def fail(msg):
    print(f"table2_from_models: {msg}", file=sys.stderr)
    sys.exit(1)


def policy_name(path):
    return os.path.splitext(os.path.basename(path))[0]


def read_manifest(models):
    """{name: {"file", "method", "env", "seed", "rows": {test: row}}} in manifest order."""
    if not os.path.isdir(models):
        refuse(f"--models {models}: no such directory")
    manifest = os.path.join(models, "manifest.csv")
    if not os.path.isfile(manifest):
        refuse(f"{manifest}: no manifest (models/manifest.csv lists the shipped policies)")
    with open(manifest, newline="") as f:
        rd = csv.DictReader(f)
        missing = [c for c in NEEDED if c not in (rd.fieldnames or [])]
        if missing:
            refuse(f"{manifest}: missing column(s) {', '.join(missing)}")
        lines = list(rd)
    policies = {}
    for no, r in enumerate(lines, start=2):
        where = f"{manifest}:{no}"
        name = policy_name(r["policy"])
        env = re.fullmatch(r"env(\d+)", r["env"])
        if not env:
            refuse(f"{where}: env '{r['env']}' is not envN")
        if r["test"] not in TESTS:
            refuse(f"{where}: test '{r['test']}' is not one of {', '.join(TESTS)}")
        if r["trials"] != str(TRIALS) or r["seed"] != str(SEED):
            refuse(f"{where}: {name} {r['test']} was scored with {r['trials']} trials from seed {r['seed']}, "
                   f"not the Table II protocol ({TRIALS} from {SEED})")
        p = policies.setdefault(name, {"file": os.path.join(models, os.path.basename(r["policy"])), "method": r["method"],
                                       "env": env.group(1), "seed": r["train_seed"], "sha256": r["sha256"], "rows": {}})
        if (p["method"], p["env"], p["seed"], p["sha256"]) != (r["method"], env.group(1), r["train_seed"], r["sha256"]):
            refuse(f"{where}: {name}'s rows disagree on method, env, train_seed or sha256")
        if r["test"] in p["rows"]:
            refuse(f"{where}: a second {r['test']} row for {name}")
        p["rows"][r["test"]] = r
    for name, p in policies.items():
        for t in TESTS:
            if t not in p["rows"]:
                refuse(f"{manifest}: {name} has no {t} row")
    return manifest, policies


def scores(path):
    """The manifest's score columns of an eval file (scripts/publish/ship_models.py writes them from this)."""
    with h5py.File(path, "r") as f:
        ta, tu = f["eval/t_air"][()], f["eval/t_under"][()]
        su, oc = f["eval/success"][()], f["eval/outcome"][()]
    # The population std, as `huauv eval`, `huauv report` and the manifest have it.
    return {"successes": int((su > 0.5).sum()), "trials": len(su), "success_pct": 100.0 * su.mean(),
            "t_air_mean": ta.mean(), "t_air_std": ta.std(), "t_under_mean": tu.mean(), "t_under_std": tu.std(),
            "collisions": int((oc == 1).sum()), "timeouts": int((oc == 2).sum())}


def differences(path, row):
    """The columns in which the eval file at path differs from its manifest row, as text."""
    s = scores(path)
    out = []
    want = round(float(row["success_pct"]) * TRIALS / 100)
    if s["trials"] != TRIALS or s["successes"] != want:
        out.append(f"success {s['successes']}/{s['trials']} ({s['success_pct']:.2f} %), "
                   f"the manifest {want}/{TRIALS} ({row['success_pct']} %)")
    for k in ["collisions", "timeouts"]:
        if s[k] != int(row[k]):
            out.append(f"{k} {s[k]}, the manifest {row[k]}")
    for k in TIMES:
        # The manifest holds 4 decimals: equal means within half of the last one.
        if not abs(s[k] - float(row[k])) <= 0.5e-4 + 1e-9:
            out.append(f"{k} {s[k]:.4f}, the manifest {row[k]}")
    return out


def read_object(_, o):
    """Reads an object's attributes and data (visititems: returns None, or the walk stops)."""
    for k in o.attrs:
        o.attrs[k]
    if isinstance(o, h5py.Dataset):
        o[()]


def reusable(path, test, method, scenario, policy_file):
    """A finished eval of this test and protocol (and of this policy, for a DRL row)."""
    if not os.path.isfile(path):
        return False
    try:
        with h5py.File(path, "r") as f:
            a = f.attrs
            # String attributes are bytes in huauv's files (fixed-length), str in older ones.
            s = lambda k: a[k].decode() if isinstance(a.get(k), bytes) else a.get(k)
            ok = (s("kind") == "eval" and a.get("complete") == 1 and s("test") == test
                  and s("method") == method and s("scenario") == scenario
                  and a.get("seed") == SEED and a.get("trials_completed") == TRIALS)
            if ok and policy_file:
                ok = os.path.basename(str(s("checkpoint") or "")) == os.path.basename(policy_file)
            # Everything reads: damaged bytes fail a checksum, and the file is made again.
            if ok:
                read_object("/", f)
                f.visititems(read_object)
            return bool(ok)
    except (OSError, KeyError, ValueError, RuntimeError):  # not HDF5, truncated, damaged, odd attributes
        return False


def evaluate(binary, args, final):
    """huauv eval ARGS into FINAL.tmp (the .tmp name keeps it out of huauv report's *.h5)."""
    tmp = final + ".tmp"
    if os.path.exists(tmp):
        os.remove(tmp)
    cmd = [binary, "eval", *args, "--trials", str(TRIALS), "--seed", str(SEED), "--out", tmp]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} failed (rc {r.returncode}):\n{r.stdout}{r.stderr}")
    return tmp


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", metavar="OUT")
    ap.add_argument("--models", default=os.path.join(ROOT, "models"))
    ap.add_argument("--only", nargs="+", action="extend", metavar="NAME", help="policies by name, e.g. ddpg_env1_s2")
    ap.add_argument("--bin", default=os.environ.get("HUAUV_BIN", os.path.join(ROOT, "build/apps/huauv")))
    ap.add_argument("--no-lee", action="store_true", help="skip the four LEE rows")
    a = ap.parse_args()

    # All input is checked before OUT is touched.
    manifest, policies = read_manifest(a.models)
    if a.only:
        chosen = []
        for n in a.only:
            n = policy_name(n)  # also accepts NAME.policy or models/NAME.policy
            if n not in policies:
                refuse(f"--only {n}: not in {manifest} (it lists {', '.join(policies) or 'nothing'})")
            if n not in chosen:
                chosen.append(n)
    else:
        chosen = list(policies)
    unlisted = sorted(f for f in os.listdir(a.models) if f.endswith(".policy") and policy_name(f) not in policies)
    if unlisted and not a.only:
        print(f"table2_from_models: not in {manifest}, skipped: {', '.join(unlisted)}", file=sys.stderr)
    jobs = []  # (label, test, eval args, output name, manifest row or None, method, scenario, policy file)
    for n in chosen:
        p = policies[n]
        if not os.path.isfile(p["file"]):
            refuse(f"{p['file']}: missing; {manifest} lists it as {n}")
        with open(p["file"], "rb") as f:
            sha = hashlib.sha256(f.read()).hexdigest()
        if sha != p["sha256"]:
            refuse(f"{p['file']}: sha256 {sha[:12]}..., {manifest} has {p['sha256'][:12]}... "
                   f"(a Git LFS pointer, or a changed file?)")
        for t in TESTS:
            jobs.append((f"{n} {t}", t, ["--policy", p["file"], "--test", t], f"env{p['env']}_{t}_{p['method']}_s{p['seed']}.h5",
                         p["rows"][t], p["method"], f"env{p['env']}", p["file"]))
    if not a.no_lee:
        for env in ["1", "2"]:
            for t in TESTS:
                cfg = os.path.join(ROOT, f"configs/experiments/table2/lee_env{env}_{t}.yaml")
                if not os.path.isfile(cfg):
                    refuse(f"{cfg}: missing (the LEE rows' config; --no-lee skips them)")
                jobs.append((f"lee env{env} {t}", t, [cfg], f"env{env}_{t}_lee.h5", None, "lee", f"env{env}", None))
    names = [j[3] for j in jobs]
    for x in set(names):
        if names.count(x) > 1:
            refuse(f"two policies of {manifest} write OUT/eval/{x} (same method, env and train_seed)")
    if not (os.path.isfile(a.bin) and os.access(a.bin, os.X_OK)):
        refuse(f"--bin {a.bin}: not an executable (build it: scripts/build.sh)")

    eval_dir = os.path.join(a.out, "eval")
    os.makedirs(eval_dir, exist_ok=True)
    done = {"reused": 0, "evaluated": 0}
    for label, test, args, name, row, method, scenario, pfile in jobs:
        final = os.path.join(eval_dir, name)
        if reusable(final, test, method, scenario, pfile):
            if row is None or not differences(final, row):
                done["reused"] += 1
                print(f"{label}: reused {final}")
                continue
            print(f"{label}: {final} differs from {manifest}; evaluating again")
        if os.path.exists(final):
            os.remove(final)  # unfinished or stale: it is replaced, whatever the new evaluation gives
        tmp = evaluate(a.bin, args, final)
        if row is not None:
            diff = differences(tmp, row)
            if diff:
                fail(f"{label} does not reproduce its row of {manifest}: {'; '.join(diff)} (the evaluation: {tmp})")
        os.replace(tmp, final)
        done["evaluated"] += 1
        s = scores(final)
        print(f"{label}: success {s['success_pct']:.2f} %  t_air {s['t_air_mean']:.4f}  t_under {s['t_under_mean']:.4f}"
              f"{'  (as the manifest)' if row is not None else ''} -> {final}")
    others = sorted(set(f for f in os.listdir(eval_dir) if f.endswith(".h5")) - set(names))
    if others:
        print(f"table2_from_models: the report also covers OUT/eval files of earlier calls: {', '.join(others)}")
    cmd = [a.bin, "report", a.out, "--out", a.out]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        fail(f"{' '.join(cmd)} failed (rc {r.returncode}):\n{r.stdout}{r.stderr}")
    print(f"table2_from_models: {done['evaluated']} evaluated, {done['reused']} reused; "
          f"huauv report wrote {os.path.join(a.out, 'table2.md')} and its CSVs")


if __name__ == "__main__":
    main()
