"""huauv.VecNavEnv: shapes and dtypes, same-step auto-reset, bad batches, and the same results
with any number of worker threads."""
import numpy as np
import pytest

import huauv
from conftest import config

ENV2 = config("experiments/table2/paper/sac_env2.yaml")
SHORT = {"scenario": "env2", "task": {"max_steps": 30}}  # many auto-resets


def rollout(vec, steps, seed=0):
    rng = np.random.default_rng(seed)
    obs, _ = vec.reset()
    out = [obs]
    rew, done, final = [], [], []
    for _ in range(steps):
        obs, r, term, trunc, info = vec.step(rng.uniform(-1, 1, (vec.num_envs, 3)))
        out.append(obs), rew.append(r), done.append(term | trunc), final.append(info["final_obs"])
    return np.array(out), np.array(rew), np.array(done), np.array(final)


def test_shapes_and_dtypes():
    vec = huauv.VecNavEnv(5, ENV2, seed=1, threads=2)
    assert vec.num_envs == 5 and vec.threads == 2
    assert vec.single_observation_space.shape == (26,) and vec.observation_space.shape == (5, 26)
    assert vec.single_action_space.shape == (3,) and vec.action_space.shape == (5, 3)
    obs, info = vec.reset()
    assert obs.shape == (5, 26) and obs.dtype == np.float32
    assert info["t_air"].shape == (5,) and np.all(info["outcome"] == -1)
    obs, rew, term, trunc, info = vec.step(np.zeros((5, 3), np.float32))
    assert obs.shape == (5, 26) and obs.dtype == np.float32
    assert rew.shape == (5,) and rew.dtype == np.float64
    assert term.dtype == np.bool_ and trunc.dtype == np.bool_ and term.shape == trunc.shape == (5,)
    assert info["final_obs"].shape == (5, 26) and info["_final_obs"].dtype == np.bool_
    np.testing.assert_allclose(info["t_air"] + info["t_under"], 0.2)
    for k in ("medium", "t_air", "t_under", "outcome", "min_range", "distance"):
        assert info[k].shape == (5,)


def test_threads_give_the_same_results():
    one = rollout(huauv.VecNavEnv(8, SHORT, seed=3, threads=1), 120)
    four = rollout(huauv.VecNavEnv(8, SHORT, seed=3, threads=4), 120)
    eight = rollout(huauv.VecNavEnv(8, SHORT, seed=3, threads=8), 120)
    assert one[2].sum() >= 8 * 3, "each env should finish several episodes"
    for a, b, c in zip(one, four, eight):
        assert a.tobytes() == b.tobytes() == c.tobytes()


def test_env_i_is_nav_env_with_seed_plus_i():
    n, steps = 3, 100
    acts = np.random.default_rng(7).uniform(-1, 1, (steps, n, 3))
    vec = huauv.VecNavEnv(n, SHORT, seed=20, threads=3)
    envs = [huauv.NavEnv(SHORT, seed=20 + i) for i in range(n)]
    vo, _ = vec.reset()
    for i, e in enumerate(envs):
        assert np.array_equal(vo[i], e.reset()[0])
    resets = 0
    for t in range(steps):
        vo, vr, vt, vtr, info = vec.step(acts[t])
        for i, e in enumerate(envs):
            o, r, term, trunc, inf = e.step(acts[t, i])
            assert (vr[i], vt[i], vtr[i]) == (r, term, trunc)
            assert info["t_air"][i] == inf["t_air"] and info["min_range"][i] == inf["min_range"]
            assert huauv.OUTCOMES[int(info["outcome"][i])] == inf["outcome"]
            if term or trunc:
                assert info["_final_obs"][i] and np.array_equal(info["final_obs"][i], o)
                o, _ = e.reset()
                resets += 1
            else:
                assert not info["_final_obs"][i]
            assert np.array_equal(vo[i], o)
    assert resets >= n


def test_reset_seed_reseeds_every_env():
    fresh = huauv.VecNavEnv(3, SHORT, seed=5, threads=2)
    used = huauv.VecNavEnv(3, SHORT, seed=99, threads=2)
    rollout(used, 10)
    rng = np.random.default_rng(1)
    a, b = fresh.reset()[0], used.reset(seed=5)[0]
    assert np.array_equal(a, b)
    for _ in range(40):
        act = rng.uniform(-1, 1, (3, 3))
        assert fresh.step(act)[0].tobytes() == used.step(act)[0].tobytes()


@pytest.mark.parametrize("bad, err", [
    (np.full((4, 3), np.nan), "finite"),
    (np.zeros((4, 2)), r"shape \(4, 3\)"),
    (np.zeros((3, 3)), r"shape \(4, 3\)"),
    (np.zeros(12), r"shape \(4, 3\)"),
])
def test_bad_batch_raises_and_changes_nothing(bad, err):
    if err == "finite":
        bad = np.zeros((4, 3))
        bad[2, 1] = np.nan
    ref = rollout(huauv.VecNavEnv(4, ENV2, seed=8, threads=2), 20)
    vec = huauv.VecNavEnv(4, ENV2, seed=8, threads=2)
    rng = np.random.default_rng(0)
    obs = [vec.reset()[0]]
    for t in range(20):
        if t == 5:
            with pytest.raises(ValueError, match=err):
                vec.step(bad)
        obs.append(vec.step(rng.uniform(-1, 1, (4, 3)))[0])
    assert np.array_equal(np.array(obs), ref[0])


def test_step_before_reset_and_bad_args():
    with pytest.raises(RuntimeError, match="reset"):
        huauv.VecNavEnv(2, ENV2).step(np.zeros((2, 3)))
    with pytest.raises(ValueError):
        huauv.VecNavEnv(0, ENV2)
    with pytest.raises(ValueError):
        huauv.VecNavEnv(2, ENV2, threads=0)


def test_kernel_time_counts_the_stepping_only():
    # The overhead figure of examples/bench_vec.py rests on it: nothing before the first step, and
    # with one thread the calling thread's CPU time inside the stepping is part of the wall time
    # around it and of the thread's CPU time over the whole loop. The thread CPU clock is read
    # 2 x 200 times inside against twice outside, so its microsecond-level read-out jitter is
    # allowed for (1 % and 0.1 ms; the binding's share at this N is about 10 %).
    import time
    vec = huauv.VecNavEnv(4, SHORT, seed=0, threads=1)
    vec.reset()
    assert vec.kernel_time == {"wall_s": 0.0, "thread_cpu_s": 0.0}
    c0 = time.thread_time()
    for _ in range(200):
        vec.step(np.zeros((4, 3)))
    loop_cpu = time.thread_time() - c0
    k = vec.kernel_time
    assert 0.0 < k["thread_cpu_s"] <= 1.01 * k["wall_s"] + 1e-4
    assert k["thread_cpu_s"] <= 1.01 * loop_cpu + 1e-4
