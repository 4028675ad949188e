#!/usr/bin/python3
"""huauv's SAC update against PyTorch's, measured side by side in one run (issue 15 §4).

  bench/torch_ratio.py [--bin build/apps/huauv/huauv] [--config configs/experiments/table2/paper/sac_env1.yaml]
                       [--rounds 5] [--seconds 1] [--precision fp32|bf16]

Each round runs, in an order that alternates between rounds:
  - `huauv bench CONFIG --threads 1` and `--threads 2` (JSON): ms per SAC update, the analytic
    FLOPs per update (lib/rl/flops.cpp), and huauv's GEMM (512x512 by 512x256) on the same threads;
  - PyTorch's SAC update on the same networks and batch at torch.set_num_threads(1) and (2), with
    OpenBLAS's own thread count set to match (openblas_set_num_threads), and torch.mm on the
    same GEMM shape (OpenBLAS's sgemm).
With --precision bf16 (issue 33): `huauv bench --precision bf16` (agent.precision: BF16 inputs
to the hidden layers' products, fp32 accumulation) against the same PyTorch update under
torch.autocast("cpu", dtype=torch.bfloat16) (its Linear layers in BF16, parameters and Adam in
fp32), and both GEMMs with BF16 inputs (huauv's AVX512_BF16 kernel, torch.mm on bfloat16).
It prints one table of medians over the rounds (min and max in brackets), the machine load
(`uptime`) before and after, and the CPUs each side obtained (CPU time / wall time of its
measurement; spinning threads count): on a busy machine a second thread finds no free core. The PyTorch update is the best CPU form of CleanRL's SAC that we
know: the twin critics' parameters are frozen during the policy step (Spinning Up), targets run
under no_grad, Adam uses foreach, grads are set to None. huauv's policy step backpropagates each
sample through the one critic its min picked (fewer FLOPs than torch, same gradient).

The roofline is the faster of the two GEMMs at the same thread count, measured in the same
round; "of roofline" is huauv's FLOPs per update / time / that GEMM rate. "of own GEMM, CPU
time" is `huauv bench`'s roofline_ratio_cpu: the update against huauv's GEMM in rounds
interleaved inside the bench, both on process CPU time, which does not move with the share of
the machine the bench obtained (it still moves with what other processes do to caches).

Refuses to run unless torch's BLAS is OpenBLAS (the library loaded for sgemm, and its
openblas_get_config()). OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE are removed from the environment
before torch loads, so OpenBLAS picks its kernels for this CPU itself (the table says which);
--keep-openblas-env leaves them, to measure torch as the environment configures it.
"""
import argparse, ctypes, json, os, resource, statistics, subprocess, sys, time

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
OBS, ACT = 26, 3


def sh(cmd):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, check=True).stdout


def openblas():
    """The BLAS that torch's sgemm loaded: (path, openblas_get_config(), set_num_threads)."""
    import torch
    torch.mm(torch.ones(64, 64), torch.ones(64, 64))
    libs = set()
    with open("/proc/self/maps") as f:
        for line in f:
            p = line.split()[-1]
            if "blas" in os.path.basename(p).lower() and ".so" in p:
                libs.add(os.path.realpath(p))
    for p in sorted(libs):
        lib = ctypes.CDLL(p)
        if hasattr(lib, "openblas_get_config"):
            lib.openblas_get_config.restype = ctypes.c_char_p
            return p, lib.openblas_get_config().decode(), lib.openblas_set_num_threads, sorted(libs)
    sys.exit(f"torch_ratio: torch's BLAS is not OpenBLAS (loaded: {sorted(libs) or 'none'}); "
             "install libopenblas0-pthread (scripts/install_deps.sh)")


