#!/usr/bin/python3
"""Sweep specs for the Snakemake workflow (workflow/Snakefile; format in docs/cluster.md "Sweep spec").

A sweep spec (configs/sweeps/*.yaml) names base experiments (files under configs/experiments/),
a grid over config keys (each point applied with `--set key=value`), training seeds, the named
tests to evaluate, and optionally eval-only baselines (the LEE rows). This module expands it into
runs and evaluations, resolves every config with `huauv config show`, and writes them into OUT:

  OUT/configs/<config>.yaml  the resolved config of each (experiment, grid point); trainings and
                             evals read it. A config that would change under an existing run
                             directory is refused (exit 2): one OUT holds one set of experiments.
  OUT/manifest.csv           every run and baseline: name, experiment, overrides, seed, run dir,
                             config, eval files

  sweep.py prepare SPEC OUT [--seeds K|A-B] [--bin HUAUV]   expand, check, write (as the Snakefile does)
  sweep.py done RUN_DIR                 write RUN_DIR/done.json once train.h5 is complete (the
                                        train rule's declared output)
  sweep.py adopt SPEC OUT SRC_RUN_DIR...  adopt finished run directories (see adopt_runs.py)

Errors in the spec name the file and key and exit with 2.
"""
import csv
import glob
import hashlib
import io
import json
import os
import re
import shutil
import subprocess
import sys

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
EXPERIMENTS = os.path.join(ROOT, "configs", "experiments")
SPEC_KEYS = {"seeds", "tests", "trials", "eval_seed", "run_name", "eval_name", "figures", "experiments",
             "baselines", "grid", "resources", "keep_checkpoints_every", "reuse", "select"}
EXP_KEYS = {"name", "experiment", "set", "runtime", "mem_mb", "threads", "fill_cores", "cost"}  # plus free name fields (method, env)
BASELINE_KEYS = {"experiment", "eval_name", "set", "tests"}
DEFAULT_RUNTIME_MIN = 60
DEFAULT_MEM_MB = 1000
MAX_THREADS = 256  # huauv's bound on --threads


class SpecError(Exception):
    """A bad sweep spec or a refused OUT; the CLI exits with 2."""


def default_bin():
    return os.environ.get("HUAUV_BIN") or os.path.join(ROOT, "build", "apps", "huauv")


def parse_seeds(v, where):
    """An int K (seeds 0..K-1), a range "A-B" (inclusive) or a list of ints."""
    if isinstance(v, bool):
        raise SpecError(f"{where}: seeds must be a count, a range A-B or a list, not {v!r}")
    if isinstance(v, int):
        if v < 1:
            raise SpecError(f"{where}: seeds must be at least 1, not {v}")
        return list(range(v))
    if isinstance(v, str):
        m = re.fullmatch(r"\s*(\d+)\s*-\s*(\d+)\s*", v)
        if m and int(m.group(1)) <= int(m.group(2)):
            return list(range(int(m.group(1)), int(m.group(2)) + 1))
        if v.strip().isdigit():
            return parse_seeds(int(v), where)
    if isinstance(v, list) and v and all(isinstance(s, int) and not isinstance(s, bool) and s >= 0 for s in v):
        if len(set(v)) != len(v):
            raise SpecError(f"{where}: seeds {v} repeat a seed")
        return list(v)
    raise SpecError(f"{where}: seeds must be a count, a range A-B or a list of seeds, not {v!r}")


def set_value(v):
    """A grid value as the VALUE of `--set key=VALUE` (YAML; JSON is YAML)."""
    return v if isinstance(v, str) else json.dumps(v)


def name_value(v):
    s = "x".join(map(str, v)) if isinstance(v, list) else str(v).lower() if isinstance(v, bool) else str(v)
    return re.sub(r"[^A-Za-z0-9.+=-]", "_", s)


def grid_points(grid, where):
    """The cartesian product of the grid, in the spec's key order: [[(key, value), ...], ...]."""
    if grid is None:
        return [[]]
    if not isinstance(grid, dict) or not grid:
        raise SpecError(f"{where}: grid must map config keys to lists of values")
    pts = [[]]
    for k, vals in grid.items():
        if not isinstance(vals, list) or not vals:
            raise SpecError(f"{where}: grid.{k} must be a non-empty list of values")
        pts = [p + [(k, v)] for p in pts for v in vals]
    return pts


