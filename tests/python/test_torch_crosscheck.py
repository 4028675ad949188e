"""lib/rl's DDPG, TD3 and SAC updates against an independent PyTorch implementation (issue 17).

Each PyTorch update below is written in the CleanRL style from the papers and the agents'
documented choices (docs/model.md §6): same loss (Huber or MSE), Adam (torch.optim.Adam, eps 1e-8)
with global-norm clipping (clip_grad_norm_ over all of an optimiser's parameters), the same update
order, Polyak targets and TD3's delayed policy updates. Both sides start from the same weights
(read from the C++ agent), see the same batches and the same noise, and run 3 updates; every
parameter must then agree to float32 rounding (RTOL relative to the tensor's largest entry).

Adam's step on the scalar log_alpha is nearly lr * sign(gradient) in the first steps, so log_alpha
itself checks little more than the sign of the temperature gradient. The gradient is therefore
compared directly too: -(mean log pi + target entropy), from each update's `mean_log_prob`.
"""
import numpy as np
import pytest

torch = pytest.importorskip("torch", reason="PyTorch is not importable: no cross-check against it")
F = torch.nn.functional

import huauv.rl  # noqa: E402

OBS, ACT, N = 7, 3, 32
HIDDEN = [24, 16]
UPDATES = 3
# float32 rounding, amplified a little by 3 Adam steps (measured: at most 4e-6, docs/python.md)
RTOL = 1e-5
# The same difference relative to the tensor's change over the updates (a sharper test where
# the change is small, as for Polyak targets; measured: at most 1.5e-4).
STEP_RTOL = 1e-3

torch.set_num_threads(1)


# ---- the PyTorch side ------------------------------------------------------------------------

def mlp(sizes, out_act=None):
    layers = []
    for i in range(len(sizes) - 1):
        layers.append(torch.nn.Linear(sizes[i], sizes[i + 1]))
        if i + 2 < len(sizes):
            layers.append(torch.nn.ReLU())
    if out_act is not None:
        layers.append(out_act)
    return torch.nn.Sequential(*layers)


def linears(net):
    return [m for m in net if isinstance(m, torch.nn.Linear)]


def load(net, arrays):
    with torch.no_grad():
        for i, lin in enumerate(linears(net)):
            lin.weight.copy_(torch.from_numpy(arrays[2 * i]))
            lin.bias.copy_(torch.from_numpy(arrays[2 * i + 1]))


def dump(net):
    out = []
    for lin in linears(net):
        out += [lin.weight.detach().numpy().copy(), lin.bias.detach().numpy().copy()]
    return out


def polyak(target, source, tau):
    with torch.no_grad():
        for t, s in zip(target.parameters(), source.parameters()):
            t.mul_(1.0 - tau).add_(tau * s)  # the C++ agents: tau s + (1 - tau) t


def critic_loss(q, y, kind):
    return F.smooth_l1_loss(q, y) if kind == "huber" else F.mse_loss(q, y)


def opt_step(opt, params, loss, clip):
    opt.zero_grad()
    loss.backward()
    if clip > 0:
        torch.nn.utils.clip_grad_norm_(params, clip)
    opt.step()


class TorchDDPG:
    def __init__(self, w, p, tau, loss):
        self.actor, self.actor_t = mlp([OBS] + HIDDEN + [ACT], torch.nn.Tanh()), mlp([OBS] + HIDDEN + [ACT], torch.nn.Tanh())
        self.qf, self.qf_t = mlp([OBS + ACT] + HIDDEN + [1]), mlp([OBS + ACT] + HIDDEN + [1])
        for net, key in [(self.actor, "actor"), (self.actor_t, "actor_target"), (self.qf, "critic"),
                         (self.qf_t, "critic_target")]:
            load(net, w[key])
        self.p, self.tau, self.loss = p, tau, loss
        self.a_opt = torch.optim.Adam(self.actor.parameters(), lr=p["actor_lr"], eps=1e-8)
        self.q_opt = torch.optim.Adam(self.qf.parameters(), lr=p["critic_lr"], eps=1e-8)

    def update(self, s, a, r, s2, d):
        with torch.no_grad():
            y = r + self.p["gamma"] * (1 - d) * self.qf_t(torch.cat([s2, self.actor_t(s2)], 1)).view(-1)
        q = self.qf(torch.cat([s, a], 1)).view(-1)
        opt_step(self.q_opt, list(self.qf.parameters()), critic_loss(q, y, self.loss), self.p["grad_clip"])
        actor_loss = -self.qf(torch.cat([s, self.actor(s)], 1)).mean()
        opt_step(self.a_opt, list(self.actor.parameters()), actor_loss, self.p["grad_clip"])
        polyak(self.qf_t, self.qf, self.tau)
        polyak(self.actor_t, self.actor, self.tau)

    def weights(self):
        return {"actor": dump(self.actor), "actor_target": dump(self.actor_t), "critic": dump(self.qf),
                "critic_target": dump(self.qf_t)}


