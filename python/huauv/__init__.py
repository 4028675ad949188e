"""huauv from Python: the HUAUV navigation task in the Gymnasium conventions (docs/python.md).

The core needs only numpy. ``huauv.gym`` adds a real ``gymnasium.Env`` and registers
"huauv/Nav-v0" when gymnasium is installed.
"""
import math

import numpy as np

from . import _core
from ._core import ACT_DIM, OBS_DIM, ConfigError, __version__, evaluate as _evaluate, version
from . import rl  # huauv.rl.Agent after a plain `import huauv`

__all__ = ["Box", "ConfigError", "NavEnv", "VecNavEnv", "evaluate", "observation_space", "action_space",
           "OUTCOMES", "COLLISION_CAUSES", "rl", "__version__", "version"]

# Codes of info["outcome"] / info["collision_cause"] in VecNavEnv (NavEnv gives the names).
OUTCOMES = {-1: "running", 0: "arrived", 1: "collision", 2: "timeout"}
COLLISION_CAUSES = {0: "none", 1: "range", 2: "floor", 3: "ceiling", 4: "contact"}


class Box:
    """A gymnasium.spaces.Box look-alike (shape, low, high, dtype, sample, contains)."""

    def __init__(self, low, high, shape=None, dtype=np.float32, seed=None):
        self.dtype = np.dtype(dtype)
        shape = tuple(shape) if shape is not None else np.shape(low)
        self.shape = shape
        self.low = np.broadcast_to(np.asarray(low, dtype=self.dtype), shape).copy()
        self.high = np.broadcast_to(np.asarray(high, dtype=self.dtype), shape).copy()
        self._rng = np.random.default_rng(seed)

    def seed(self, seed=None):
        self._rng = np.random.default_rng(seed)

    def sample(self):
        lo = np.where(np.isfinite(self.low), self.low, -1.0)
        hi = np.where(np.isfinite(self.high), self.high, lo + 1.0)
        return self._rng.uniform(lo, hi).astype(self.dtype)

    def contains(self, x):
        x = np.asarray(x)
        return x.shape == self.shape and bool(np.all(x >= self.low) and np.all(x <= self.high))

    def __repr__(self):
        return f"Box({self.low.min()}, {self.high.max()}, {self.shape}, {self.dtype})"


def observation_space(no_return=20.0, n=None, depth=False, velocity=False):
    """The 26 floats of docs/model.md §5: 20 ranges, the previous action, the relative yaw and
    pitch to the target and its distance; then z with task.observe_depth, and the velocity in
    the yaw frame (forward, left, up) with task.observe_velocity (docs/navigator.md)."""
    return _space(no_return, n, _core.obs_dim(depth, velocity))


def _space(no_return, n, dim):
    # dim: the environment's own obs_dim (C++ obs_dim(task)); the floats past the paper's 26 are unbounded.
    extra = dim - OBS_DIM
    low = np.array([0.0] * 20 + [-1.0] * 3 + [-math.pi, -math.pi / 2, 0.0] + [-np.inf] * extra, dtype=np.float32)
    high = np.array([no_return] * 20 + [1.0] * 3 + [math.pi, math.pi / 2, np.inf] + [np.inf] * extra,
                    dtype=np.float32)
    if n is not None:
        low, high = np.tile(low, (n, 1)), np.tile(high, (n, 1))
    return Box(low, high, dtype=np.float32)


def action_space(n=None):
    """[-1, 1]^3: forward speed, vertical speed, yaw change (docs/model.md §4)."""
    shape = (ACT_DIM,) if n is None else (n, ACT_DIM)
    return Box(-1.0, 1.0, shape=shape, dtype=np.float32)


class NavEnv(_core.NavEnv):
    """One HUAUV navigation environment: reset(seed=None, options=None) -> (obs, info),
    step(action) -> (obs, reward, terminated, truncated, info).

    config: a path, a YAML string, a dict, or "default"/"quick" (the command line's embedded
    configs). mode: "train" (goal sampler, as `huauv train`) or "test" (the Table II start and
    target, as `huauv eval`). seed: the seed of the first reset without one (default: the
    config's seed).
    """

    metadata = {"render_modes": []}
    render_mode = None

    def __init__(self, config="default", *, seed=None, mode="train"):
        super().__init__(config, seed=seed, mode=mode)
        self.observation_space = _space(self.no_return, None, self.obs_dim)
        self.action_space = action_space()

    def close(self):
        pass


class VecNavEnv(_core.VecNavEnv):
    """N NavEnvs stepped in C++ on `threads` worker threads; env i is NavEnv(config, seed=seed+i).

    step(actions[n, 3]) -> (obs[n, 26 or more], reward[n], terminated[n], truncated[n], info) with
    same-step auto-reset: a finished env's returned observation starts its next episode, its
    last observation is info["final_obs"][i] and info["_final_obs"][i] is True. The other info
    arrays describe the state after the action, before the auto-reset.
    """

    metadata = {"render_modes": [], "autoreset_mode": "same-step"}

    def __init__(self, n, config="default", *, seed=None, threads=None, mode="train"):
        super().__init__(n, config, seed=seed, threads=threads, mode=mode)
        self.single_observation_space = _space(self.no_return, None, self.obs_dim)
        self.single_action_space = action_space()
        self.observation_space = _space(self.no_return, n, self.obs_dim)
        self.action_space = action_space(n)

    def close(self):
        pass


def evaluate(policy, config, trials=None, seed=None, out=None, *, start=None, target=None,
             record_trajectories=True):
    """The Table II protocol of `huauv eval` with `policy` (obs[26] float32 -> action[3]; None
    or "lee" for the Lee baseline). trials and seed default to the config's eval.trials and
    seed; out is an HDF5 path (docs/hdf5_schema.md) or None. Returns the summary as a dict."""
    return _evaluate(policy, config, trials=trials, seed=seed, out=out, start=start, target=target,
                     record_trajectories=record_trajectories)
