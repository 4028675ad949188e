"""Finished training runs given on the command line, for scripts/agent_maps.py and
scripts/checkpoint_spread.py.

A run is a `huauv train --out RUN` directory (RUN/config.yaml, RUN/checkpoint.bin). In the layout
of scripts/seed_sweep.sh (SWEEP/train/<method>_env<N>_s<seed>, SWEEP/configs/<method>_env<N>.yaml,
SWEEP/.done/<name>), a run without its .done marker is still training and is skipped, and the run
is evaluated with the sweep's experiment config, as its Table II evaluation was; elsewhere with
RUN/config.yaml. The group of a run (one row: the seeds of one method and env) is its directory
name without the trailing _s<seed>.
"""
import os
import re
import sys

import yaml


def fail(msg):
    """Bad input: the message on stderr, exit code 2."""
    print(msg, file=sys.stderr)
    sys.exit(2)


class Run:
    def __init__(self, path, name, group, method, scenario, seed, config):
        self.path, self.name, self.group = path, name, group
        self.method, self.scenario, self.seed, self.config = method, scenario, seed, config

    @property
    def env(self):
        """The env number of a built-in scenario (env1 -> 1), or None."""
        m = re.fullmatch(r"env(\d+)", self.scenario)
        return int(m.group(1)) if m else None


def resolve(run_dir):
    """A Run, or None (with a message on stderr) for a run that is not finished."""
    path = os.path.normpath(run_dir)
    name = os.path.basename(path)
    cfg_path = os.path.join(path, "config.yaml")
    if not os.path.isfile(cfg_path) or not os.path.isfile(os.path.join(path, "checkpoint.bin")):
        fail(f"{run_dir}: not a training run (needs config.yaml and checkpoint.bin)")
    sweep = os.path.dirname(os.path.dirname(path))
    done = os.path.join(sweep, ".done")
    if os.path.basename(os.path.dirname(path)) == "train" and os.path.isdir(done) \
            and not os.path.exists(os.path.join(done, name)):
        print(f"skipped {run_dir}: no {done}/{name} (still training)", file=sys.stderr)
        return None
    with open(cfg_path) as f:
        cfg = yaml.safe_load(f)
    scen = cfg.get("scenario")
    scenario = scen.get("name", "?") if isinstance(scen, dict) else str(scen)
    m = re.fullmatch(r"(.+)_s\d+", name)
    group = m.group(1) if m else f"{cfg.get('method', '?')}_{scenario}"
    exp_cfg = os.path.join(sweep, "configs", f"{group}.yaml")
    config = exp_cfg if os.path.isfile(exp_cfg) else cfg_path
    return Run(path, name, group, str(cfg.get("method", "?")), scenario, int(cfg.get("seed", -1)), config)


def resolve_all(run_dirs):
    runs = [r for r in map(resolve, run_dirs) if r is not None]
    names = [r.name for r in runs]
    dup = sorted({n for n in names if names.count(n) > 1})
    if dup:
        fail(f"two runs share the directory name {dup[0]} (outputs are named by it)")
    return runs