def override_tag(point):
    """'-critic_loss=mse' for [('agent.critic_loss', 'mse')]: the last key component, unless two
    keys of the grid share it."""
    lasts = [k.split(".")[-1] for k, _ in point]
    return "".join(f"-{(k if lasts.count(k.split('.')[-1]) > 1 else k.split('.')[-1])}={name_value(v)}"
                   for k, v in point)


def fmt(template, fields, where):
    try:
        s = template.format(**fields)
    except (KeyError, IndexError, ValueError) as e:
        raise SpecError(f"{where}: template {template!r} uses an unknown field {e} "
                        f"(known: {', '.join(sorted(fields))})")
    if not re.fullmatch(r"[A-Za-z0-9._+=-]+", s):
        raise SpecError(f"{where}: name {s!r} from {template!r} may hold only letters, digits and ._+=-")
    return s


def parse_select(sel, where):
    """select: {pairs: N, seed: S, edge_fraction: F} (docs/navigator.md): each run's checkpoint is chosen
    on N validation pairs a direction with `huauv select` (F of their ends along the walls, default 0),
    and its tests fly train/<run>/selected.bin; left out, the final checkpoint.bin."""
    if sel is None:
        return None
    if not isinstance(sel, dict) or set(sel) - {"pairs", "seed", "edge_fraction"}:
        raise SpecError(f"{where}: select takes pairs (per direction), seed and edge_fraction, "
                        f"e.g. select: {{pairs: 50, seed: 777}}")
    out = {"pairs": sel.get("pairs", 50), "seed": sel.get("seed", 777)}
    for k, v in out.items():
        if isinstance(v, bool) or not isinstance(v, int) or v < (1 if k == "pairs" else 0):
            raise SpecError(f"{where}: select: {k} must be a {'positive' if k == 'pairs' else 'non-negative'} integer, not {v!r}")
    f = sel.get("edge_fraction", 0)
    if isinstance(f, bool) or not isinstance(f, (int, float)) or not 0 <= f <= 1:
        raise SpecError(f"{where}: select: edge_fraction must be a number in [0, 1], not {f!r}")
    out["edge_fraction"] = f
    return out


def load_spec(path):
    try:
        with open(path) as f:
            spec = yaml.safe_load(f)
    except OSError as e:
        raise SpecError(f"sweep spec {path}: {e.strerror}")
    except yaml.YAMLError as e:
        raise SpecError(f"sweep spec {path}: not valid YAML: {e}")
    if not isinstance(spec, dict):
        raise SpecError(f"sweep spec {path}: must be a mapping of keys")
    unknown = set(spec) - SPEC_KEYS
    if unknown:
        raise SpecError(f"sweep spec {path}: unknown key {sorted(unknown)[0]!r} (known: {', '.join(sorted(SPEC_KEYS))})")
    if not spec.get("experiments") and not spec.get("baselines"):
        raise SpecError(f"sweep spec {path}: needs experiments (trained) or baselines (evaluated only)")
    return spec


def experiment_path(rel, where):
    p = os.path.normpath(os.path.join(EXPERIMENTS, str(rel)))
    if not os.path.isfile(p):
        raise SpecError(f"{where}: experiment {rel!r}: no file configs/experiments/{rel}")
    return p


def positive_int(spec, key, default, where):
    v = spec.get(key, default)
    if isinstance(v, bool) or not isinstance(v, int) or v < (0 if key == "keep_checkpoints_every" else 1):
        raise SpecError(f"{where}: {key} must be a {'non-negative' if key == 'keep_checkpoints_every' else 'positive'} integer, not {v!r}")
    return v


def strip_comments(text):
    return "".join(ln for ln in text.splitlines(True) if not ln.startswith("#"))


def config_show(bin_, cfg, sets=(), stored=False):
    cmd = [bin_, "config", "show", cfg] + (["--stored"] if stored else []) + \
        [a for k, v in sets for a in ("--set", f"{k}={set_value(v)}")]
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SpecError(f"{' '.join(cmd)}: {r.stderr.strip() or r.stdout.strip()}")
    return strip_comments(r.stdout)


