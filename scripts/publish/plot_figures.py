#!/usr/bin/python3
"""Regenerates the paper's figure types from a huauv run directory (scripts/reproduce_table2.sh).

  fig_rewards_env{1,2}      moving average (window 300) of the training return per episode,
                            DDPG and SAC on one plot (paper Fig. "rewards")
  fig_cmd_env{E}_{dir}      mean +- std of each action component against the step index over
                            the evaluation trials, one panel per agent (paper Fig. "cmd")
  fig_traj_env{E}_{dir}     one sample trajectory per agent and LEE in 3-D, coloured by medium,
                            with the tank, the water surface and the risers; env 2 adds the x-y
                            projection (paper Figs. "traj")

  fig_seeds_env{E}          every training seed's success as a dot per method, one panel per
                            test, with our 95 % interval and the paper's value, from
                            RUN_DIR/table2_per_seed.csv of `huauv report` (scripts/publish/plot_seeds.py)

The sample trial is chosen reproducibly: the lowest-index successful trial, else trial 0; its
index is printed in the panel title. A directory with table2_per_seed.csv and no eval/ (e.g.
results/, written by `huauv report --seeds-csv`) gets the per-seed figures only.
Usage: plot_figures.py RUN_DIR [--out DIR]
"""
import argparse
import glob
import os
import sys

# Training logs may still be open for appending by a running `huauv train` (or resumable later);
# read them without HDF5's file lock. A reader then sees the state of the last flush.
os.environ.setdefault("HDF5_USE_FILE_LOCKING", "FALSE")
import h5py  # noqa: E402
import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
import yaml  # noqa: E402  (python3-yaml, for the resolved config attribute)

COLORS = {"ddpg": "tab:blue", "sac": "tab:orange", "td3": "tab:green", "lee": "tab:gray"}
LABEL = {"ddpg": "3DNDRL-D (DDPG)", "sac": "3DNDRL-S (SAC)", "td3": "TD3", "lee": "LEE"}
DIRS = {"air_water": "air → water", "water_air": "water → air"}


def text(v):
    """A string attribute: huauv writes fixed-length ones (h5py: bytes), older binaries str."""
    return v.decode() if isinstance(v, bytes) else str(v)


def save(fig, out, name):
    for ext in ("png", "pdf"):
        fig.savefig(os.path.join(out, f"{name}.{ext}"), dpi=130, bbox_inches="tight")
    plt.close(fig)
    print(f"wrote {os.path.join(out, name)}.png/.pdf")


def moving_average(x, w):
    w = max(1, min(w, len(x)))
    c = np.cumsum(np.insert(np.asarray(x, float), 0, 0.0))
    return (c[w:] - c[:-w]) / w, w


