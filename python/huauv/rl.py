"""lib/rl's DDPG, SAC and TD3 learners from Python (docs/python.md, "Learners"): weights as NumPy
arrays and one update on a given batch and noise, for cross-checks against other implementations."""
from ._core import rl as _rl

Agent = _rl.Agent

__all__ = ["Agent"]
