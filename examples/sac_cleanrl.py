#!/usr/bin/python3
"""A small SAC in the CleanRL style (single file, PyTorch; after cleanrl/sac_continuous_action.py)
training against huauv.VecNavEnv. PyTorch is a dependency of this example only (Debian's
python3-torch), never of huauv.

  PYTHONPATH=build/python /usr/bin/python3 examples/sac_cleanrl.py --total-steps 6000 --seed 1

The default task is env 1's training protocol with progress shaping (task.progress_reward) and
short episodes, so that a few thousand steps are enough to learn to head for the target; pass
--config to train on any experiment config instead. Prints the mean episode return of the
learned (deterministic) policy and of a uniformly random one on the same seeds."""
import argparse
import time

import numpy as np
import torch
import torch.nn as nn
import torch.nn.functional as F

import huauv

# Observation scale: ranges / no_return, previous action, yaw / pi, pitch / (pi/2), distance / 10.
OBS_SCALE = np.array([1 / 20.0] * 20 + [1.0] * 3 + [1 / np.pi, 2 / np.pi, 0.1], dtype=np.float32)


def default_config(max_steps=60, progress_reward=10.0):
    return {"scenario": "env1", "task": {"max_steps": max_steps, "progress_reward": progress_reward}}


class SoftQNetwork(nn.Module):
    def __init__(self, hidden):
        super().__init__()
        self.fc1 = nn.Linear(huauv.OBS_DIM + huauv.ACT_DIM, hidden)
        self.fc2 = nn.Linear(hidden, hidden)
        self.fc3 = nn.Linear(hidden, 1)

    def forward(self, x, a):
        x = F.relu(self.fc1(torch.cat([x, a], 1)))
        return self.fc3(F.relu(self.fc2(x)))


LOG_STD_MAX, LOG_STD_MIN = 2, -5


class Actor(nn.Module):
    def __init__(self, hidden):
        super().__init__()
        self.fc1 = nn.Linear(huauv.OBS_DIM, hidden)
        self.fc2 = nn.Linear(hidden, hidden)
        self.fc_mean = nn.Linear(hidden, huauv.ACT_DIM)
        self.fc_logstd = nn.Linear(hidden, huauv.ACT_DIM)

    def forward(self, x):
        x = F.relu(self.fc2(F.relu(self.fc1(x))))
        log_std = torch.tanh(self.fc_logstd(x))
        log_std = LOG_STD_MIN + 0.5 * (LOG_STD_MAX - LOG_STD_MIN) * (log_std + 1)
        return self.fc_mean(x), log_std

    def get_action(self, x):
        mean, log_std = self(x)
        normal = torch.distributions.Normal(mean, log_std.exp())
        x_t = normal.rsample()
        y_t = torch.tanh(x_t)  # the action space is [-1, 1]^3
        log_prob = normal.log_prob(x_t) - torch.log(1 - y_t.pow(2) + 1e-6)
        return y_t, log_prob.sum(1, keepdim=True), torch.tanh(mean)


class ReplayBuffer:
    def __init__(self, size):
        self.o = np.zeros((size, huauv.OBS_DIM), np.float32)
        self.a = np.zeros((size, huauv.ACT_DIM), np.float32)
        self.r = np.zeros(size, np.float32)
        self.o2 = np.zeros((size, huauv.OBS_DIM), np.float32)
        self.d = np.zeros(size, np.float32)
        self.size, self.n, self.i = size, 0, 0

    def add(self, o, a, r, o2, d):
        k = len(o)
        idx = (self.i + np.arange(k)) % self.size
        self.o[idx], self.a[idx], self.r[idx], self.o2[idx], self.d[idx] = o, a, r, o2, d
        self.i = (self.i + k) % self.size
        self.n = min(self.n + k, self.size)

    def sample(self, rng, batch):
        j = rng.integers(0, self.n, batch)
        t = lambda x: torch.as_tensor(x[j])
        return t(self.o), t(self.a), t(self.r), t(self.o2), t(self.d)


