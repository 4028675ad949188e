#!/usr/bin/python3
"""VecNavEnv env steps/s at N = 1, 8, 64 against the C++ loop of `huauv bench` (its env phase: one
NavEnv, one thread, uniformly random actions, test protocol, reset on episode end).

  PYTHONPATH=build/python /usr/bin/python3 examples/bench_vec.py [--config quick] [--seconds 3]

With threads=1 the Python overhead (the NumPy batch in and out, argument checks, one Python call
per batch) is given twice: as the wall-clock ratio to the C++ loop (also counts that N envs touch
N times the memory of the C++ loop's one, and drifts on a busy machine), and as the binding's share
of the calling thread's CPU time (VecNavEnv.kernel_time; robust to load). With more threads the
ratio is the speed-up."""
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
    """Steps/s (wall), and the binding's share of the calling thread's CPU time: 1 - (CPU time in
    the C++ stepping) / (CPU time of the whole loop). Thread CPU time is not inflated when other
    processes share the cores, so the share holds on a busy machine; it is only meaningful for
    threads=1 (the calling thread then does all the stepping)."""
    vec = huauv.VecNavEnv(n, config, seed=0, threads=threads, mode="test")
    rng = np.random.default_rng(0)
    batches = [rng.uniform(-1, 1, (n, 3)) for _ in range(64)]  # drawn before, not timed
    vec.reset()
    for a in batches[:5]:  # warm-up
        vec.step(a)
    k0 = vec.kernel_time
    steps, t0, c0 = 0, time.perf_counter(), time.thread_time()
    while time.perf_counter() - t0 < seconds:
        for a in batches[:10] if steps % 640 == 0 else batches[10:20]:
            vec.step(a)
        steps += 10 * n
    wall, cpu = time.perf_counter() - t0, time.thread_time() - c0
    kernel_cpu = vec.kernel_time["thread_cpu_s"] - k0["thread_cpu_s"]
    return steps / wall, 1.0 - kernel_cpu / cpu


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default="quick")
    ap.add_argument("--seconds", type=float, default=3.0)
    ap.add_argument("--bin", default=os.environ.get("HUAUV_BIN", os.path.join(ROOT, "build", "apps", "huauv")))
    ap.add_argument("--threads", type=int, default=os.cpu_count())
    args = ap.parse_args()
    # The C++ loop is measured next to each VecNavEnv run (a busy machine drifts).
    print(f"{'N':>4} {'threads':>7} {'steps/s':>10} {'C++ loop':>10} {'vs C++':>8} {'binding share of CPU':>21}")
    for n in (1, 8, 64):
        for t in sorted({1, min(n, args.threads)}):
            cpp = cpp_env_steps_per_s(args.bin, args.config, args.seconds)
            sps, share = vec_steps_per_s(n, t, args.config, args.seconds)
            print(f"{n:>4} {t:>7} {sps:>10.0f} {cpp:>10.0f} {sps / cpp:>7.2f}x" +
                  (f" {100 * share:>20.1f}%" if t == 1 else ""))

if __name__ == "__main__":
    main()
