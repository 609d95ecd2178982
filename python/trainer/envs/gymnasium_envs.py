"""The Gymnasium faces of the learning environment: one env (`ComanEnv`) and a vector env
(`ComanVectorEnv`), both over `BatchedEnv`. Registered under the ids of `registry.ENV_IDS`."""
from __future__ import annotations

from typing import Any, Optional

import gymnasium as _gym
import numpy as np

from .. import _core
from .batched import ACTION_SIZE, FALL_REASONS, MAX_ENVS, OBSERVATION_SIZE, BatchedEnv


RENDER_MODES: list = []  # no renderer: `cpgwalk play --replay` writes an HTML replay instead


def _check_render_mode(where: str, render_mode) -> None:
    if render_mode is not None and render_mode not in RENDER_MODES:
        raise ValueError(f"{where}: render_mode {render_mode!r} is not supported (accepted: None; this env "
                         "has no renderer: `cpgwalk play --replay FILE.html` writes a 3D replay of an episode)")


def _check_options(where: str, options) -> None:
    """reset() takes no options: any given are refused, not ignored."""
    if options:
        keys = sorted(options) if isinstance(options, dict) else options
        raise ValueError(f"{where}.reset: unknown options {keys}; this env takes none (its settings are "
                         "keywords of the constructor or gymnasium.make)")


def _spaces():
    clip = float(_core.OBSERVATION_CLIP)
    obs_space = _gym.spaces.Box(-clip, clip, (OBSERVATION_SIZE,), np.float32)
    act_space = _gym.spaces.Box(-1.0, 1.0, (ACTION_SIZE,), np.float32)
    return obs_space, act_space


class ComanEnv(_gym.Env):
    """One environment (Gymnasium API) of the robot `robot=` names (COMAN by default; the
    ids of registry.env_ids pass it). `reset(seed=...)` rebuilds the terrain from the
    seed; without a seed the terrain is kept and the episode RNG continues."""

    metadata = {"render_modes": RENDER_MODES}

    def __init__(self, scenario: str = "b", render_mode: Optional[str] = None, **kwargs: Any):
        _check_render_mode("ComanEnv", render_mode)
        self.render_mode = render_mode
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
        _check_options("ComanEnv", options)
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

    metadata = {"autoreset_mode": _gym.vector.AutoresetMode.SAME_STEP, "render_modes": RENDER_MODES}

    def __init__(self, scenario: str = "b", num_envs: int = 1, num_threads: int = 1,
                 render_mode: Optional[str] = None, **kwargs: Any):
        _check_render_mode("ComanVectorEnv", render_mode)
        if isinstance(num_envs, bool) or not isinstance(num_envs, (int, np.integer)) or not 1 <= num_envs <= MAX_ENVS:
            raise ValueError(f"ComanVectorEnv: num_envs must be an integer in [1, {MAX_ENVS}], got {num_envs!r}")
        self.render_mode = render_mode
        self.num_envs = int(num_envs)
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

    def _base_seed(self, seed):
        """The C++ batch seeds env i with seed + i, as Gymnasium's own vector envs do with an
        int; a list of seeds is taken if it says the same ([s, s+1, ...] or all None)."""
        if not isinstance(seed, (list, tuple)):
            return seed
        if len(seed) != self.num_envs:
            raise ValueError(f"ComanVectorEnv.reset: a list of seeds needs one per env ({self.num_envs}), "
                             f"got {len(seed)}")
        if all(s is None for s in seed):
            return None
        first = seed[0]
        if first is None or any(s is None or s != first + i for i, s in enumerate(seed)):
            raise ValueError(f"ComanVectorEnv.reset: seeds {list(seed)}: env i is seeded with seed + i, so a list "
                             f"must be [s, s+1, ..., s+{self.num_envs - 1}] (or all None); pass the int s")
        return first

    def reset(self, *, seed=None, options: Optional[dict] = None):
        env = self._open_env()
        _check_options("ComanVectorEnv", options)
        seed = self._base_seed(seed)
        if seed is None and not self._seeded:
            seed = int(np.random.default_rng().integers(0, 2 ** 62))
        obs = env.reset(seed)
        self._seeded = True
        return obs, {}

    def step(self, actions):
        if not self._seeded:
            raise RuntimeError("ComanVectorEnv: step() before reset(); call reset() first")
        r = self._open_env().step(np.asarray(actions, dtype=np.float32))
        done = r.terminated | r.truncated
        infos = {"final_obs": r.final_observations, "_final_obs": done,
                 "episode_seconds": r.episode_seconds, "conquered": r.conquered,
                 "fall_reason": r.fall_reasons}
        return r.observations, r.rewards.astype(np.float64), r.terminated, r.truncated, infos