class TorchSAC:
    """CleanRL's SAC update (tests/python/test_torch_crosscheck.py checks the same update against
    huauv's to float rounding), in its fastest CPU form."""

    def __init__(self, torch, agent, seed=0):
        self.t, self.F = torch, torch.nn.functional
        torch.manual_seed(seed)
        nn = torch.nn

        def mlp(sizes):
            layers = []
            for i in range(len(sizes) - 1):
                layers.append(nn.Linear(sizes[i], sizes[i + 1]))
                if i + 2 < len(sizes):
                    layers.append(nn.ReLU())
            return nn.Sequential(*layers)

        q_sizes = [OBS + ACT] + agent["critic_hidden"] + [1]
        self.actor = mlp([OBS] + agent["actor_hidden"] + [2 * ACT])
        self.q1, self.q2, self.q1_t, self.q2_t = (mlp(q_sizes) for _ in range(4))
        self.q1_t.load_state_dict(self.q1.state_dict())
        self.q2_t.load_state_dict(self.q2.state_dict())
        for p in list(self.q1_t.parameters()) + list(self.q2_t.parameters()):
            p.requires_grad_(False)
        self.log_alpha = torch.zeros(1, requires_grad=True)
        self.p = agent
        self.q_params = list(self.q1.parameters()) + list(self.q2.parameters())
        adam = lambda ps, lr: torch.optim.Adam(ps, lr=lr, eps=1e-8, foreach=True)
        self.a_opt = adam(self.actor.parameters(), agent["actor_lr"])
        self.q_opt = adam(self.q_params, agent["critic_lr"])
        self.alpha_opt = adam([self.log_alpha], agent["alpha_lr"])
        n = agent["batch_size"]
        g = torch.Generator().manual_seed(seed)
        r = lambda *s: torch.rand(*s, generator=g) * 2 - 1
        self.batch = (r(n, OBS), r(n, ACT), r(n), r(n, OBS), (torch.rand(n, generator=g) < 0.05).float())
        self.n = n

    def sample(self, s, eps):
        t, F = self.t, self.F
        out = self.actor(s)
        mean, log_std = out[:, :ACT], out[:, ACT:].clamp(-20, 2)
        std = log_std.exp()
        u = mean + std * eps
        logp = (-0.5 * ((u - mean) / std) ** 2 - log_std - 0.9189385332046727)
        logp = logp - 2 * (0.6931471805599453 - u - F.softplus(-2 * u))
        return t.tanh(u), logp.sum(1)

    def step(self, opt, params, loss):
        opt.zero_grad(set_to_none=True)
        loss.backward()
        if self.p["grad_clip"] > 0:
            self.t.nn.utils.clip_grad_norm_(params, self.p["grad_clip"])
        opt.step()

    def update(self):
        t, F = self.t, self.F
        s, a, r, s2, d = self.batch
        eps, eps2 = t.randn(self.n, ACT), t.randn(self.n, ACT)
        alpha = self.log_alpha.detach().exp()
        with t.no_grad():
            a2, logp2 = self.sample(s2, eps2)
            x2 = t.cat([s2, a2], 1)
            y = r + self.p["gamma"] * (1 - d) * (t.min(self.q1_t(x2), self.q2_t(x2)).view(-1) - alpha * logp2)
        x = t.cat([s, a], 1)
        lossf = F.smooth_l1_loss if self.p["critic_loss"] == "huber" else F.mse_loss
        self.step(self.q_opt, self.q_params, lossf(self.q1(x).view(-1), y) + lossf(self.q2(x).view(-1), y))
        for p in self.q_params:
            p.requires_grad_(False)
        pi, logp = self.sample(s, eps)
        xp = t.cat([s, pi], 1)
        self.step(self.a_opt, list(self.actor.parameters()),
                  (alpha * logp - t.min(self.q1(xp), self.q2(xp)).view(-1)).mean())
        for p in self.q_params:
            p.requires_grad_(True)
        self.step(self.alpha_opt, [self.log_alpha],
                  -(self.log_alpha * (logp.detach().mean() + self.p["target_entropy"])).sum())
        with t.no_grad():
            tau = self.p["tau"]
            for tgt, src in ((self.q1_t, self.q1), (self.q2_t, self.q2)):
                tp, sp = list(tgt.parameters()), list(src.parameters())
                t._foreach_mul_(tp, 1.0 - tau)
                t._foreach_add_(tp, sp, alpha=tau)


