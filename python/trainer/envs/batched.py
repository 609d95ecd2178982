"""The training API of the learning environments: `BatchedEnv`, a thin layer over the C++
BatchedEnv (physics, walk engine, task, perturbations and observations are all stepped in
C++ with the GIL released), and the baseline policy.

Layouts, scales and the symmetry maps come from the C++ side (`OBSERVATION_BLOCKS`,
`ACTION_BLOCKS`, `SYMMETRIES`): one source of truth.
"""
from __future__ import annotations

import contextlib
import threading
from dataclasses import dataclass
from typing import Any, Optional

import numpy as np

from .. import _core
from ..robots import DEFAULT_ROBOT, robot

OBSERVATION_SIZE: int = _core.OBSERVATION_SIZE
ACTION_SIZE: int = _core.ACTION_SIZE
OBSERVATION_BLOCKS: list[dict] = _core.OBSERVATION_BLOCKS
ACTION_BLOCKS: list[dict] = _core.ACTION_BLOCKS
SYMMETRIES: list[dict] = _core.SYMMETRIES
FALL_REASONS: list[str] = _core.FALL_REASONS
# Resource bounds of one batch (cpp/sim/env/include/cpgwalk/sim/env/batched_env.h says why).
MAX_ENVS: int = _core.MAX_ENVS
MAX_THREADS: int = _core.MAX_THREADS
# Bounds of the engine's step adjustment (engine::StepAdjustment, walk_engine.h).
MAX_STEP_ADJUSTMENT_GAIN: float = _core.MAX_STEP_ADJUSTMENT_GAIN
MAX_STEP_ADJUSTMENT_M: float = _core.MAX_STEP_ADJUSTMENT_M
# The learner's policy as the C++ rollout evaluates it (BatchedEnv.rollout; rl/cpp_rollout.py builds it).
RolloutPolicy = _core.RolloutPolicy
# The keyword options of BatchedEnv (and of the Gymnasium envs, which pass them on).
# The engine's step adjustment (engine::StepAdjustment), in the order (gain, max_m, deadband_m)
# that a policy file's trained setting and play's argument give them.
STEP_ADJUSTMENT_FIELDS = ("step_adjustment_gain", "step_adjustment_max_m", "step_adjustment_deadband_m")
ENV_OPTIONS = ("robot", "model_path", "max_episode_s", "observation_noise", "push_force_n", "push_interval_s",
               "push_duration_s", "engine_updates_per_step", "residual_cutoff_hz", "physics_preset",
               "push_interval_jitter_s", "push_force_min_fraction", "push_fall_window_s", "record_pushes",
               *STEP_ADJUSTMENT_FIELDS)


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
        # robot: a name or a robot file's path (robots.py); its file gives the C++ envs their
        # robot spec and, unless model_path is given, the URDF.
        self.robot = robot(kwargs.pop("robot", DEFAULT_ROBOT))
        if self.robot.urdf_package and not kwargs.get("model_path"):
            # C++ cannot ask a Python package where its files are: the package's own API does.
            kwargs["model_path"] = self.robot.urdf_path
        self._env = _core.BatchedEnv(scenario, num_envs, num_threads, seed, robot_file=self.robot.file, **kwargs)
        self.scenario = scenario
        self.num_envs = num_envs
        self.observation_size = OBSERVATION_SIZE
        self.action_size = ACTION_SIZE
        self.control_period_s: float = self._env.control_period_s
        # The C++ env refuses a second reset/step at once; this also covers the copy of
        # its output buffers, which another thread's step would overwrite.
        self._busy = threading.Lock()

    @contextlib.contextmanager
    def _exclusive(self):
        if not self._busy.acquire(blocking=False):
            raise RuntimeError("BatchedEnv used from two threads at once (reset/step of one env must not "
                               "overlap; give each thread its own env)")
        try:
            yield
        finally:
            self._busy.release()

    def reset(self, seed: Optional[int] = None) -> np.ndarray:
        with self._exclusive():
            return self._env.reset(seed).copy()

    def step(self, actions: np.ndarray) -> StepResult:
        with self._exclusive():
            return StepResult(*(np.array(x, copy=True) for x in self._env.step(actions)))

    def rollout(self, policy: "_core.RolloutPolicy", observations: np.ndarray, noise: np.ndarray) -> dict:
        """noise.shape[0] steps of every env with `policy` acting in C++ on the standard
        normals `noise` [T, N, A], from `observations` (those of the last reset or step).
        A dict of new arrays (`_core.BatchedEnv.rollout` lists them)."""
        with self._exclusive():
            return self._env.rollout(policy, observations, noise)

    def robot_xy_yaw(self, i: int = 0) -> np.ndarray:
        return np.asarray(self._env.robot_xy_yaw(i))

    def objective(self, i: int = 0) -> tuple[float, float, float]:
        return self._env.objective(i)

    def set_push_force_n(self, force_n) -> None:
        """The push magnitude (N) from each env's next push on: one value or one per env."""
        with self._exclusive():
            self._env.set_push_force_n(force_n)

    def take_push_events(self) -> dict[str, np.ndarray]:
        """The pushes settled since the last call, one entry per push in every array (with
        record_pushes=True; empty otherwise): `_core.BatchedEnv.take_push_events` names them."""
        with self._exclusive():
            return {k: np.asarray(v) for k, v in self._env.take_push_events().items()}

    def push_counts(self) -> tuple[np.ndarray, np.ndarray]:
        """(pushes, push_falls) per env since it was built: pushes started, and falls within
        push_fall_window_s of a push's start."""
        with self._exclusive():
            pushes, falls = self._env.push_counts()
        return np.asarray(pushes), np.asarray(falls)


class BaselinePolicy:
    """The paper's baseline: the walk engine alone with the proportional steering towards
    the objective. In this environment that is exactly the zero residual action."""

    def __call__(self, observations: np.ndarray) -> np.ndarray:
        obs = np.asarray(observations)
        return np.zeros(obs.shape[:-1] + (ACTION_SIZE,), dtype=np.float32)