class TorchTD3:
    def __init__(self, w, p, tau, loss):
        a_sizes, q_sizes = [OBS] + HIDDEN + [ACT], [OBS + ACT] + HIDDEN + [1]
        self.actor, self.actor_t = mlp(a_sizes, torch.nn.Tanh()), mlp(a_sizes, torch.nn.Tanh())
        self.q1, self.q2, self.q1_t, self.q2_t = (mlp(q_sizes) for _ in range(4))
        for key in ["actor", "actor_target", "q1", "q2", "q1_target", "q2_target"]:
            load(getattr(self, key.replace("_target", "_t")), w[key])
        self.p, self.tau, self.loss, self.step = p, tau, loss, 0
        self.q_params = list(self.q1.parameters()) + list(self.q2.parameters())
        self.a_opt = torch.optim.Adam(self.actor.parameters(), lr=p["actor_lr"], eps=1e-8)
        self.q_opt = torch.optim.Adam(self.q_params, lr=p["critic_lr"], eps=1e-8)

    def update(self, s, a, r, s2, d, noise):
        with torch.no_grad():
            a2 = (self.actor_t(s2) + noise).clamp(-1, 1)
            x2 = torch.cat([s2, a2], 1)
            y = r + self.p["gamma"] * (1 - d) * torch.min(self.q1_t(x2), self.q2_t(x2)).view(-1)
        x = torch.cat([s, a], 1)
        loss = critic_loss(self.q1(x).view(-1), y, self.loss) + critic_loss(self.q2(x).view(-1), y, self.loss)
        opt_step(self.q_opt, self.q_params, loss, self.p["grad_clip"])
        self.step += 1
        if self.step % self.p["policy_delay"] == 0:
            actor_loss = -self.q1(torch.cat([s, self.actor(s)], 1)).mean()
            opt_step(self.a_opt, list(self.actor.parameters()), actor_loss, self.p["grad_clip"])
            polyak(self.q1_t, self.q1, self.tau)
            polyak(self.q2_t, self.q2, self.tau)
            polyak(self.actor_t, self.actor, self.tau)

    def weights(self):
        return {k: dump(getattr(self, k.replace("_target", "_t")))
                for k in ["actor", "actor_target", "q1", "q2", "q1_target", "q2_target"]}