def per_call(f, seconds, min_reps):
    f()
    reps, t0 = 0, time.perf_counter()
    while reps < min_reps or time.perf_counter() - t0 < seconds:
        f()
        reps += 1
    return (time.perf_counter() - t0) / reps


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--bin", default=os.path.join(ROOT, "build", "apps", "huauv"))
    ap.add_argument("--config", default=os.path.join(ROOT, "configs", "experiments", "table2", "paper", "sac_env1.yaml"))
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--seconds", type=float, default=1.0, help="time per measurement")
    ap.add_argument("--threads", default="1,2")
    ap.add_argument("--precision", choices=("fp32", "bf16"), default="fp32",
                    help="bf16: huauv --precision bf16 against torch.autocast bfloat16")
    ap.add_argument("--keep-openblas-env", action="store_true",
                    help="leave OPENBLAS_CORETYPE / OPENBLAS_L2_SIZE as the environment sets them")
    args = ap.parse_args()
    removed = [] if args.keep_openblas_env else \
        [f"{k}={os.environ.pop(k)}" for k in ("OPENBLAS_CORETYPE", "OPENBLAS_L2_SIZE") if k in os.environ]
    threads = [int(x) for x in args.threads.split(",")]

    import yaml
    agent = yaml.safe_load(sh([args.bin, "config", "show", args.config]))["agent"]
    import torch
    blas_path, blas_config, set_blas_threads, libs = openblas()
    net = TorchSAC(torch, agent)
    M, K, N = 512, 512, 256
    A, B = torch.rand(M, K), torch.rand(K, N)
    C = torch.empty(M, N)
    bf16 = args.precision == "bf16"
    if bf16:
        A, B, C = A.bfloat16(), B.bfloat16(), C.bfloat16()

    def torch_update():
        if bf16:
            # Without the cast cache: the actor's BF16 weights cast under the target's no_grad
            # would be reused, gradient-free, by the actor's own step (its loss then has no grad).
            with torch.autocast("cpu", dtype=torch.bfloat16, cache_enabled=False):
                net.update()
        else:
            net.update()

    load_before = sh(["uptime"]).strip()
    res = {}  # (who, threads) -> list of (ms per update, GEMM GFLOP/s)
    cpu_roof = {}  # threads -> huauv's own roofline ratio on CPU time, per round
    gflop = None
    for rnd in range(args.rounds):
        order = [(w, t) for t in threads for w in ("huauv", "torch")]
        if rnd % 2:
            order.reverse()
        for who, t in order:
            # CPUs obtained: CPU time / wall time of the measurement (spinning threads count)
            ru = resource.RUSAGE_CHILDREN if who == "huauv" else resource.RUSAGE_SELF
            r0, w0 = resource.getrusage(ru), time.perf_counter()
            if who == "huauv":
                j = json.loads(sh([args.bin, "bench", args.config, "--json", "--threads", str(t),
                                   "--seconds", str(args.seconds), "--precision", args.precision]))
                gflop = j["sac"]["gflop_per_update"]
                row = [j["sac"]["update_ms"], j["gemm_gflops"]]
                cpu_roof.setdefault(t, []).append(j["sac"]["roofline_ratio_cpu"])
            else:
                torch.set_num_threads(t)
                set_blas_threads(t)
                ms = per_call(torch_update, args.seconds, 5) * 1e3
                g = per_call(lambda: torch.mm(A, B, out=C), args.seconds * 0.5, 20)
                row = [ms, 2.0 * M * N * K / g * 1e-9]
            r1, w1 = resource.getrusage(ru), time.perf_counter()
            cpu = (r1.ru_utime + r1.ru_stime) - (r0.ru_utime + r0.ru_stime)
            res.setdefault((who, t), []).append(row + [cpu / (w1 - w0)])
    load_after = sh(["uptime"]).strip()

    med = lambda xs: statistics.median(xs)
    print(f"SAC update, {args.config}: actor/critics {agent['actor_hidden']}, batch {agent['batch_size']}, "
          f"{gflop:.3f} GFLOP per update (huauv's count), precision {args.precision}"
          + (" (torch: autocast bfloat16)" if bf16 else ""))
    print(f"torch {torch.__version__}; BLAS {blas_config} ({blas_path}); huauv {sh([args.bin, '--version']).strip()}")
    if removed:
        print(f"removed from the environment before loading torch: {' '.join(removed)}")
    print(f"{args.rounds} interleaved rounds, {args.seconds} s per measurement; medians [min, max]")
    print(f"load before: {load_before}\nload after:  {load_after}")
    print()
    print("| threads | huauv ms/update | torch ms/update | torch / huauv | huauv GEMM GFLOP/s | OpenBLAS GEMM GFLOP/s "
          "| huauv GFLOP/s | of roofline | of own GEMM, CPU time | CPUs obtained huauv / torch |")
    print("|---|---|---|---|---|---|---|---|---|---|")
    for t in threads:
        h, p = res[("huauv", t)], res[("torch", t)]
        hm, pm = [x[0] for x in h], [x[0] for x in p]
        hg, pg = [x[1] for x in h], [x[1] for x in p]
        # roofline per round: the faster GEMM of that round
        roof = [gflop / (x[0] * 1e-3) / max(x[1], y[1]) for x, y in zip(h, p)]
        rng = lambda xs, f="{:.1f}": f"{f.format(med(xs))} [{f.format(min(xs))}, {f.format(max(xs))}]"
        ratio = [b / a for a, b in zip(hm, pm)]
        print(f"| {t} | {rng(hm)} | {rng(pm)} | {rng(ratio, '{:.2f}')}x | {rng(hg, '{:.0f}')} | {rng(pg, '{:.0f}')} "
              f"| {gflop / (med(hm) * 1e-3):.0f} | {rng([100 * x for x in roof], '{:.0f}')} % "
              f"| {rng([100 * x for x in cpu_roof[t]], '{:.0f}')} % "
              f"| {med([x[2] for x in h]):.2f} / {med([x[2] for x in p]):.2f} |")
    best_torch = min(med([x[0] for x in res[("torch", t)]]) for t in threads)
    print()
    for t in threads:
        print(f"huauv --threads {t} vs PyTorch's best ({best_torch:.1f} ms): "
              f"{best_torch / med([x[0] for x in res[('huauv', t)]]):.2f}x")


if __name__ == "__main__":
    main()
