#!/usr/bin/python3
"""VecNavEnv env steps/s at N = 1, 8, 64 against the C++ loop of `huauv bench` (its env phase: one
NavEnv, one thread, uniformly random actions, test protocol, reset on episode end).

  PYTHONPATH=build/python /usr/bin/python3 examples/bench_vec.py [--config quick] [--seconds 3]

With threads=1 the difference from the C++ loop is the Python overhead (the NumPy batch in and
out, argument checks, one Python call per batch); with more threads it is the speed-up."""
import argparse
import json
import os
import subprocess
import time

import numpy as np

import huauv

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def cpp_env_steps_per_s(bin_, config, seconds):
    r = subprocess.run([bin_, "bench", config, "--json", "--seconds", str(seconds)], check=True,
                       stdout=subprocess.PIPE, text=True)
    return json.loads(r.stdout[r.stdout.index("{"):])["env_steps_per_s"]


def vec_steps_per_s(n, threads, config, seconds):
    vec = huauv.VecNavEnv(n, config, seed=0, threads=threads, mode="test")
    rng = np.random.default_rng(0)
    vec.reset()
    for _ in range(5):  # warm-up
        vec.step(rng.uniform(-1, 1, (n, 3)))
    steps, t0 = 0, time.perf_counter()
    while time.perf_counter() - t0 < seconds:
        for _ in range(10):
            vec.step(rng.uniform(-1, 1, (n, 3)))
        steps += 10 * n
    return steps / (time.perf_counter() - t0)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="quick")
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--bin", default=os.environ.get("HUAUV_BIN", os.path.join(ROOT, "build", "apps", "huauv")))
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    args = ap.parse_args()
    # The C++ loop is measured next to each VecNavEnv run (a busy machine drifts).
    print(f"{'N':>4} {'threads':>7} {'steps/s':>10} {'C++ loop':>10} {'vs C++':>8}")
    for n in (1, 8, 64):
        for t in sorted({1, min(n, args.threads)}):
            cpp = cpp_env_steps_per_s(args.bin, args.config, args.seconds)
            sps = vec_steps_per_s(n, t, args.config, args.seconds)
            print(f"{n:>4} {t:>7} {sps:>10.0f} {cpp:>10.0f} {sps / cpp:>7.2f}x" +
                  (f"   (Python overhead {100 * (1 - sps / cpp):+.1f} %)" if t == 1 else ""))


if __name__ == "__main__":
    main()
