"""The Gymnasium faces of the learning environment: one env (`ComanEnv`) and a vector env
(`ComanVectorEnv`), both over `BatchedEnv`. Registered under the ids of `registry.ENV_IDS`."""
from __future__ import annotations

from typing import Any, Optional

import gymnasium as _gym
import numpy as np

from .. import _core
from .batched import ACTION_SIZE, FALL_REASONS, OBSERVATION_SIZE, BatchedEnv


def _spaces():
    clip = float(_core.OBSERVATION_CLIP)
    obs_space = _gym.spaces.Box(-clip, clip, (OBSERVATION_SIZE,), np.float32)
    act_space = _gym.spaces.Box(-1.0, 1.0, (ACTION_SIZE,), np.float32)
    return obs_space, act_space


class ComanEnv(_gym.Env):
    """One COMAN environment (Gymnasium API). `reset(seed=...)` rebuilds the terrain from
    the seed; without a seed the terrain is kept and the episode RNG continues."""

    metadata = {"render_modes": []}

    def __init__(self, scenario: str = "b", **kwargs: Any):
        self.observation_space, self.action_space = _spaces()
        self._kwargs = kwargs
        self._env: Optional[BatchedEnv] = BatchedEnv(scenario, 1, 1, 0, **kwargs)
        self._seeded = False

    def _open_env(self) -> BatchedEnv:
        if self._env is None:
            raise RuntimeError("ComanEnv: the environment is closed; make a new one")
        return self._env

    def close(self):
        self._env = None  # frees the world; step() and reset() now raise
        super().close()

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        env = self._open_env()
        if seed is not None:
            _core.check_seed(seed)  # before Gymnasium's own seeding, whose message is less clear
        super().reset(seed=seed)
        if seed is None and not self._seeded:
            seed = int(self.np_random.integers(0, 2 ** 62))
        obs = env.reset(seed)
        self._seeded = True
        return obs[0], {}

    def step(self, action):
        env = self._open_env()
        a = np.asarray(action, dtype=np.float32)
        if a.shape != (ACTION_SIZE,):
            raise ValueError(f"action: expected shape ({ACTION_SIZE},), got {a.shape}")
        r = env.step(a.reshape(1, ACTION_SIZE))
        done = bool(r.terminated[0] or r.truncated[0])
        obs = r.final_observations[0] if done else r.observations[0]
        info = {"episode_seconds": float(r.episode_seconds[0]), "conquered": int(r.conquered[0]),
                "fall_reason": FALL_REASONS[int(r.fall_reasons[0])]}
        return obs, float(r.rewards[0]), bool(r.terminated[0]), bool(r.truncated[0]), info

class ComanVectorEnv(_gym.vector.VectorEnv):
    """N COMAN environments stepped in C++ threads; same-step auto-reset: an ended
    episode's last observation is in infos["final_obs"] (mask infos["_final_obs"])."""

    metadata = {"autoreset_mode": _gym.vector.AutoresetMode.SAME_STEP}

    def __init__(self, scenario: str = "b", num_envs: int = 1, num_threads: int = 1, **kwargs: Any):
        self.num_envs = num_envs
        self.single_observation_space, self.single_action_space = _spaces()
        self.observation_space = _gym.vector.utils.batch_space(self.single_observation_space, num_envs)
        self.action_space = _gym.vector.utils.batch_space(self.single_action_space, num_envs)
        self._env: Optional[BatchedEnv] = BatchedEnv(scenario, num_envs, num_threads, 0, **kwargs)
        self._seeded = False

    def _open_env(self) -> BatchedEnv:
        if self._env is None:
            raise RuntimeError("ComanVectorEnv: the environment is closed; make a new one")
        return self._env

    def close_extras(self, **kwargs):
        self._env = None  # frees the worlds; step() and reset() now raise

    def reset(self, *, seed: Optional[int] = None, options: Optional[dict] = None):
        env = self._open_env()
        if seed is None and not self._seeded:
            seed = int(np.random.default_rng().integers(0, 2 ** 62))
        self._seeded = True
        return env.reset(seed), {}

    def step(self, actions):
        r = self._open_env().step(np.asarray(actions, dtype=np.float32))
        done = r.terminated | r.truncated
        infos = {"final_obs": r.final_observations, "_final_obs": done,
                 "episode_seconds": r.episode_seconds, "conquered": r.conquered,
                 "fall_reason": r.fall_reasons}
        return r.observations, r.rewards.astype(np.float64), r.terminated, r.truncated, infos
