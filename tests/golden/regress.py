#!/usr/bin/python3
"""Bit-identity regression test: runs a fixed set of huauv jobs and compares a SHA-256 of every
HDF5 dataset they write (wall-clock columns excluded) with tests/golden/hashes.json.

  regress.py BIN WORKDIR            compare (CTest)
  regress.py BIN WORKDIR --update   rewrite hashes.json; only for a change meant to alter
                                    results, and the commit message must say so

The jobs: the --quick Table II pipeline (four tiny trainings, 12 evaluations, the full LEE
configs), a Lee eval, and short DDPG and SAC trainings at the `results` preset sizes with an
eval of each checkpoint.

Deliberate updates of hashes.json (say why here and in the commit):
  - task.rng_streams 2 (issue 31, section 4): the fixed-start goal sampler got a stream of its
    own instead of the wind's, so every training and the eval of its checkpoint changed (the six
    trainings, their ten evals); the Lee evals (lee.h5, quick/eval/*_lee.h5) did not."""
import hashlib, json, os, shutil, subprocess, sys
import h5py, numpy as np

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
REF = os.path.join(ROOT, "tests", "golden", "hashes.json")
SKIP = {"wall_time", "wall_time_s"}
# Root attributes that are results (numbers), not provenance.
ATTRS = ("seed", "start", "target", "success_pct", "trials_completed", "episodes_completed")


def digest(path):
    out = {}
    with h5py.File(path, "r") as f:
        for a in ATTRS:
            if a in f.attrs:
                out["@" + a] = hashlib.sha256(np.asarray(f.attrs[a]).tobytes()).hexdigest()[:16]
        def visit(name, obj):
            if isinstance(obj, h5py.Dataset) and name.split("/")[-1] not in SKIP:
                d = obj[()]
                h = hashlib.sha256(f"{d.dtype.str}{d.shape}".encode())
                h.update(np.ascontiguousarray(d).tobytes())
                out[name] = h.hexdigest()[:16]
        f.visititems(visit)
    return out


def run(*cmd):
    r = subprocess.run([str(c) for c in cmd], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit(f"regress: {' '.join(map(str, cmd))} exited {r.returncode}:\n{r.stdout[-3000:]}")


def jobs(bin_, w):
    env = dict(os.environ, HUAUV_BIN=bin_)
    q = os.path.join(w, "quick")
    r = subprocess.run([os.path.join(ROOT, "scripts", "reproduce_table2.sh"), "--quick", "--out", q],
                       env=env, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
    if r.returncode != 0:
        sys.exit(f"regress: reproduce_table2.sh --quick exited {r.returncode}:\n{r.stdout[-3000:]}")
    files = {}
    for sub in ("eval", "train"):
        for dp, _, fs in os.walk(os.path.join(q, sub)):
            for fn in fs:
                if fn.endswith(".h5"):
                    p = os.path.join(dp, fn)
                    files["quick/" + os.path.relpath(p, q)] = p
    c = lambda *p: os.path.join(ROOT, "configs", *p)
    run(bin_, "eval", c("experiments", "table2", "lee_env2_air_water.yaml"), "--trials", 3, "--seed", 7, "--out", os.path.join(w, "lee.h5"))
    files["lee.h5"] = os.path.join(w, "lee.h5")
    for name, cfg, eps, start, target in (
            ("ddpg", c("experiments", "table2", "ddpg_env1.yaml"), 14, "2,3,-1", "0,0,2.5"),
            ("sac", c("experiments", "table2", "sac_env2.yaml"), 14, "0,0,2.5", "3.6,-2.4,-1")):
        d = os.path.join(w, name)
        run(bin_, "train", cfg, "--episodes", eps, "--seed", 3, "--out", d)
        run(bin_, "eval", cfg, "--checkpoint", os.path.join(d, "checkpoint.bin"), "--start", start,
            "--target", target, "--trials", 2, "--seed", 1000, "--out", os.path.join(w, name + "_eval.h5"))
        files[name + "/train.h5"] = os.path.join(d, "train.h5")
        files[name + "_eval.h5"] = os.path.join(w, name + "_eval.h5")
    return {k: digest(v) for k, v in sorted(files.items())}


def main():
    if len(sys.argv) < 3:
        sys.exit(__doc__)
    bin_, w = os.path.abspath(sys.argv[1]), os.path.abspath(sys.argv[2])
    shutil.rmtree(w, ignore_errors=True)
    os.makedirs(w)
    got = jobs(bin_, w)
    if "--update" in sys.argv[3:]:
        with open(REF, "w") as f:
            json.dump(got, f, indent=1, sort_keys=True)
            f.write("\n")
        print(f"regress: wrote {REF} ({sum(map(len, got.values()))} datasets in {len(got)} files)")
        return
    with open(REF) as f:
        ref = json.load(f)
    bad = []
    for fn in sorted(set(ref) | set(got)):
        r, g = ref.get(fn), got.get(fn)
        if r is None or g is None:
            bad.append(f"{fn}: {'missing now' if g is None else 'not in the reference'}")
            continue
        for k in sorted(set(r) | set(g)):
            if r.get(k) != g.get(k):
                bad.append(f"{fn}:{k}: {r.get(k)} -> {g.get(k)}")
    if bad:
        print("regress: results differ from tests/golden/hashes.json:\n  " + "\n  ".join(bad))
        print("If the change is meant to alter results, rerun with --update and say so in the commit.")
        sys.exit(1)
    print(f"regress: {sum(map(len, got.values()))} datasets in {len(got)} files bit-identical")


if __name__ == "__main__":
    main()
