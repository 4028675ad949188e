"""The package as a newcomer uses it (issue 29): `import huauv` gives huauv.rl and a version, and a
scenario file is a config (docs/python.md)."""
import os
import re
import subprocess

import numpy as np
import pytest

import huauv

SRC = os.environ.get("HUAUV_SOURCE_DIR", ".")


def test_version_is_the_binarys():
    assert re.fullmatch(r"\d+\.\d+\.\d+", huauv.__version__)
    assert huauv.version.startswith(huauv.__version__ + " (commit ")
    out = subprocess.run([os.environ["HUAUV_BIN"], "--version"], capture_output=True, text=True).stdout
    assert out.strip() == "huauv " + huauv.version


def test_the_module_is_the_builds_under_test():
    # CTest's PYTHONPATH names the build being tested; another build's module must not shadow it.
    first = os.environ.get("PYTHONPATH", "").split(os.pathsep)[0]
    if not first:
        pytest.skip("no PYTHONPATH: a bare pytest run imports build/'s module")
    assert os.path.realpath(huauv.__file__).startswith(os.path.realpath(first) + os.sep), huauv.__file__


def test_plain_import_gives_rl():
    agent = huauv.rl.Agent("ddpg", huauv.OBS_DIM, huauv.ACT_DIM, params={"actor_hidden": [8], "critic_hidden": [8]})
    assert set(agent.get_weights()) >= {"actor", "critic"}


def test_a_scenario_file_is_a_config():
    env2 = os.path.join(SRC, "configs/scenarios/env2.yaml")
    env = huauv.NavEnv(env2, seed=0)
    same = huauv.NavEnv({"scenario": env2}, seed=0)
    a, b = env.reset()[0], same.reset()[0]
    assert np.array_equal(a, b)
    assert "risers" in env.config_yaml and env.config_yaml == same.config_yaml