def train(config=None, total_steps=6000, num_envs=8, seed=1, hidden=128, batch=128, learning_starts=512,
          gamma=0.97, tau=0.01, policy_lr=1e-3, q_lr=1e-3, threads=None, log=print):
    """Trains for total_steps env steps (all envs together); returns the actor."""
    config = default_config() if config is None else config
    torch.manual_seed(seed)
    torch.set_num_threads(1)
    rng = np.random.default_rng(seed)
    envs = huauv.VecNavEnv(num_envs, config, seed=seed, threads=threads, mode="train")
    actor, qf1, qf2 = Actor(hidden), SoftQNetwork(hidden), SoftQNetwork(hidden)
    qf1_t, qf2_t = SoftQNetwork(hidden), SoftQNetwork(hidden)
    qf1_t.load_state_dict(qf1.state_dict()), qf2_t.load_state_dict(qf2.state_dict())
    q_opt = torch.optim.Adam(list(qf1.parameters()) + list(qf2.parameters()), lr=q_lr)
    a_opt = torch.optim.Adam(actor.parameters(), lr=policy_lr)
    target_entropy = -float(huauv.ACT_DIM)
    log_alpha = torch.zeros(1, requires_grad=True)
    alpha_opt = torch.optim.Adam([log_alpha], lr=q_lr)
    rb = ReplayBuffer(max(total_steps, 1))

    obs, _ = envs.reset()
    t0, returns, ep_ret = time.perf_counter(), [], np.zeros(num_envs)
    for step in range(0, total_steps, num_envs):
        if step < learning_starts:
            act = rng.uniform(-1, 1, (num_envs, huauv.ACT_DIM)).astype(np.float32)
        else:
            with torch.no_grad():
                act = actor.get_action(torch.as_tensor(obs * OBS_SCALE))[0].numpy()
        nobs, rew, term, trunc, info = envs.step(act)
        # Same-step auto-reset: the true next observation of a finished env is in final_obs.
        real_next = np.where(info["_final_obs"][:, None], info["final_obs"], nobs)
        rb.add(obs * OBS_SCALE, act, rew, real_next * OBS_SCALE, term)  # bootstrap through truncation
        ep_ret += rew
        done = term | trunc
        returns.extend(ep_ret[done]), ep_ret.__setitem__(done, 0.0)
        obs = nobs
        if step < learning_starts:
            continue
        for _ in range(num_envs // 2):  # update-to-data ratio 1/2
            o, a, r, o2, d = rb.sample(rng, batch)
            alpha = log_alpha.exp().item()
            with torch.no_grad():
                a2, logp2, _ = actor.get_action(o2)
                q_next = torch.min(qf1_t(o2, a2), qf2_t(o2, a2)) - alpha * logp2
                y = r + gamma * (1 - d) * q_next.view(-1)
            q_loss = F.mse_loss(qf1(o, a).view(-1), y) + F.mse_loss(qf2(o, a).view(-1), y)
            q_opt.zero_grad(), q_loss.backward(), q_opt.step()
            pi, logp, _ = actor.get_action(o)
            a_loss = (alpha * logp - torch.min(qf1(o, pi), qf2(o, pi))).mean()
            a_opt.zero_grad(), a_loss.backward(), a_opt.step()
            with torch.no_grad():
                _, logp, _ = actor.get_action(o)
            alpha_loss = (-log_alpha.exp() * (logp + target_entropy)).mean()
            alpha_opt.zero_grad(), alpha_loss.backward(), alpha_opt.step()
            with torch.no_grad():
                for p, pt in zip(list(qf1.parameters()) + list(qf2.parameters()),
                                 list(qf1_t.parameters()) + list(qf2_t.parameters())):
                    pt.mul_(1 - tau).add_(tau * p)
        if log and (step // num_envs) % 100 == 0 and returns:
            log(f"step {step:6d}  mean return (last 20 episodes) {np.mean(returns[-20:]):7.2f}  "
                f"alpha {log_alpha.exp().item():.3f}  {time.perf_counter() - t0:.1f} s")
    return actor


def mean_return(policy, config=None, episodes=16, seed=1000):
    """Mean undiscounted return of one episode in each of `episodes` envs (seeds seed + i)."""
    config = default_config() if config is None else config
    envs = huauv.VecNavEnv(episodes, config, seed=seed, mode="train")
    obs, _ = envs.reset()
    ret, live = np.zeros(episodes), np.ones(episodes, bool)
    while live.any():
        obs, rew, term, trunc, _ = envs.step(policy(obs))
        ret += rew * live
        live &= ~(term | trunc)
    return float(ret.mean())


def deterministic(actor):
    def policy(obs):
        with torch.no_grad():
            return actor.get_action(torch.as_tensor(obs * OBS_SCALE))[2].numpy()
    return policy


def random_policy(seed):
    rng = np.random.default_rng(seed)
    return lambda obs: rng.uniform(-1, 1, (len(obs), huauv.ACT_DIM))


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--config", default=None, help="experiment config (default: env 1, shaped, 60 steps)")
    ap.add_argument("--total-steps", type=int, default=6000)
    ap.add_argument("--num-envs", type=int, default=8)
    ap.add_argument("--seed", type=int, default=1)
    args = ap.parse_args()
    t0 = time.perf_counter()
    actor = train(args.config, args.total_steps, args.num_envs, args.seed)
    wall = time.perf_counter() - t0
    print(f"trained {args.total_steps} env steps in {wall:.1f} s")
    print(f"mean return: SAC {mean_return(deterministic(actor), args.config):.2f}, "
          f"random {mean_return(random_policy(args.seed), args.config):.2f}")


if __name__ == "__main__":
    main()
