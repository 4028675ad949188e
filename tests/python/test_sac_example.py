"""examples/sac_cleanrl.py: a CleanRL-style PyTorch SAC trained against VecNavEnv for a short,
fixed budget beats a uniformly random policy (Debian's python3-torch; skipped without it)."""
import os
import sys

import pytest

torch = pytest.importorskip("torch")
sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))), "examples"))
import sac_cleanrl  # noqa: E402


def test_sac_beats_random():
    # 4000 env steps (8 envs), seed 1: SAC 9.8 against random 2.4 on the example's 16 episodes
    # (task.rng_streams 2; 10.4 and 4.1 with the old streams; seeds 2 and 3: docs/python.md);
    # the margin of 3 leaves room for another BLAS or CPU.
    actor = sac_cleanrl.train(total_steps=4000, num_envs=8, seed=1, log=None)
    sac = sac_cleanrl.mean_return(sac_cleanrl.deterministic(actor), episodes=32)
    rnd = sac_cleanrl.mean_return(sac_cleanrl.random_policy(1), episodes=32)
    assert sac > rnd + 3.0, (sac, rnd)