def expand(spec_path, bin_, seeds=None):
    """The plan of a sweep: configs, runs, evals (resolving every config once)."""
    spec = load_spec(spec_path)
    where = f"sweep spec {spec_path}"
    seed_list = parse_seeds(seeds if seeds is not None else spec.get("seeds", 1), where if seeds is None else "--seeds")
    tests = spec.get("tests", ["air_water", "water_air"])
    if not isinstance(tests, list) or not tests or not all(isinstance(t, str) and re.fullmatch(r"\w+", t) for t in tests):
        raise SpecError(f"{where}: tests must be a list of named tests, e.g. [air_water, water_air]")
    trials = positive_int(spec, "trials", 100, where)
    eval_seed = positive_int(spec, "eval_seed", 1000, where)
    keep = positive_int(spec, "keep_checkpoints_every", 0, where)
    res = spec.get("resources") or {}
    if not isinstance(res, dict) or set(res) - {"runtime", "mem_mb", "threads", "fill_cores"}:
        raise SpecError(f"{where}: resources takes runtime (minutes), mem_mb, threads and fill_cores")
    run_tpl = spec.get("run_name", "{name}{overrides}_s{seed}")
    eval_tpl = spec.get("eval_name", "{run}_{test}")
    points = grid_points(spec.get("grid"), where)
    select = parse_select(spec.get("select"), where)
    plan = {"spec": os.path.abspath(spec_path), "configs": {}, "runs": {}, "evals": {}, "kept": {}, "select": select,
            "figures": spec.get("figures"), "trials": trials, "eval_seed": eval_seed, "tests": tests,
            "reuse": []}
    if plan["figures"] not in (None, "table2"):
        raise SpecError(f"{where}: figures must be table2 (scripts/publish/plot_figures.py) or left out")

    def add_config(cid, exp, sets, trained, w):
        try:
            text = config_show(bin_, exp, sets)
        except SpecError as e:
            raise SpecError(f"{w}: {e}")
        old = plan["configs"].get(cid)
        if old and old["text"] != text:
            raise SpecError(f"{where}: two experiments give the config name {cid!r} with different configs")
        plan["configs"][cid] = {"text": text, "experiment": exp, "sets": sets, "trained": trained}
        return text

    for i, e in enumerate(spec.get("experiments") or []):
        w = f"{where}: experiments[{i}]"
        if not isinstance(e, dict) or "experiment" not in e:
            raise SpecError(f"{w}: needs experiment: FILE (under configs/experiments/)")
        exp = experiment_path(e["experiment"], w)
        extra = e.get("set") or {}
        if not isinstance(extra, dict):
            raise SpecError(f"{w}: set must map config keys to values")
        name = str(e.get("name", os.path.splitext(os.path.basename(exp))[0]))
        runtime = e.get("runtime", res.get("runtime", DEFAULT_RUNTIME_MIN))
        mem = e.get("mem_mb", res.get("mem_mb", DEFAULT_MEM_MB))
        threads = e.get("threads", res.get("threads", 1))
        for k, v in (("runtime", runtime), ("mem_mb", mem), ("threads", threads)):
            if isinstance(v, bool) or not isinstance(v, int) or v < 1:
                raise SpecError(f"{w}: {k} must be a positive integer, not {v!r}")
        if threads > MAX_THREADS:
            raise SpecError(f"{w}: threads must be in [1, {MAX_THREADS}] (huauv's compute.threads), not {threads}")
        # Local runs only: up to this many threads while the other trainings leave cores free.
        fill = e.get("fill_cores", res.get("fill_cores", 0))
        if isinstance(fill, bool) or not isinstance(fill, int) or not 0 <= fill <= MAX_THREADS:
            raise SpecError(f"{w}: fill_cores must be an integer in [0, {MAX_THREADS}] (huauv's compute.fill_cores), "
                            f"not {fill!r}")
        # Expected minutes of one training: the longest start first (longest_first.py).
        cost = e.get("cost", runtime)
        if isinstance(cost, bool) or not isinstance(cost, (int, float)) or not 0 < cost < float("inf"):
            raise SpecError(f"{w}: cost must be a positive number of minutes, not {cost!r}")
        fields0 = {k: v for k, v in e.items() if k not in EXP_KEYS}
        for point in points:
            sets = list(extra.items()) + point
            tag = override_tag(point)
            cid = fmt("{name}{overrides}", {"name": name, "overrides": tag}, w)
            text = add_config(cid, exp, sets, True, w)
            episodes = int(yaml.safe_load(text)["train"]["episodes"])
            for seed in seed_list:
                fields = dict(fields0, name=name, overrides=tag, seed=seed)
                run = fmt(run_tpl, fields, f"{where}: run_name")
                if run in plan["runs"]:
                    raise SpecError(f"{where}: run_name {run_tpl!r} gives {run!r} twice; add {{overrides}} or {{seed}}")
                plan["runs"][run] = {"config": cid, "seed": seed, "experiment": e["experiment"],
                                     "overrides": ";".join(f"{k}={set_value(v)}" for k, v in sets),
                                     "runtime": runtime, "mem_mb": mem, "threads": threads, "fill_cores": fill, "cost": cost,
                                     "keep": keep,
                                     "evals": []}
                for t in tests:
                    ev = fmt(eval_tpl, dict(fields, run=run, test=t), f"{where}: eval_name")
                    if ev in plan["evals"]:
                        raise SpecError(f"{where}: eval_name {eval_tpl!r} gives {ev!r} twice")
                    plan["evals"][ev] = {"config": cid, "run": run, "test": t}
                    plan["runs"][run]["evals"].append(f"eval/{ev}.h5")
                if keep:
                    for ep in range(keep, episodes + 1, keep):
                        for t in tests:
                            kname = f"{run}/ep{ep:05d}_{t}"
                            plan["kept"][kname] = {"config": cid, "run": run, "test": t, "episode": ep}
    for i, b in enumerate(spec.get("baselines") or []):
        w = f"{where}: baselines[{i}]"
        if not isinstance(b, dict) or "experiment" not in b or set(b) - BASELINE_KEYS:
            raise SpecError(f"{w}: needs experiment: FILE and eval_name: NAME (optional: set, tests)")
        exp = experiment_path(b["experiment"], w)
        ev = fmt(str(b.get("eval_name", os.path.splitext(os.path.basename(exp))[0])), {}, w)
        sets = list((b.get("set") or {}).items())
        add_config(ev, exp, sets, False, w)
        if ev in plan["evals"]:
            raise SpecError(f"{w}: eval_name {ev!r} is taken")
        # A baseline flies its config's own test unless tests are given.
        for t in (b.get("tests") or [None]):
            name = ev if t is None else f"{ev}_{t}"
            plan["evals"][name] = {"config": ev, "run": None, "test": t, "experiment": b["experiment"],
                                   "overrides": ";".join(f"{k}={set_value(v)}" for k, v in sets)}
    base = os.path.dirname(os.path.abspath(spec_path))
    for pat in spec.get("reuse") or []:
        found = sorted(glob.glob(os.path.join(base, os.path.expanduser(str(pat)))))
        plan["reuse"] += [p for p in found if os.path.isdir(p)]
    return plan


