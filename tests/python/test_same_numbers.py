"""The binding gives the C++ env's numbers bit for bit: a fixed action sequence (including
out-of-bounds actions) through huauv.NavEnv and huauv.VecNavEnv against huauv::NavEnv driven
directly by tests/python/nav_env_trace.cpp."""
import numpy as np
import pytest

import huauv
from conftest import config, run

def record(dim):
    return np.dtype([("obs", "<f4", (dim,)), ("reward", "<f8"), ("terminated", "i1"), ("truncated", "i1"),
                     ("reset", "i1")])


def actions(seed, k):
    # Mostly inside [-1, 1]^3, some outside (clipped by the env), a run of climbs for collisions.
    a = np.random.default_rng(seed).uniform(-1.3, 1.3, (k, 3))
    a[k // 3: k // 3 + 60] = [-1.0, 1.0, 0.2]
    return a


def cpp_trace(trace_bin, tmp, cfg, mode, seed, acts, dim=26):
    af, out = tmp / f"a{seed}.f64", tmp / f"t{seed}.bin"
    acts.astype("<f8").tofile(af)
    r = run(trace_bin, cfg, mode, seed, af, out)
    assert r.returncode == 0, r.stderr
    return np.fromfile(out, dtype=record(dim))


def py_trace(env, acts, dim=26):
    rec = []
    obs, _ = env.reset()
    rec.append((obs, 0.0, 0, 0, 1))
    for a in acts:
        obs, r, term, trunc, _ = env.step(a)
        rec.append((obs, r, term, trunc, 0))
        if term or trunc:
            obs, _ = env.reset()
            rec.append((obs, 0.0, 0, 0, 1))
    return np.array(rec, dtype=record(dim))


CASES = [("experiments/table2/paper/sac_env1.yaml", "train", 11), ("experiments/table2/paper/sac_env2.yaml", "train", 12), ("experiments/table2/lee_env2_air_water.yaml", "test", 13)]
# The vehicle's own state appended (task.observe_depth, observe_velocity): 30 floats.
STATE = ("experiments/navigator/ablations/ddpg_env2_state.yaml", "train", 14)


@pytest.mark.parametrize("name, mode, seed", CASES + [STATE])
def test_nav_env_matches_cpp(trace_bin, tmp, name, mode, seed):
    cfg = config(name)
    acts = actions(seed, 700)
    env = huauv.NavEnv(cfg, seed=seed, mode=mode)
    dim = env.observation_space.shape[0]
    assert dim == env.obs_dim == (30 if (name, mode, seed) == STATE else 26)
    # The public helper, from the two keys, gives the space the environment built from C++'s length.
    helper = huauv.observation_space(env.no_return, None, env.observe_depth, env.observe_velocity)
    assert helper.shape == (dim,) and np.array_equal(helper.low, env.observation_space.low)
    ref = cpp_trace(trace_bin, tmp, cfg, mode, seed, acts, dim)
    got = py_trace(env, acts, dim)
    assert ref.shape == got.shape
    assert ref["reset"].sum() >= 2, "the sequence should span several episodes"
    assert ref.tobytes() == got.tobytes()


@pytest.mark.parametrize("name, mode, seed", CASES[1:] + [STATE])
def test_vec_env_matches_cpp(trace_bin, tmp, name, mode, seed):
    # Env i of VecNavEnv(seed=S) is NavEnv(seed=S + i); with same-step auto-reset, step k's
    # returned observation is the next reset's where the C++ trace has a step and a reset record.
    cfg, n, k = config(name), 3, 400
    dim = 30 if (name, mode, seed) == STATE else 26
    acts = [actions(seed + 100 * i, k) for i in range(n)]
    refs = [cpp_trace(trace_bin, tmp, cfg, mode, seed + i, acts[i], dim) for i in range(n)]
    vec = huauv.VecNavEnv(n, cfg, seed=seed, threads=2, mode=mode)
    assert vec.obs_dim == dim
    assert vec.single_observation_space.shape == (dim,) and vec.observation_space.shape == (n, dim)
    obs, _ = vec.reset()
    pos = [0] * n
    for i in range(n):
        assert refs[i][0]["obs"].tobytes() == obs[i].tobytes()
        pos[i] = 1
    for t in range(k):
        obs, rew, term, trunc, info = vec.step(np.stack([acts[i][t] for i in range(n)]))
        for i in range(n):
            step = refs[i][pos[i]]
            assert rew[i] == step["reward"] and term[i] == step["terminated"] and trunc[i] == step["truncated"]
            pos[i] += 1
            if term[i] or trunc[i]:
                assert info["_final_obs"][i]
                assert info["final_obs"][i].tobytes() == step["obs"].tobytes()
                step = refs[i][pos[i]]
                assert step["reset"] == 1
                pos[i] += 1
            assert obs[i].tobytes() == step["obs"].tobytes(), (i, t)
    assert all(p == len(r) for p, r in zip(pos, refs))
