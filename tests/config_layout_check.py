#!/usr/bin/python3
"""The configs/ reorganisation changed no experiment: for every config file of the old flat
layout (and the embedded `default` and `quick`), `huauv config show` of its replacement equals
the old resolved config, up to what the reorganisation meant to change:

  - agent.tau -1 and agent.critic_loss auto (the old per-method sentinels) read as the values
    that ran: tau 0.001 for DDPG and 0.01 otherwise, Huber for DDPG and MSE otherwise;
  - scenario.tests and scenario.test are new keys (the named tests);
  - lee.reference_speed changed its default from 0 to 0.25; only Lee runs read it, so it is
    compared for method lee only;
  - keys added later (medium.waves, agent.mirror_augmentation) are dropped when they hold the
    value that reproduces the old behaviour (amplitude 0, false), and fail the check otherwise;
  - task.rng_streams, added later, is dropped at 2: the new default, a change of the trainings'
    goal stream made on purpose (the old layout's configs ran with 1).

tests/config_layout.json holds, per old file, its replacement and a SHA-256 of the old resolved
config so normalised (recorded with the binary of the commit before the reorganisation).

  config_layout_check.py BIN              compare (CTest)
  config_layout_check.py BIN --record DIR record from DIR/<old name>.yaml, the old `config show` outputs
"""
import hashlib, json, os, subprocess, sys
import yaml

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
REF = os.path.join(ROOT, "tests", "config_layout.json")


def normal(text):
    d = yaml.safe_load(text)
    d["scenario"].pop("tests", None)
    d["scenario"].pop("test", None)
    ddpg = d["method"] == "ddpg"
    if d["agent"]["tau"] == -1:
        d["agent"]["tau"] = 0.001 if ddpg else 0.01
    if d["agent"]["critic_loss"] == "auto":
        d["agent"]["critic_loss"] = "huber" if ddpg else "mse"
    if d["method"] != "lee":
        d["lee"].pop("reference_speed")
    if d["medium"].get("waves", {}).get("amplitude", 0) == 0:
        d["medium"].pop("waves", None)
    if d["agent"].get("mirror_augmentation") is False:
        d["agent"].pop("mirror_augmentation")
    # Keys added since the reference, at their defaults (docs/navigator.md).
    if d["agent"].get("her") == {"strategy": "none", "k": 4}:
        d["agent"].pop("her")
    if d["agent"].get("precision") == "fp32":
        d["agent"].pop("precision")
    if d["agent"].get("lr_decay_to") == 1:
        d["agent"].pop("lr_decay_to")
    if d["task"].get("start_sampling") == "fixed" and d["task"].get("tank_clearance") == 0.85:
        d["task"].pop("start_sampling")
        d["task"].pop("tank_clearance")
    if d["task"].get("tank_edge_fraction") == 0 and d["task"].get("tank_edge_band") == 1:
        d["task"].pop("tank_edge_fraction")
        d["task"].pop("tank_edge_band")
    for k in ("observe_depth", "observe_velocity"):
        if d["task"].get(k) is False:
            d["task"].pop(k)
    # task.rng_streams 2, the new default, changes the fixed-start trainings' goal stream on
    # purpose (issue 31, section 4); the old layout's configs ran with 1.
    if d["task"].get("rng_streams") == 2:
        d["task"].pop("rng_streams")
    return hashlib.sha256(json.dumps(d, sort_keys=True).encode()).hexdigest()


def show(bin_, cfg):
    path = cfg if cfg in ("default", "quick") else os.path.join(ROOT, cfg)
    r = subprocess.run([bin_, "config", "show", path], capture_output=True, text=True)
    if r.returncode != 0:
        sys.exit(f"config_layout_check: config show {cfg} exited {r.returncode}: {r.stderr}")
    return r.stdout


def main():
    if len(sys.argv) < 2:
        sys.exit(__doc__)
    bin_ = sys.argv[1]
    with open(REF) as f:
        ref = json.load(f)
    if "--record" in sys.argv:
        old_dir = sys.argv[sys.argv.index("--record") + 1]
        for old, e in ref.items():
            name = os.path.basename(old.split()[-1])
            with open(os.path.join(old_dir, name if name.endswith(".yaml") else name + ".yaml")) as f:
                e["sha256"] = normal(f.read())
        with open(REF, "w") as f:
            json.dump(ref, f, indent=1)
            f.write("\n")
        print(f"config_layout_check: recorded {len(ref)} configs")
        return
    bad = [f"{old} -> {e['new']}" for old, e in ref.items() if normal(show(bin_, e["new"])) != e["sha256"]]
    if bad:
        sys.exit("config_layout_check: resolved configs differ from the old layout's:\n  " + "\n  ".join(bad))
    print(f"config_layout_check: {len(ref)} old configs resolve identically in the new layout")


if __name__ == "__main__":
    main()