def write_if_changed(path, text):
    """Atomic, and only when the content differs: unchanged files keep their mtime, so Snakemake
    sees nothing new to run."""
    try:
        with open(path) as f:
            if f.read() == text:
                return False
    except OSError:
        pass
    tmp = f"{path}.tmp{os.getpid()}"
    with open(tmp, "w") as f:
        f.write(text)
    os.replace(tmp, path)
    return True


def prepare(spec_path, out, bin_, seeds=None):
    """Expand the sweep, refuse a changed config of a trained experiment, write OUT/configs and
    OUT/manifest.csv, adopt the spec's reuse directories. Returns the plan."""
    plan = expand(spec_path, bin_, seeds)
    cdir = os.path.join(out, "configs")
    # Check everything before writing anything, so a refused run changes nothing.
    for cid, c in plan["configs"].items():
        dst = os.path.join(cdir, cid + ".yaml")
        if not c["trained"] or not os.path.exists(dst):
            continue
        with open(dst) as f:
            old = strip_comments(f.read())
        # A directory of the older script may hold an unresolved file: the same experiment when
        # it resolves to the same config.
        if old != c["text"] and config_show(bin_, dst) != c["text"]:
            raise SpecError(f"{dst} differs from the config this run would use now "
                            f"(configs/experiments/{os.path.relpath(c['experiment'], EXPERIMENTS)}"
                            f"{''.join(f' --set {k}={set_value(v)}' for k, v in c['sets'])}, sweep {spec_path}); "
                            f"use a new OUT, or delete {out} to start over")
    os.makedirs(cdir, exist_ok=True)
    for sub in ("train", "eval", "logs"):
        os.makedirs(os.path.join(out, sub), exist_ok=True)
    for cid, c in plan["configs"].items():
        dst = os.path.join(cdir, cid + ".yaml")
        if os.path.exists(dst) and c["trained"]:
            with open(dst) as f:
                if strip_comments(f.read()) != c["text"]:
                    continue  # an older file that resolves to the same config: keep it (and its mtime)
        write_if_changed(dst, c["text"])
    write_if_changed(os.path.join(out, "manifest.csv"), manifest(plan))
    # (Each parse of the Snakefile, also in each SLURM job, comes here: once every run is
    # finished there is nothing left to adopt, and the sources are not read again.)
    if plan["reuse"] and any(not os.path.exists(os.path.join(out, "train", r, "done.json")) for r in plan["runs"]):
        adopt(plan, out, bin_, plan["reuse"], log=lambda m: print(m, file=sys.stderr))
    return plan


