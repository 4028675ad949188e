"""Gymnasium contract of huauv.NavEnv (docs/python.md): spaces, the 5-tuple, terminated vs
truncated, seeding, bad actions, out-of-bounds actions, config forms and errors."""
import math
import os
import pathlib

import numpy as np
import pytest

import huauv
from conftest import config, run

ENV1 = config("experiments/table2/lee_env1_air_water.yaml")  # an experiment on scenario env 1
HOVER = np.array([-1.0, 0.0, 0.0])  # zero forward speed, zero climb, zero yaw change (docs/model.md §4)


def test_spaces():
    env = huauv.NavEnv("default")
    o, a = env.observation_space, env.action_space
    assert o.shape == (26,) and o.dtype == np.float32
    assert o.low.shape == o.high.shape == (26,)
    assert np.all(o.low[:20] == 0) and np.all(o.high[:20] == 20.0)  # sensor.no_return
    assert o.low[25] == 0 and o.high[25] == np.inf
    assert a.shape == (3,) and a.dtype == np.float32
    assert np.all(a.low == -1) and np.all(a.high == 1)


def test_reset_and_step_types():
    env = huauv.NavEnv("default", seed=3)
    obs, info = env.reset()
    assert isinstance(obs, np.ndarray) and obs.dtype == np.float32 and obs.shape == (26,)
    assert env.observation_space.contains(obs)
    for k in ("medium", "t_air", "t_under", "outcome", "min_range"):
        assert k in info
    assert info["medium"] == "air" and info["outcome"] == "running" and info["t_air"] == 0
    out = env.step(env.action_space.sample())
    assert isinstance(out, tuple) and len(out) == 5
    obs, reward, terminated, truncated, info = out
    assert obs.dtype == np.float32 and obs.shape == (26,)
    assert type(reward) is float and type(terminated) is bool and type(truncated) is bool
    assert isinstance(info, dict)
    # One step holds the action for step_duration of simulated time (0.2 s), all in the air here.
    assert info["t_air"] + info["t_under"] == pytest.approx(env.step_duration)
    assert info["min_range"] == pytest.approx(float(obs[:20].min()))


def test_observation_stays_in_space():
    env = huauv.NavEnv(ENV1, seed=1)
    env.action_space.seed(0)
    env.reset()
    for _ in range(200):
        obs, _, term, trunc, _ = env.step(env.action_space.sample())
        assert env.observation_space.contains(obs), obs
        if term or trunc:
            env.reset()


def test_truncated_is_the_time_limit():
    env = huauv.NavEnv({"scenario": "env1", "task": {"max_steps": 4}}, seed=0)
    env.reset()
    for k in range(1, 5):
        _, reward, term, trunc, info = env.step(HOVER)
        assert not term and reward == 0.0
        assert trunc == (k == 4), k
    assert info["outcome"] == "timeout" and info["step"] == 4
    with pytest.raises(RuntimeError, match="call reset"):
        env.step(HOVER)
    env.reset()
    assert env.step(HOVER)[3] is False  # usable again


def test_terminated_is_arrival_in_test_mode_only():
    # An arrival radius that holds at once: the test protocol ends the trial (terminal state);
    # the training protocol draws a new target and goes on (docs/model.md §5).
    cfg = {"scenario": "env1", "task": {"arrival_radius": 20.0, "train_arrival_radius": 20.0}}
    test = huauv.NavEnv(cfg, mode="test")
    test.reset()
    _, reward, term, trunc, info = test.step(HOVER)
    assert (reward, term, trunc, info["outcome"], info["arrived"]) == (100.0, True, False, "arrived", True)
    train = huauv.NavEnv(cfg, mode="train")
    _, info0 = train.reset()
    _, reward, term, trunc, info = train.step(HOVER)
    assert (reward, term, trunc, info["outcome"], info["arrived"]) == (100.0, False, False, "running", True)
    assert info["arrivals"] == 1 and not np.array_equal(info["target"], info0["target"])


def test_terminated_is_collision():
    # Climbing at full speed from the start (z = 2.5) into the ceiling bound: a collision.
    env = huauv.NavEnv(ENV1, mode="test")
    env.reset()
    for _ in range(500):
        _, reward, term, trunc, info = env.step([-1.0, 1.0, 0.0])
        if term or trunc:
            break
    assert term and not trunc
    assert info["outcome"] == "collision" and reward == -10.0
    assert info["collision_cause"] in ("ceiling", "range", "contact")


def episode(env, actions, seed=None):
    obs, _ = env.reset(seed=seed)
    out = [obs]
    for a in actions:
        obs, r, term, trunc, _ = env.step(a)
        out.append(obs)
        if term or trunc:
            break
    return np.array(out)


