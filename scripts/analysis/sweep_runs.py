"""Finished training runs given on the command line, for scripts/analysis/agent_maps.py and
scripts/analysis/checkpoint_spread.py.

A run is given as one of:
- a `huauv train --out RUN` directory (RUN/config.yaml, RUN/checkpoint.bin). It counts as
  finished unless its layout says it is still training (skipped, with a message):
  - the retired seed_sweep.sh (SWEEP/train/<name>, SWEEP/configs/<method>_env<N>.yaml,
    SWEEP/.done/<name>): finished once SWEEP/.done/<name> exists;
  - the Snakemake workflow (SWEEP/train/<name>, SWEEP/manifest.csv, SWEEP/configs/<config>.yaml,
    workflow/rules/train.smk): finished once RUN/done.json exists (a run with done.json counts
    as finished in either layout);
  - any other directory: finished.
  A run is evaluated with its sweep's experiment config, as its Table II evaluation was (the
  workflow's: the config SWEEP/manifest.csv names; seed_sweep.sh's: SWEEP/configs/<group>.yaml),
  elsewhere with RUN/config.yaml.
- a policy file NAME.policy (`huauv export-policy`, docs/policy_format.md; models/*.policy), for
  runs whose directory is gone (agent_maps.py only). Method, scenario and training seed are read
  from the file's payload (its embedded config); `huauv config show` does not read policy files.
  It is evaluated with its embedded config: `huauv eval --policy FILE`, bit-identical to its
  checkpoint with the experiment config (scripts/publish/ship_models.py checks that when it ships one).

The name of a run is its directory name, or the policy file name without .policy; outputs are
named by it. Its group (one row: the seeds of one method and env) is the name without the
trailing _s<seed>, else <method>_<scenario>. A policy named METHOD_envN_sSEED, as
scripts/publish/ship_models.py names them, must agree with its payload.
Two runs of one name, or a RUN_DIR and a policy exported from it (the policy's source names the
directory), are refused with exit code 2.
"""
import csv
import os
import re
import struct
import sys

import yaml

POLICY_MAGIC, CHECKPOINT_MAGIC, POLICY_FORMAT = b"HUAUVPOL", b"HUAUVCKP", 1


def fail(msg):
    """Bad input: the message on stderr, exit code 2."""
    print(msg, file=sys.stderr)
    sys.exit(2)


class Run:
    def __init__(self, path, name, group, method, scenario, seed, config, policy=None, source=None):
        self.path, self.name, self.group = path, name, group
        self.method, self.scenario, self.seed, self.config = method, scenario, seed, config
        self.policy = policy  # the .policy file of a policy run (path is it too), else None
        self.source = source  # the run directory name a policy was exported from

    @property
    def env(self):
        """The env number of a built-in scenario (env1 -> 1), or None."""
        m = re.fullmatch(r"env(\d+)", self.scenario)
        return int(m.group(1)) if m else None


def scenario_name(cfg):
    scen = cfg.get("scenario")
    return str(scen.get("name", "?")) if isinstance(scen, dict) else str(scen)


def group_of(name, method, scenario):
    m = re.fullmatch(r"(.+)_s\d+", name)
    return m.group(1) if m else f"{method}_{scenario}"


def read_policy(path):
    """The provenance fields of a policy file's payload (docs/policy_format.md, version 1):
    method, config (text), train_seed, episodes, train_version, export_version, source.
    Only the header is checked here; `huauv eval --policy` checks the rest (checksum, network)."""
    try:
        with open(path, "rb") as f:
            data = f.read()
    except OSError as e:
        fail(f"{path}: cannot read the policy file ({e.strerror})")
    if data[:8] == CHECKPOINT_MAGIC:
        fail(f"{path}: a huauv training checkpoint, not a policy file (give its run directory)")
    if len(data) < 28 or data[:8] != POLICY_MAGIC:
        fail(f"{path}: not a huauv policy file (bad magic)")
    version, length = struct.unpack_from("<IQ", data, 8)
    if version != POLICY_FORMAT:
        fail(f"{path}: policy format version {version}, this script reads version {POLICY_FORMAT}")
    if 20 + length + 8 != len(data):
        fail(f"{path}: policy file truncated or padded (payload claims {length} bytes)")
    pos, end = 20, 20 + length

    def take(fmt):
        nonlocal pos
        if pos + struct.calcsize(fmt) > end:
            fail(f"{path}: policy payload truncated")
        v = struct.unpack_from(fmt, data, pos)[0]
        pos += struct.calcsize(fmt)
        return v

    def string():
        nonlocal pos
        n = take("<Q")
        if pos + n > end:
            fail(f"{path}: policy payload truncated")
        s = data[pos:pos + n].decode("utf-8", "replace")
        pos += n
        return s

    out = {"method": string(), "config": string(), "train_seed": take("<Q"), "episodes": take("<i")}
    for k in ("train_version", "export_version", "source"):
        out[k] = string()
    return out