class TorchSAC:
    def __init__(self, w, p, tau, loss):
        q_sizes = [OBS + ACT] + HIDDEN + [1]
        self.actor = mlp([OBS] + HIDDEN + [2 * ACT])  # [mean; log_std]
        self.q1, self.q2, self.q1_t, self.q2_t = (mlp(q_sizes) for _ in range(4))
        for key in ["actor", "q1", "q2", "q1_target", "q2_target"]:
            load(getattr(self, key.replace("_target", "_t")), w[key])
        self.log_alpha = torch.tensor(w["log_alpha"].copy(), requires_grad=True)
        self.p, self.tau, self.loss = p, tau, loss
        self.q_params = list(self.q1.parameters()) + list(self.q2.parameters())
        self.a_opt = torch.optim.Adam(self.actor.parameters(), lr=p["actor_lr"], eps=1e-8)
        self.q_opt = torch.optim.Adam(self.q_params, lr=p["critic_lr"], eps=1e-8)
        self.alpha_opt = torch.optim.Adam([self.log_alpha], lr=p["alpha_lr"], eps=1e-8)
        self.alpha_grads = []  # d alpha_loss / d log_alpha of each update

    def sample(self, s, eps):
        out = self.actor(s)
        mean, log_std = out[:, :ACT], out[:, ACT:].clamp(-20, 2)
        u = mean + log_std.exp() * eps  # rsample
        logp = torch.distributions.Normal(mean, log_std.exp()).log_prob(u)
        logp = logp - 2 * (np.log(2) - u - F.softplus(-2 * u))  # tanh correction (Spinning Up form)
        return torch.tanh(u), logp.sum(1)

    def update(self, s, a, r, s2, d, eps, eps2):
        alpha = self.log_alpha.detach().exp()
        with torch.no_grad():
            a2, logp2 = self.sample(s2, eps2)
            x2 = torch.cat([s2, a2], 1)
            q_t = torch.min(self.q1_t(x2), self.q2_t(x2)).view(-1) - alpha * logp2
            y = r + self.p["gamma"] * (1 - d) * q_t
        x = torch.cat([s, a], 1)
        loss = critic_loss(self.q1(x).view(-1), y, self.loss) + critic_loss(self.q2(x).view(-1), y, self.loss)
        opt_step(self.q_opt, self.q_params, loss, self.p["grad_clip"])
        # Policy step against the updated critics.
        pi, logp = self.sample(s, eps)
        xp = torch.cat([s, pi], 1)
        actor_loss = (alpha * logp - torch.min(self.q1(xp), self.q2(xp)).view(-1)).mean()
        opt_step(self.a_opt, list(self.actor.parameters()), actor_loss, self.p["grad_clip"])
        # Temperature step with the policy step's log pi (the authors' code), no clipping.
        alpha_loss = -(self.log_alpha * (logp.detach().mean() + self.p["target_entropy"])).sum()
        opt_step(self.alpha_opt, [self.log_alpha], alpha_loss, 0)
        self.alpha_grads.append(float(self.log_alpha.grad))
        polyak(self.q1_t, self.q1, self.tau)
        polyak(self.q2_t, self.q2, self.tau)

    def weights(self):
        w = {k: dump(getattr(self, k.replace("_target", "_t"))) for k in ["actor", "q1", "q2", "q1_target", "q2_target"]}
        w["log_alpha"] = self.log_alpha.detach().numpy().copy()
        return w


# ---- the check -------------------------------------------------------------------------------

TORCH = {"ddpg": TorchDDPG, "td3": TorchTD3, "sac": TorchSAC}


def rel_diff(a, b):
    """max |a - b| over the tensor, relative to its largest entry."""
    return float(np.max(np.abs(a - b)) / max(np.max(np.abs(b)), 1e-30))


def run_both(method, extra, seed=3):
    p = dict(actor_hidden=HIDDEN, critic_hidden=HIDDEN, batch_size=N, actor_lr=3e-3, critic_lr=2e-3,
             alpha_lr=5e-3, gamma=0.97, grad_clip=0.0, policy_delay=2, target_entropy=-3.0, init_alpha=0.2)
    p.update(extra)
    agent = huauv.rl.Agent(method, OBS, ACT, params=p, seed=seed)
    w0 = agent.get_weights()
    # The targets start as copies of the online networks; perturb them so the Polyak update and
    # the use of the target (not the online) networks in y are both visible.
    rng = np.random.default_rng(seed)
    for k in w0:
        if k.endswith("_target"):
            w0[k] = [x + rng.normal(0, 0.05, x.shape).astype(np.float32) for x in w0[k]]
    agent.set_weights(w0)
    ref = TORCH[method](agent.get_weights(), p, agent.tau, agent.critic_loss)
    alpha_grads = []  # huauv's temperature gradients, from the update's mean log pi
    for _ in range(UPDATES):
        # Rewards spread over +-3 so the Huber loss sees both of its branches.
        b = dict(obs=rng.normal(0, 1, (N, OBS)), act=rng.uniform(-1, 1, (N, ACT)), rew=rng.normal(0, 3, N),
                 next_obs=rng.normal(0, 1, (N, OBS)), done=(rng.uniform(size=N) < 0.2))
        b = {k: v.astype(np.float32) for k, v in b.items()}
        noise = {}
        if method == "td3":
            c = p.get("target_noise_clip", 0.5)
            noise["target_noise"] = np.clip(p.get("target_noise", 0.2) * rng.normal(size=(N, ACT)), -c, c).astype(np.float32)
        if method == "sac":
            noise["eps"] = rng.normal(size=(N, ACT)).astype(np.float32)
            noise["eps_next"] = rng.normal(size=(N, ACT)).astype(np.float32)
        st = agent.update(**b, **noise)
        alpha_grads.append(-(st["mean_log_prob"] + p["target_entropy"]))
        t = {k: torch.from_numpy(v) for k, v in {**b, **noise}.items()}
        args = [t["obs"], t["act"], t["rew"], t["next_obs"], t["done"]]
        if method == "td3":
            args.append(t["target_noise"])
        if method == "sac":
            args += [t["eps"], t["eps_next"]]
        ref.update(*args)
    return w0, agent.get_weights(), ref.weights(), (alpha_grads, getattr(ref, "alpha_grads", None))