def manifest(plan):
    s = io.StringIO()
    w = csv.writer(s, lineterminator="\n")
    w.writerow(["kind", "name", "experiment", "overrides", "seed", "run_dir", "config", "evals"])
    for run, r in plan["runs"].items():
        w.writerow(["train", run, r["experiment"], r["overrides"], r["seed"], f"train/{run}",
                    f"configs/{r['config']}.yaml", " ".join(r["evals"])])
    for ev, e in plan["evals"].items():
        if e["run"] is None:
            w.writerow(["baseline", ev, e["experiment"], e["overrides"], "", "", f"configs/{e['config']}.yaml",
                        f"eval/{ev}.h5"])
    return s.getvalue()


def train_state(run_dir):
    """(complete, episodes, seed) of RUN_DIR/train.h5, or None when there is none."""
    os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
    import h5py
    p = os.path.join(run_dir, "train.h5")
    if not os.path.isfile(p):
        return None
    with h5py.File(p, "r") as f:
        a = f.attrs
        return (int(a.get("complete", 0)) == 1, int(a.get("episodes_completed", -1)),
                int(yaml.safe_load(a["config"])["seed"]) if "config" in a else None)


def write_done(run_dir, extra=None):
    """RUN_DIR/done.json, the train rule's only declared output: written last and atomically, so
    Snakemake never deletes the checkpoint or train.h5 of an interrupted run."""
    st = train_state(run_dir)
    if st is None or not st[0]:
        sys.exit(f"sweep done: {run_dir}/train.h5 is missing or not complete")
    with open(os.path.join(run_dir, "config.yaml")) as f:
        cfg = f.read()
    d = {"run": os.path.basename(os.path.normpath(run_dir)), "seed": st[2], "episodes_completed": st[1],
         "config_sha256": hashlib.sha256(strip_comments(cfg).encode()).hexdigest(),
         "resumed_at": [int(m) for m in re.findall(r"^# resumed at episode (\d+)", cfg, re.M)]}
    d.update(extra or {})
    write_if_changed(os.path.join(run_dir, "done.json"), json.dumps(d, indent=1) + "\n")
    return d


def training_identity(d):
    """A resolved config (a dict) as the training it describes: without the keys a training does
    not depend on, as `huauv train --resume` compares them (config_identity in
    lib/experiment/train/train.cpp), but with train.episodes kept (a shorter run is not the same run)."""
    d = json.loads(json.dumps(d))
    d.get("train", {}).pop("keep_checkpoints_every", None)  # an output option (docs/usage.md)
    d.get("scenario", {}).pop("tests", None)  # labels of poses; start and target stay
    d.get("scenario", {}).pop("test", None)
    d.get("lee", {}).pop("reference_speed", None)  # the Lee baseline's reference, its default changed
    return json.dumps(d, sort_keys=True)


