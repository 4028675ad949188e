#!/usr/bin/env python3
"""Builds the fuzz harnesses' seed corpora (fuzz/corpus/<harness>/) from real files.

  fuzz/make_corpus.py BUILD/apps/huauv [OUT_DIR]     (default OUT_DIR: fuzz/corpus)

config:     the repository's configs with their base: chains, as the NUL-separated parts that
            fuzz/harness.hpp reads (c0.yaml, c1.yaml, ... and --set arguments), plus a
            stored config (huauv config show) and a scenario file;
checkpoint: checkpoint.bin of 2-episode trainings of the tiny DDPG, SAC and TD3 agents that the
            checkpoint harness builds (harness.cpp tiny_overrides);
policy:     those checkpoints exported (huauv export-policy);
h5:         a Lee eval file, an agent's eval file and a training's train.h5.
Each file is the real output of BIN; rerun after a change to a format, and commit the result.
"""
import os
import shutil
import subprocess
import sys
import tempfile

import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
TINY = ["agent.actor_hidden=[4]", "agent.critic_hidden=[4]", "agent.buffer_size=32", "agent.batch_size=4",
        "agent.warmup=8"]  # = tiny_overrides() in fuzz/harness.cpp

# (seed name, config file, --set arguments)
CONFIGS = [
    ("table2_ddpg_env1", "configs/experiments/table2/ddpg_env1.yaml", []),
    ("table2_sac_env2", "configs/experiments/table2/sac_env2.yaml", ["agent.tau=0.005", "seed=3"]),
    ("table2_lee_env2", "configs/experiments/table2/lee_env2_water_air.yaml", ["scenario.start=[1.5, -1.0, -1.0]"]),
    ("paper_ddpg_env1", "configs/experiments/table2/paper/ddpg_env1.yaml", ["method=td3", "agent.policy_delay=3"]),
    ("code_sac_env1", "configs/experiments/table2/code/sac_env1.yaml", []),
    ("navigator_ddpg_env2", "configs/experiments/navigator/ddpg_env2.yaml", ["task.v_max=0.5"]),
    ("navigator_her", "configs/experiments/navigator/ablations/ddpg_env1_her.yaml", []),
    ("mirror_sac_env2", "configs/experiments/mirror/sac_env2.yaml", ["agent.mirror_augmentation=false"]),
    ("ablation_sparse", "configs/experiments/ablations/sac_mse_sparse_env1.yaml", ["compute.threads=2"]),
]


def run(*args, **kw):
    return subprocess.run(args, check=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw).stdout


def bases(text):
    b = (yaml.safe_load(text) or {}).get("base")
    return [] if b is None else [b] if isinstance(b, str) else list(b)


def config_seed(path, sets):
    """The config and its base files as parts c0, c1, c2 (references renamed), then the --set arguments."""
    files = [os.path.join(ROOT, path)]
    texts = []
    i = 0
    while i < len(files):
        text = open(files[i]).read()
        for b in bases(text):
            p = os.path.normpath(os.path.join(os.path.dirname(files[i]), b))
            if p not in files:
                files.append(p)
            text = text.replace(b, "c%d.yaml" % files.index(p))
        texts.append(text)
        i += 1
    if len(texts) > 6:
        sys.exit("make_corpus: %s has more than 5 base files" % path)
    return "\0".join(texts + ["--set " + s for s in sets]).encode()


def write(out, harness, name, data):
    d = os.path.join(out, harness)
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, name), "wb") as f:
        f.write(data)


def keys(node, prefix=""):
    """Every key path of a resolved config, and each key alone."""
    if isinstance(node, dict):
        for k, v in node.items():
            yield k
            yield prefix + k
            yield from keys(v, prefix + k + ".")
    elif isinstance(node, list):
        for v in node:
            yield from keys(v, prefix)


def write_config_dict(huauv, path):
    """libFuzzer dictionary for the config harness: the keys and enum values, YAML's syntax."""
    words = set()
    for c in ("default", "quick"):
        words.update(keys(yaml.safe_load(run(huauv, "config", "show", c))))
    words.update(["base", "c1.yaml", "c2.yaml", "c3.yaml", "env1", "env2", "lee", "ddpg", "sac", "td3", "huber",
                  "mse", "auto", "bf16", "fp32", "true", "false", "null", "~", ".inf", "-.inf", ".nan", "1e308",
                  "-1", "0x10", "&a ", "*a", "<<: ", "!!str ", "!!map ", "---\n", "...\n", "? ", ": ", "- ",
                  "[", "]", "{", "}", ", ", "\n  ", "#", "'", "\"", "|\n", ">\n", "\0--set ", "\0", "="])
    with open(path, "w") as f:
        f.write("# libFuzzer dictionary of the config harness (fuzz/make_corpus.py writes it)\n")
        for w in sorted(words):
            f.write('"%s"\n' % w.replace("\\", "\\\\").replace('"', '\\"').replace("\n", "\\x0A").replace("\0", "\\x00"))


def main():
    if len(sys.argv) not in (2, 3):
        sys.exit(__doc__)
    huauv = os.path.abspath(sys.argv[1])
    out = os.path.abspath(sys.argv[2] if len(sys.argv) == 3 else os.path.join(ROOT, "fuzz", "corpus"))
    for h in ("config", "checkpoint", "policy", "h5"):
        shutil.rmtree(os.path.join(out, h), ignore_errors=True)

    for name, path, sets in CONFIGS:
        write(out, "config", name, config_seed(path, sets))
    stored = run(huauv, "config", "show", os.path.join(ROOT, "configs/experiments/table2/sac_env1.yaml"))
    write(out, "config", "stored_sac_env1", stored.encode())
    env2 = open(os.path.join(ROOT, "configs/scenarios/env2.yaml")).read()
    write(out, "config", "scenario_file", b"scenario: c1.yaml\nmethod: lee\n\0" + env2.encode())

    with tempfile.TemporaryDirectory() as tmp:
        for m in ("ddpg", "sac", "td3"):
            run_dir = os.path.join(tmp, m)
            sets = sum((["--set", s] for s in ["method=" + m] + TINY), [])
            run(huauv, "train", "quick", "--episodes", "2", "--seed", "1", "--out", run_dir, *sets)
            ckpt = os.path.join(run_dir, "checkpoint.bin")
            write(out, "checkpoint", m, open(ckpt, "rb").read())
            pol = os.path.join(tmp, m + ".policy")
            run(huauv, "export-policy", ckpt, "--out", pol)
            write(out, "policy", m, open(pol, "rb").read())
        write(out, "h5", "train_ddpg", open(os.path.join(tmp, "ddpg", "train.h5"), "rb").read())
        lee = os.path.join(tmp, "lee.h5")
        run(huauv, "eval", "default", "--trials", "2", "--no-trajectories", "--out", lee)
        write(out, "h5", "eval_lee", open(lee, "rb").read())
        sac = os.path.join(tmp, "sac.h5")
        run(huauv, "eval", "--policy", os.path.join(tmp, "sac.policy"), "--test", "water_air", "--trials", "2",
            "--no-trajectories", "--out", sac)
        write(out, "h5", "eval_sac_policy", open(sac, "rb").read())
    write_config_dict(huauv, os.path.join(os.path.dirname(out), "config.dict"))
    for h in ("config", "checkpoint", "policy", "h5"):
        d = os.path.join(out, h)
        sizes = [os.path.getsize(os.path.join(d, f)) for f in os.listdir(d)]
        print("make_corpus: %s: %d files, %d bytes" % (d, len(sizes), sum(sizes)))


if __name__ == "__main__":
    main()