CASES = [
    ("ddpg", {}),  # Huber loss (DDPG's default)
    ("ddpg", {"critic_loss": "mse", "grad_clip": 0.05}),
    ("td3", {}),  # MSE; 3 updates = critic, critic + actor + targets, critic
    ("td3", {"critic_loss": "huber", "grad_clip": 0.05, "target_noise": 0.4, "target_noise_clip": 0.3}),
    ("sac", {}),
    ("sac", {"critic_loss": "huber", "grad_clip": 0.05}),
]


@pytest.mark.parametrize("method,extra", CASES, ids=[f"{m}-{i}" for i, (m, _) in enumerate(CASES)])
def test_updates_match_pytorch(method, extra):
    w0, got, want, (g_alpha, want_alpha) = run_both(method, extra)
    if method == "sac":  # the temperature gradient itself, not only the sign Adam's step shows
        assert len(g_alpha) == len(want_alpha) == UPDATES
        for i, (g, r) in enumerate(zip(g_alpha, want_alpha)):
            assert abs(r) > 0.1, "a vanishing gradient would prove nothing"
            assert abs(g - r) <= RTOL * abs(r), f"update {i}: temperature gradient {g} vs PyTorch {r}"
    assert sorted(got) == sorted(want)
    worst, step = {}, {}
    for key in want:
        for i, (g, r, s) in enumerate(zip(np.atleast_1d(got[key]) if key == "log_alpha" else got[key],
                                          [want[key]] if key == "log_alpha" else want[key],
                                          [w0[key]] if key == "log_alpha" else w0[key])):
            name = f"{key}[{i}]"
            # the updates must have moved every tensor (else equality would prove nothing) ...
            assert np.max(np.abs(r - s)) > 0, f"{name} did not change"
            # ... and both sides must agree to float32 rounding
            worst[name] = rel_diff(np.asarray(g), np.asarray(r))
            step[name] = rel_diff(np.asarray(g) - s, np.asarray(r) - s)
    print(method, extra, {k: f"{v:.1e}" for k, v in worst.items()})
    print("  relative to the change:", {k: f"{v:.1e}" for k, v in step.items()})
    bad = {k: v for k, v in worst.items() if v > RTOL}
    assert not bad, f"{method} {extra}: relative differences above {RTOL}: {bad}"
    bad = {k: v for k, v in step.items() if v > STEP_RTOL}
    assert not bad, f"{method} {extra}: differences above {STEP_RTOL} of the change: {bad}"


def test_update_checks_its_arguments():
    agent = huauv.rl.Agent("td3", OBS, ACT, params=dict(actor_hidden=HIDDEN, critic_hidden=HIDDEN, batch_size=N))
    b = dict(obs=np.zeros((N, OBS), np.float32), act=np.zeros((N, ACT), np.float32), rew=np.zeros(N, np.float32),
             next_obs=np.zeros((N, OBS), np.float32), done=np.zeros(N, np.float32))
    with pytest.raises(ValueError, match="target_noise"):
        agent.update(**b)
    with pytest.raises(ValueError, match="obs must be a float array of shape"):
        agent.update(**{**b, "obs": np.zeros((N - 1, OBS))}, target_noise=np.zeros((N, ACT)))
    with pytest.raises(ValueError, match="unknown parameter 'lr'"):
        huauv.rl.Agent("sac", OBS, ACT, params={"lr": 1e-3})
    with pytest.raises(ValueError, match="no network 'critic'"):
        agent.set_weights({"critic": []})