def adopt(plan, out, bin_, srcs, link=False, log=print):
    """Copy (or, with link, symlink the checkpoints of) finished run directories whose resolved
    config and seed equal a run of the plan into OUT/train/<run>/, with its done marker, so the
    workflow does not train them again. Returns the number adopted."""
    by_cfg = {}
    for run, r in plan["runs"].items():
        d = yaml.safe_load(plan["configs"][r["config"]]["text"])
        d["seed"] = r["seed"]
        by_cfg.setdefault(training_identity(d), []).append(run)
    n = 0
    for src in srcs:
        src = os.path.abspath(src)
        st = train_state(src)
        if st is None or not os.path.isfile(os.path.join(src, "config.yaml")):
            log(f"adopt: {src}: no train.h5/config.yaml, not a run directory; skipped")
            continue
        if not st[0] or not os.path.isfile(os.path.join(src, "checkpoint.bin")):
            log(f"adopt: {src}: training not finished (train.h5 not complete); skipped")
            continue
        # A run's config.yaml, maybe written by an older binary (its sentinels, no named tests).
        d = yaml.safe_load(config_show(bin_, os.path.join(src, "config.yaml"), stored=True))
        runs = by_cfg.get(training_identity(d))
        if not runs:
            log(f"adopt: {src}: its config and seed {d.get('seed')} match no run of {plan['spec']}; skipped")
            continue
        for run in runs:
            dst = os.path.join(out, "train", run)
            keep = plan["runs"][run]["keep"]
            missing = [k for k in plan["kept"] if plan["kept"][k]["run"] == run and not os.path.isfile(
                os.path.join(src, "checkpoints", f"ep{plan['kept'][k]['episode']:05d}.bin"))]
            if missing:
                log(f"adopt: {src}: lacks the checkpoints kept every {keep} episodes that {plan['spec']} "
                    f"evaluates (checkpoints/ep{plan['kept'][missing[0]]['episode']:05d}.bin); skipped")
                continue
            if os.path.exists(os.path.join(dst, "done.json")):
                log(f"adopt: {run}: already finished in {dst}; kept")
                continue
            if os.path.exists(dst) and os.listdir(dst):
                log(f"adopt: {run}: {dst} holds a started training; kept (delete it to adopt {src})")
                continue
            tmp = dst + ".adopt.tmp"
            shutil.rmtree(tmp, ignore_errors=True)
            os.makedirs(tmp)
            for dp, dns, fns in os.walk(src):
                rel = os.path.relpath(dp, src)
                os.makedirs(os.path.join(tmp, rel), exist_ok=True)
                for fn in fns:
                    if fn in (".lock", "done.json") or fn.endswith(".partial"):
                        continue
                    s, t = os.path.join(dp, fn), os.path.join(tmp, rel, fn)
                    # Checkpoints are replaced by rename, never written in place: a symlink
                    # to them is safe even if the run were resumed; train.h5 is appended to.
                    if link and fn.endswith(".bin"):
                        os.symlink(s, t)
                    else:
                        shutil.copy2(s, t)
            write_done(tmp, {"run": run, "adopted_from": src})
            if os.path.isdir(dst):
                os.rmdir(dst)
            os.replace(tmp, dst)
            log(f"adopt: {run} <- {src}")
            n += 1
    return n


def main(argv):
    import argparse
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    p = sub.add_parser("prepare")
    p.add_argument("spec")
    p.add_argument("out")
    p.add_argument("--seeds")
    p.add_argument("--bin", default=default_bin())
    d = sub.add_parser("done")
    d.add_argument("run_dir")
    a = sub.add_parser("adopt")
    a.add_argument("spec")
    a.add_argument("out")
    a.add_argument("src", nargs="+")
    a.add_argument("--link", action="store_true")
    a.add_argument("--seeds")
    a.add_argument("--bin", default=default_bin())
    args = ap.parse_args(argv)
    try:
        if args.cmd == "prepare":
            plan = prepare(args.spec, os.path.abspath(args.out), args.bin, args.seeds)
            print(f"sweep: {len(plan['runs'])} runs, {len(plan['evals'])} evals -> {args.out}/manifest.csv")
        elif args.cmd == "done":
            write_done(args.run_dir)
        else:
            plan = prepare(args.spec, os.path.abspath(args.out), args.bin, args.seeds)
            n = adopt(plan, os.path.abspath(args.out), args.bin, args.src, link=args.link)
            print(f"adopt: {n} run(s) adopted into {args.out}/train")
    except SpecError as e:
        print(f"sweep: {e}", file=sys.stderr)
        return 2
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
