"""The learning environments: a thin Python layer over the C++ BatchedEnv (physics,
walk engine, task, perturbations and observations are all stepped in C++ with the GIL
released), as a Gymnasium single env, a Gymnasium vector env, and the training API.

Layouts, scales and the symmetry maps come from the C++ side (`OBSERVATION_BLOCKS`,
`ACTION_BLOCKS`, `SYMMETRIES`): one source of truth.
"""
from __future__ import annotations

from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from . import ENV_IDS, _core, coman_urdf  # noqa: F401  (ENV_IDS re-exported)

OBSERVATION_SIZE: int = _core.OBSERVATION_SIZE
ACTION_SIZE: int = _core.ACTION_SIZE
OBSERVATION_BLOCKS: list[dict] = _core.OBSERVATION_BLOCKS
ACTION_BLOCKS: list[dict] = _core.ACTION_BLOCKS
SYMMETRIES: list[dict] = _core.SYMMETRIES
FALL_REASONS: list[str] = _core.FALL_REASONS
# Resource bounds of one batch (cpp/sim/include/cpgwalk/sim/batched_env.h says why).
MAX_ENVS: int = _core.MAX_ENVS
MAX_THREADS: int = _core.MAX_THREADS
# The keyword options of BatchedEnv (and of the Gymnasium envs, which pass them on).
ENV_OPTIONS = ("model_path", "max_episode_s", "observation_noise", "push_force_n", "push_interval_s",
               "push_duration_s", "engine_updates_per_step", "residual_cutoff_hz", "physics_preset")


def check_options(where: str, options: dict) -> None:
    """TypeError naming a misspelled keyword and the accepted ones."""
    unknown = sorted(set(options) - set(ENV_OPTIONS))
    if unknown:
        raise TypeError(f"{where}: unknown keyword(s) {', '.join(unknown)}; accepted: {', '.join(ENV_OPTIONS)}")


@dataclass
class StepResult:
    observations: np.ndarray        # [N, O], after auto-reset
    rewards: np.ndarray             # [N]
    terminated: np.ndarray          # [N] bool: fell
    truncated: np.ndarray           # [N] bool: time limit
    final_observations: np.ndarray  # [N, O]: last observation of an episode that ended
    fall_reasons: np.ndarray        # [N] int: index into FALL_REASONS
    episode_seconds: np.ndarray     # [N]: length of the episode that ended (or so far)
    conquered: np.ndarray           # [N]: objectives conquered in it


class BatchedEnv:
    """N environments stepped together in C++. Arrays returned are copies."""

    def __init__(self, scenario: str = "b", num_envs: int = 1, num_threads: int = 1, seed: int = 0,
                 **kwargs: Any):
        check_options("BatchedEnv", kwargs)
        kwargs.setdefault("model_path", coman_urdf())
        self._env = _core.BatchedEnv(scenario, num_envs, num_threads, seed, **kwargs)
        self.scenario = scenario
        self.num_envs = num_envs
        self.observation_size = OBSERVATION_SIZE
        self.action_size = ACTION_SIZE
        self.control_period_s: float = self._env.control_period_s

    def reset(self, seed: Optional[int] = None) -> np.ndarray:
        return self._env.reset(seed).copy()

    def step(self, actions: np.ndarray) -> StepResult:
        return StepResult(*(np.array(x, copy=True) for x in self._env.step(actions)))

    def mirrors(self):
        from .rl.mirror import Mirror  # torch only when learning
        return [Mirror.from_lists(s["name"], s["obs_source"], s["obs_sign"], s["act_source"], s["act_sign"])
                for s in SYMMETRIES]

    def robot_xy_yaw(self, i: int = 0) -> np.ndarray:
        return np.asarray(self._env.robot_xy_yaw(i))

    def objective(self, i: int = 0) -> tuple[float, float, float]:
        return self._env.objective(i)


class BaselinePolicy:
    """The paper's baseline: the walk engine alone with the proportional steering towards
    the objective. In this environment that is exactly the zero residual action."""

    def __call__(self, observations: np.ndarray) -> np.ndarray:
        obs = np.asarray(observations)
        return np.zeros(obs.shape[:-1] + (ACTION_SIZE,), dtype=np.float32)


def _spaces():
    import gymnasium as gym
    clip = float(_core.OBSERVATION_CLIP)
    obs_space = gym.spaces.Box(-clip, clip, (OBSERVATION_SIZE,), np.float32)
    act_space = gym.spaces.Box(-1.0, 1.0, (ACTION_SIZE,), np.float32)
    return obs_space, act_space


try:
    import gymnasium as _gym
except ImportError:  # gymnasium is optional for the C++ API
    _gym = None

if _gym is not None:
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

