"""Run one policy episode in a scenario and summarize it (and optionally record it)."""
from __future__ import annotations

from typing import Callable, Optional

import numpy as np

from ..envs import FALL_REASONS, BatchedEnv
from ..envs.batched import STEP_ADJUSTMENT_FIELDS
from ..envs.registry import DEFAULT_PHYSICS_PRESET
from ..robots import DEFAULT_ROBOT


def play_episode(policy: Callable[[np.ndarray], np.ndarray], scenario: str, seconds: float = 30.0,
                 seed: int = 0, push_force_n: float = 0.0, observation_noise: float = 0.0,
                 replay: Optional[str] = None, physics_preset: str = DEFAULT_PHYSICS_PRESET,
                 progress: Optional[Callable[[float], None]] = None, robot: str = DEFAULT_ROBOT,
                 step_adjustment: Optional[tuple[float, float, float]] = None) -> dict:
    """One episode of `robot` (a name or a robot file); `progress`, if given, is told the
    episode's simulated seconds after each step; `step_adjustment`: the engine's (gain,
    max_m, deadband_m), None: off."""
    if not seconds > 0:
        raise ValueError(f"seconds must be > 0, got {seconds}")
    adjust = {}
    if step_adjustment is not None:
        adjust = dict(zip(STEP_ADJUSTMENT_FIELDS, step_adjustment))
    env = BatchedEnv(scenario, 1, 1, seed, robot=robot, max_episode_s=float(seconds), push_force_n=push_force_n,
                     observation_noise=observation_noise, physics_preset=physics_preset, **adjust)
    obs = env.reset(seed)
    recorder = None
    if replay:
        from .replay import ReplayRecorder
        recorder = ReplayRecorder(env, scenario, seed)
    total, steps = 0.0, 0
    start = env.robot_xy_yaw(0)
    path = 0.0
    last = start
    while True:
        r = env.step(policy(obs))
        steps += 1
        total += float(r.rewards[0])
        now = env.robot_xy_yaw(0)
        path += float(np.hypot(*(now[:2] - last[:2])))
        last = now
        if recorder:
            recorder.record(r)
        if progress:
            progress(float(r.episode_seconds[0]))
        if r.terminated[0] or r.truncated[0]:
            break
        obs = r.observations
    summary = {"scenario": scenario, "seed": seed, "push_force_n": push_force_n,
               "observation_noise": observation_noise, "physics_preset": physics_preset, "episode_s": float(r.episode_seconds[0]),
               "fell": bool(r.terminated[0]), "fall_reason": FALL_REASONS[int(r.fall_reasons[0])],
               "reward": total, "reward_per_s": total / max(float(r.episode_seconds[0]), 1e-9),
               "objectives_conquered": int(r.conquered[0]), "path_m": path, "steps": steps}
    if recorder:
        recorder.save(replay)
        summary["replay"] = replay
    return summary