def test_seeding():
    actions = np.random.default_rng(0).uniform(-1, 1, (60, 3))
    a = episode(huauv.NavEnv(ENV1, seed=5, mode="test"), actions)
    b = episode(huauv.NavEnv(ENV1, seed=5, mode="test"), actions)
    assert np.array_equal(a, b)
    # reset(seed=...) starts the same sequence again on a used env.
    env = huauv.NavEnv(ENV1, seed=9, mode="test")
    episode(env, actions)
    assert np.array_equal(episode(env, actions, seed=5), a)
    # Without a seed, the next reset is the next episode (trial k + 1), not a repeat.
    assert not np.array_equal(episode(env, actions), a)
    # The test protocol fixes start and target, so a different seed differs by wind alone.
    w5 = huauv.NavEnv(ENV1, seed=5, mode="test")
    w6 = huauv.NavEnv(ENV1, seed=6, mode="test")
    c = episode(w6, actions)
    episode(w5, actions)
    assert not np.array_equal(a[:30], c[:30])
    assert not np.array_equal(w5.vehicle_state["wind"], w6.vehicle_state["wind"])
    # Without wind (and without sensor noise, the default), seeds give the same test episode.
    calm = {"scenario": "env1", "wind": {"enabled": False}}
    assert np.array_equal(episode(huauv.NavEnv(calm, seed=5, mode="test"), actions),
                          episode(huauv.NavEnv(calm, seed=6, mode="test"), actions))


@pytest.mark.parametrize("bad, err", [
    ([np.nan, 0, 0], "finite"),
    ([0, np.inf, 0], "finite"),
    ([0, 0], r"shape \(3,\)"),
    ([[0, 0, 0]], r"shape \(3,\)"),
    (np.zeros(4), r"shape \(3,\)"),
])
def test_bad_action_raises_and_env_stays_usable(bad, err):
    actions = np.random.default_rng(1).uniform(-1, 1, (10, 3))
    ref = episode(huauv.NavEnv(ENV1, seed=2), actions)
    env = huauv.NavEnv(ENV1, seed=2)
    obs = [env.reset()[0]]
    for i, a in enumerate(actions):
        if i == 4:
            with pytest.raises(ValueError, match=err):
                env.step(bad)
        obs.append(env.step(a)[0])
    assert np.array_equal(np.array(obs), ref)  # the bad call changed nothing


def test_step_before_reset_raises():
    with pytest.raises(RuntimeError, match="reset"):
        huauv.NavEnv(ENV1).step(HOVER)


def test_out_of_bounds_actions_are_clipped():
    # As the C++ env: each component is clipped to [-1, 1] (the clipped action is what the
    # observation reports as the previous action).
    a = huauv.NavEnv(ENV1, seed=4)
    b = huauv.NavEnv(ENV1, seed=4)
    a.reset(), b.reset()
    for big, clipped in (([5.0, -7.0, 0.3], [1.0, -1.0, 0.3]), ([-1e9, 2.0, -3.0], [-1.0, 1.0, -1.0])):
        oa, ra, *_ = a.step(np.array(big))
        ob, rb, *_ = b.step(np.array(clipped))
        assert np.array_equal(oa, ob) and ra == rb
        assert np.array_equal(oa[20:23], np.float32(clipped))


def test_config_forms_agree():
    by_path = huauv.NavEnv(ENV1).config_yaml
    text = "scenario: env1\nmethod: lee\nlee: {reference_speed: 0.25}\n"
    assert huauv.NavEnv(text).config_yaml == by_path
    assert huauv.NavEnv({"scenario": "env1", "method": "lee", "lee": {"reference_speed": np.float64(0.25)}}).config_yaml == by_path
    assert huauv.NavEnv(pathlib.Path(ENV1)).config_yaml == by_path
    assert "reference_speed: 0.25" in by_path


def test_config_errors_match_the_command_line(tmp, huauv_bin):
    bad = tmp / "bad.yaml"
    bad.write_text("task:\n  max_stepz: 5\n")
    r = run(huauv_bin, "config", "show", bad)
    assert r.returncode == 2
    cli = r.stderr.strip().removeprefix("huauv: config error: ")
    with pytest.raises(huauv.ConfigError) as e:
        huauv.NavEnv(str(bad))
    assert str(e.value) == cli and "max_stepz" in cli
    assert isinstance(e.value, ValueError)
    with pytest.raises(ValueError, match="max_stepz"):
        huauv.NavEnv({"task": {"max_stepz": 5}})
    with pytest.raises(ValueError, match="max_steps"):
        huauv.NavEnv({"task": {"max_steps": "many"}})
    with pytest.raises(ValueError):
        huauv.NavEnv(str(tmp / "missing.yaml"))
    with pytest.raises(TypeError):
        huauv.NavEnv(42)
    with pytest.raises(ValueError, match="mode"):
        huauv.NavEnv(ENV1, mode="play")


def test_core_does_not_need_gymnasium():
    import subprocess
    import sys
    code = "import sys, huauv; huauv.NavEnv('default').reset(); print('gymnasium' in sys.modules)"
    env = dict(os.environ, PYTHONPATH=os.pathsep.join(p for p in sys.path if p))
    r = subprocess.run([sys.executable, "-c", code], stdout=subprocess.PIPE, text=True, check=True, env=env)
    assert r.stdout.strip() == "False"


def test_gymnasium_make():
    gymnasium = pytest.importorskip("gymnasium")
    import huauv.gym  # noqa: F401  (registers huauv/Nav-v0)
    env = gymnasium.make("huauv/Nav-v0", config=ENV1, mode="test")
    obs, info = env.reset(seed=5)
    assert env.observation_space.contains(obs)
    out = env.step(env.action_space.sample())
    assert len(out) == 5
