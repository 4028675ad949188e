"""huauv.evaluate: the Lee baseline reproduces `huauv eval` (every HDF5 dataset and result
attribute, and the summary line), and a Python policy gives the trials a NavEnv in the test
protocol gives."""
import h5py
import numpy as np
import pytest

import huauv
from conftest import config, run

PROVENANCE = {"wall_time_s", "git_commit", "version"}


def datasets(path):
    out, attrs = {}, {}
    with h5py.File(path, "r") as f:
        f.visititems(lambda n, o: out.__setitem__(n, o[()]) if isinstance(o, h5py.Dataset) else None)
        attrs = {k: f.attrs[k] for k in f.attrs if k not in PROVENANCE}
    return out, attrs


def assert_same_file(a, b):
    da, aa = datasets(a)
    db, ab = datasets(b)
    assert sorted(da) == sorted(db) and len(da) >= 2
    for k in da:
        assert da[k].dtype == db[k].dtype and da[k].shape == db[k].shape, k
        assert np.ascontiguousarray(da[k]).tobytes() == np.ascontiguousarray(db[k]).tobytes(), k
    assert sorted(aa) == sorted(ab)
    for k in aa:
        assert np.array_equal(np.asarray(aa[k]), np.asarray(ab[k])), k


@pytest.mark.parametrize("name, trials, seed", [("experiments/table2/lee_env1_water_air.yaml", 3, 0), ("experiments/table2/lee_env2_air_water.yaml", 3, 7),
                                                 ("experiments/table2/lee_env1_air_water.yaml", 2, 100), ("experiments/table2/lee_env2_water_air.yaml", 2, 1)])
def test_lee_matches_huauv_eval(tmp, huauv_bin, name, trials, seed):
    cli, py = tmp / "cli.h5", tmp / "py.h5"
    r = run(huauv_bin, "eval", config(name), "--trials", trials, "--seed", seed, "--out", cli)
    assert r.returncode == 0, r.stderr
    s = huauv.evaluate(None, config(name), trials=trials, seed=seed, out=py)
    assert s["line"] == r.stdout.splitlines()[0]  # then spdlog's timing line
    assert s["trials"] == trials and s["requested"] == trials
    assert_same_file(cli, py)
    with h5py.File(py) as f:
        assert f.attrs["policy"] == b"lee"  # fixed-length strings: bytes in h5py
        assert np.array_equal(f["eval/steps"][()], s["per_trial"]["steps"])


def test_start_target_overrides_match_huauv_eval(tmp, huauv_bin):
    cli, py = tmp / "cli.h5", tmp / "py.h5"
    r = run(huauv_bin, "eval", config("experiments/table2/lee_env1_water_air.yaml"), "--trials", 1, "--start", "1,1,-0.5",
            "--target", "0,0.5,1.5", "--out", cli)
    assert r.returncode == 0, r.stderr
    huauv.evaluate("lee", config("experiments/table2/lee_env1_water_air.yaml"), trials=1, start=[1, 1, -0.5], target=[0, 0.5, 1.5], out=py)
    assert_same_file(cli, py)
    # The same check and message as the command line, the override named as `start=[...]`.
    with pytest.raises(huauv.ConfigError, match=r"start=\[50, 0, 0\]: scenario.start: \(50, 0, 0\) is outside the tank"):
        huauv.evaluate(None, config("experiments/table2/lee_env1_water_air.yaml"), trials=1, start=[50, 0, 0])


def heading_policy(obs):
    # Turn toward the target, then fly at it: yaw change from the relative yaw, climb from the
    # relative pitch (docs/model.md §4-§5).
    yaw, pitch = float(obs[23]), float(obs[24])
    return np.array([1.0 if abs(yaw) < 0.3 else -1.0, np.clip(3 * pitch, -1, 1), np.clip(4 * yaw, -1, 1)])


def test_python_policy_is_the_test_protocol(tmp):
    cfg, seed, trials = config("experiments/table2/lee_env1_air_water.yaml"), 3, 3
    s = huauv.evaluate(heading_policy, cfg, trials=trials, seed=seed, out=tmp / "p.h5")
    env = huauv.NavEnv(cfg, seed=seed, mode="test")
    steps, rewards, t_air = [], [], []
    for i in range(trials):
        obs, _ = env.reset()
        rew = [0.0]
        while True:
            obs, r, term, trunc, info = env.step(heading_policy(obs))
            rew.append(r)
            if term or trunc:
                break
        steps.append(info["step"]), rewards.extend(rew), t_air.append(info["t_air"])
    assert list(s["per_trial"]["steps"]) == steps
    assert list(s["per_trial"]["t_air"]) == t_air
    assert s["trials"] == trials and max(steps) > 10
    with h5py.File(tmp / "p.h5") as f:
        assert f.attrs["policy"] == b"deterministic"
        assert np.array_equal(f["trajectory/reward"][()], rewards)


def test_bad_policy_output_raises():
    with pytest.raises(ValueError, match="policy.*finite"):
        huauv.evaluate(lambda o: [np.nan, 0, 0], "default", trials=1)
    with pytest.raises(ValueError, match=r"policy.*shape \(3,\)"):
        huauv.evaluate(lambda o: [0, 0], "default", trials=1)
    with pytest.raises(ZeroDivisionError):
        huauv.evaluate(lambda o: 1 / 0, "default", trials=1)
    with pytest.raises(TypeError):
        huauv.evaluate(5, "default", trials=1)
