"""gymnasium integration: huauv.gym.HuauvNavEnv is a real gymnasium.Env, registered as
"huauv/Nav-v0", so gymnasium.make("huauv/Nav-v0", config=...) works. Importing this module needs
gymnasium; the core package (huauv) does not."""
import gymnasium
import numpy as np
from gymnasium import spaces

from . import NavEnv

__all__ = ["HuauvNavEnv"]


class HuauvNavEnv(gymnasium.Env):
    metadata = {"render_modes": []}

    def __init__(self, config="default", seed=None, mode="train", render_mode=None):
        self._env = NavEnv(config, seed=seed, mode=mode)
        o, a = self._env.observation_space, self._env.action_space
        self.observation_space = spaces.Box(o.low, o.high, dtype=np.float32)
        self.action_space = spaces.Box(a.low, a.high, dtype=np.float32)
        self.render_mode = render_mode

    def reset(self, *, seed=None, options=None):
        super().reset(seed=seed)
        return self._env.reset(seed=seed, options=options)

    def step(self, action):
        return self._env.step(action)

    @property
    def unwrapped_core(self):
        return self._env


if "huauv/Nav-v0" not in gymnasium.registry:
    # max_episode_steps stays with the env (task.max_steps gives truncated itself).
    gymnasium.register(id="huauv/Nav-v0", entry_point=HuauvNavEnv)