def resolve_policy(arg):
    path = os.path.normpath(arg)
    if not os.path.isfile(path):
        fail(f"{arg}: policy file not found")
    p = read_policy(path)
    try:
        cfg = yaml.safe_load(p["config"])
    except yaml.YAMLError as e:
        fail(f"{arg}: its embedded config is not YAML ({e})")
    name = os.path.basename(path)[:-len(".policy")]
    scenario, seed = scenario_name(cfg), int(p["train_seed"])
    m = re.fullmatch(r"(ddpg|sac|td3)_(env\d+)_s(\d+)", name)
    if m and (m.group(1), m.group(2), int(m.group(3))) != (p["method"], scenario, seed):
        fail(f"{arg}: named {name} but its payload is method {p['method']}, scenario {scenario}, training seed {seed}")
    return Run(path, name, group_of(name, p["method"], scenario), p["method"], scenario, seed, None,
               policy=path, source=p["source"].split("/")[0])


def manifest_config(sweep, name):
    """The config the workflow's manifest gives run NAME, or None."""
    path = os.path.join(sweep, "manifest.csv")
    if not os.path.isfile(path):
        return None
    with open(path) as f:
        for r in csv.DictReader(f):
            if r.get("kind") == "train" and r.get("name") == name and r.get("config"):
                return os.path.join(sweep, r["config"])
    return None


def resolve_dir(run_dir):
    path = os.path.normpath(run_dir)
    name = os.path.basename(path)
    cfg_path = os.path.join(path, "config.yaml")
    if not os.path.isfile(cfg_path) or not os.path.isfile(os.path.join(path, "checkpoint.bin")):
        fail(f"{run_dir}: not a training run (needs config.yaml and checkpoint.bin)")
    sweep = os.path.dirname(os.path.dirname(path))
    in_sweep = os.path.basename(os.path.dirname(path)) == "train"
    done = os.path.join(sweep, ".done")
    if not os.path.exists(os.path.join(path, "done.json")) and in_sweep:
        if os.path.isdir(done) and not os.path.exists(os.path.join(done, name)):
            print(f"skipped {run_dir}: no {done}/{name} (still training)", file=sys.stderr)
            return None
        if not os.path.isdir(done) and os.path.isfile(os.path.join(sweep, "manifest.csv")):
            print(f"skipped {run_dir}: no {run_dir}/done.json (still training)", file=sys.stderr)
            return None
    with open(cfg_path) as f:
        cfg = yaml.safe_load(f)
    scenario = scenario_name(cfg)
    group = group_of(name, cfg.get("method", "?"), scenario)
    config = cfg_path
    if in_sweep:
        exp_cfg = os.path.join(sweep, "configs", f"{group}.yaml")
        config = manifest_config(sweep, name) or (exp_cfg if os.path.isfile(exp_cfg) else cfg_path)
    return Run(path, name, group, str(cfg.get("method", "?")), scenario, int(cfg.get("seed", -1)), config)


def resolve(arg):
    """A Run, or None (with a message on stderr) for a run directory that is not finished."""
    return resolve_policy(arg) if arg.endswith(".policy") else resolve_dir(arg)


def kind_of(given):
    """What an argument is: a policy file, a per-run CSV (checkpoint_spread.py) or a run directory."""
    return os.path.splitext(given)[1] if given.endswith((".policy", ".csv")) else "dir"


def check_distinct(named):
    """named: [(what it was given as, [names of the runs it stands for])]: exit 2 when two stand
    for one run (outputs are named by the run, and a seed counted twice would shrink the spread)."""
    seen = {}
    for given, stands_for in named:
        for n in stands_for:
            if n in seen:
                other = seen[n]
                if kind_of(other) != kind_of(given):
                    fail(f"run {n} given twice: as {other} and as {given} (give one of them)")
                fail(f"run {n} given twice: {other} and {given} share the name (outputs are named by it)")
            seen[n] = given


def identity(run):
    """(given as, names it stands for) of a Run for check_distinct: its name, and for a policy the
    run directory it was exported from."""
    return run.path, [run.name] + ([run.source] if run.source and run.source != run.name else [])


def resolve_all(args):
    runs = [r for r in map(resolve, args) if r is not None]
    check_distinct([identity(r) for r in runs])
    return runs