def fig_rewards(run, out):
    for env in (1, 2):
        runs = sorted(glob.glob(os.path.join(run, "train", f"*_env{env}_s*", "train.h5")))
        if not runs:
            continue
        fig, ax = plt.subplots(figsize=(6, 3.6))
        used_w = None
        for path in runs:
            try:
                with h5py.File(path, "r") as f:
                    method = text(f.attrs["method"])
                    e = f["episodes"]
                    train = e["eval"][:] == 0
                    ret = e["return"][:][train]
                    ep = e["episode"][:][train]
            except (OSError, KeyError) as err:
                print(f"plot_figures: skipping {path}: {err}", file=sys.stderr)
                continue
            if len(ret) == 0:
                continue
            ma, used_w = moving_average(ret, 300)
            seed = path.split("_s")[-1].split(os.sep)[0]
            # One colour per method, one line style per training seed.
            style = ("-", "--", ":", "-.")[int(seed) % 4 if seed.isdigit() else 0]
            ax.plot(ep[used_w - 1:], ma, color=COLORS.get(method, None), linestyle=style,
                    label=f"{LABEL.get(method, method)} seed {seed}")
        ax.set_xlabel("episode")
        ax.set_ylabel(f"return, moving average (window {used_w})")
        ax.set_title(f"Training reward, environment {env}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        save(fig, out, f"fig_rewards_env{env}")


def eval_files(run, env, direction):
    files = {}
    for path in sorted(glob.glob(os.path.join(run, "eval", f"env{env}_{direction}_*.h5"))):
        with h5py.File(path, "r") as f:
            method = text(f.attrs["method"])
        files.setdefault(method, path)  # first seed of each method
    return files


def fig_cmd(run, out):
    names = ["forward speed v (m/s)", "vertical speed v_z (m/s)", "Δ yaw (rad)"]
    scale = [lambda a: (a + 1) / 2 * 0.25, lambda a: 0.25 * a, lambda a: 0.25 * a]
    for env in (1, 2):
        for d in DIRS:
            files = {m: p for m, p in eval_files(run, env, d).items() if m != "lee"}
            if not files:
                continue
            fig, axes = plt.subplots(1, len(files), figsize=(5.2 * len(files), 3.4), squeeze=False)
            for ax, (m, path) in zip(axes[0], files.items()):
                with h5py.File(path, "r") as f:
                    t = f["trajectory"]
                    step = t["step"][:]
                    act = t["action"][:]
                    ntr = len(f["eval"]["success"])
                keep = step > 0
                step, act = step[keep], act[keep]
                smax = step.max()
                for k in range(3):
                    mean = np.array([scale[k](act[step == s, k]).mean() for s in range(1, smax + 1)])
                    std = np.array([scale[k](act[step == s, k]).std() for s in range(1, smax + 1)])
                    x = np.arange(1, smax + 1)
                    ax.plot(x, mean, label=names[k])
                    ax.fill_between(x, mean - std, mean + std, alpha=0.25)
                ax.set_title(f"{LABEL[m]}, env {env}, {DIRS[d]} \n({ntr} trials; mean ± std over trials still running)", fontsize=8)
                ax.set_xlabel("step (0.2 s)")
                ax.grid(alpha=0.3)
                ax.legend(fontsize=7)
            save(fig, out, f"fig_cmd_env{env}_{d}")


def draw_tank_3d(ax, risers):
    w = 4.9
    for z in (-1.4, 4.8):
        xs = [-w, w, w, -w, -w]
        ys = [-w, -w, w, w, -w]
        ax.plot(xs, ys, [z] * 5, color="k", lw=0.6, alpha=0.5)
    for x, y in ((-w, -w), (w, -w), (w, w), (-w, w)):
        ax.plot([x, x], [y, y], [-1.4, 4.8], color="k", lw=0.6, alpha=0.5)
    gx, gy = np.meshgrid([-w, w], [-w, w])
    ax.plot_surface(gx, gy, np.zeros_like(gx), color="tab:cyan", alpha=0.15)
    th = np.linspace(0, 2 * np.pi, 40)
    zz = np.linspace(-1.4, 5.4, 2)
    for r in risers:
        T, Z = np.meshgrid(th, zz)
        ax.plot_surface(r["x"] + r["radius"] * np.cos(T), r["y"] + r["radius"] * np.sin(T), Z, color="tab:brown", alpha=0.35)


def draw_tank_xy(ax, risers):
    w = 4.9
    ax.plot([-w, w, w, -w, -w], [-w, -w, w, w, -w], color="k", lw=0.8)
    for r in risers:
        ax.add_patch(plt.Circle((r["x"], r["y"]), r["radius"], color="tab:brown", alpha=0.4))
    ax.set_aspect("equal")
    ax.set_xlim(-5.2, 5.2)
    ax.set_ylim(-5.2, 5.2)


def sample_trial(f):
    success = f["eval"]["success"][:]
    idx = np.flatnonzero(success == 1)
    return (int(idx[0]), True) if len(idx) else (0, False)


def fig_traj(run, out):
    for env in (1, 2):
        for d in DIRS:
            files = eval_files(run, env, d)
            if not files:
                continue
            order = [m for m in ("ddpg", "sac", "td3", "lee") if m in files]
            rows = 2 if env == 2 else 1
            fig = plt.figure(figsize=(4.6 * len(order), 4.2 * rows))
            for i, m in enumerate(order):
                with h5py.File(files[m], "r") as f:
                    cfg = yaml.safe_load(f.attrs["config"])
                    risers = cfg.get("scenario", {}).get("risers", []) or []
                    trial, ok = sample_trial(f)
                    t = f["trajectory"]
                    sel = t["trial"][:] == trial
                    pos = t["position"][:][sel]
                    med = t["medium"][:][sel]
                    start, target = f.attrs["start"], f.attrs["target"]
                    outcome = ["arrived", "collision", "time-out"][int(f["eval"]["outcome"][trial])]
                title = f"{LABEL[m]}: trial {trial} ({outcome})"
                ax = fig.add_subplot(rows, len(order), i + 1, projection="3d")
                draw_tank_3d(ax, risers)
                for medium, color, name in ((0, "tab:red", "air"), (1, "tab:blue", "water")):
                    p = np.where((med == medium)[:, None], pos, np.nan)
                    ax.plot(p[:, 0], p[:, 1], p[:, 2], color=color, lw=1.6, label=name)
                ax.scatter(*start, color="green", s=30, label="start")
                ax.scatter(*target, color="black", marker="x", s=40, label="target")
                ax.set_title(title, fontsize=9)
                ax.set_xlabel("x (m)")
                ax.set_ylabel("y (m)")
                ax.set_zlabel("z (m)")
                ax.legend(fontsize=6, loc="upper left")
                if env == 2:
                    ax2 = fig.add_subplot(rows, len(order), len(order) + i + 1)
                    draw_tank_xy(ax2, risers)
                    for medium, color in ((0, "tab:red"), (1, "tab:blue")):
                        p = np.where((med == medium)[:, None], pos, np.nan)
                        ax2.plot(p[:, 0], p[:, 1], color=color, lw=1.4)
                    ax2.scatter(start[0], start[1], color="green", s=25)
                    ax2.scatter(target[0], target[1], color="black", marker="x", s=35)
                    ax2.set_title(f"{LABEL[m]}, x-y plane, trial {trial}", fontsize=9)
                    ax2.set_xlabel("x (m)")
                    ax2.set_ylabel("y (m)")
                    ax2.grid(alpha=0.3)
            fig.suptitle(f"Environment {env}, {DIRS[d]}: sample trajectories (red air, blue water)")
            save(fig, out, f"fig_traj_env{env}_{d}")


def fig_seeds(run, out):
    path = os.path.join(run, "table2_per_seed.csv")
    if not os.path.exists(path):
        return
    sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
    import plot_seeds  # noqa: E402  (scripts/publish/plot_seeds.py)

    records = plot_seeds.read_csv(path)
    for env, recs in plot_seeds.group_records(records, "env", path).items():
        title = f"Environment {env}: success per training seed" if env in ("1", "2") else f"{env}: success per training seed"
        paths = plot_seeds.plot_seeds(recs, os.path.join(out, f"fig_seeds_env{env}"), ylabel="success (%)", title=title)
        print(f"wrote {paths[0][:-4]}.png/.pdf")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("run")
    ap.add_argument("--out", default=None)
    a = ap.parse_args()
    out = a.out or os.path.join(a.run, "figures")
    os.makedirs(out, exist_ok=True)
    has_eval = os.path.isdir(os.path.join(a.run, "eval"))
    if not has_eval and not os.path.exists(os.path.join(a.run, "table2_per_seed.csv")):
        sys.exit(f"plot_figures: {a.run} has no eval/ directory and no table2_per_seed.csv")
    fig_seeds(a.run, out)
    if not has_eval:
        return
    fig_rewards(a.run, out)
    fig_cmd(a.run, out)
    fig_traj(a.run, out)


if __name__ == "__main__":
    main()
