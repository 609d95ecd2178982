"""`cpgwalk bench`: the benchmark figures, or with --soak the soak run."""
from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from typing import Optional

from ..envs.registry import DEFAULT_PHYSICS_PRESET, PRE_PRESET_PHYSICS
from ..settings import setting
from ..envs.shared_settings import (json_output, num_envs, num_threads, observation_noise, physics_preset,
                                    push_force_n, seconds, seed, total_steps)
from .flags import add_settings_flags, apply_defaults, typed_flag


@dataclass
class BenchCommand:
    """The benchmark's settings, then the soak's (--soak): the soak's were --soak-*, now the
    names every command gives them."""
    json: bool = json_output()
    seconds: float = seconds(20.0, of="per measurement")
    pybullet: bool = setting(True, help="the PyBullet comparison")
    num_envs: int = num_envs(8, detail="of the batched learning-env measurement, and of the soak",
                             aliases=["--envs", "--soak-envs"])
    train_seconds: Optional[float] = setting(None, help="wall seconds per training-throughput measurement "
                                             "(not given: half of --seconds; 0 skips)")
    sb3: bool = setting(True, help="the stable-baselines3 training comparison")
    physics_preset: list[str] = physics_preset(
        [PRE_PRESET_PHYSICS, DEFAULT_PHYSICS_PRESET], aliases=["--presets"],
        detail="several are measured side by side (one: no comparison; the default: the settings before "
               "presets, then the default preset)")
    train_updates: int = setting(3, help="timed updates of the shipped recipe per preset in the comparison "
                                 "(0: skip training)")
    rollout_paths: bool = setting(False, help="instead: the env-only ceiling (8 envs, 2 threads, zero residuals) "
                                  "and training samples/s of the shipped recipe with the policy acting in torch "
                                  "and in C++ (--rollout), side by side under the last of --physics-preset (e.g. "
                                  "--physics-preset dt200_rows); --seconds per ceiling measurement, "
                                  "--train-updates timed updates per path")
    steps_per_env: Optional[int] = setting(None, help="with --rollout-paths: a shorter rollout than the recipe's "
                                           "1,024 (a quick check only)")
    ray_workers: int = setting(0, help="with --rollout-paths: also both paths on this many workers of a "
                               "one-machine Ray cluster (--ray local --workers N), one env thread each (0: none)")
    soak: bool = setting(False, help="instead: the soak run (all scenarios, pushes, noise, random residuals)")
    total_steps: int = total_steps(1_000_000, detail="of the soak", aliases=["--soak-steps"])
    num_threads: int = num_threads(2, detail="of the soak", aliases=["--soak-threads"])
    push_force_n: float = push_force_n(300.0, detail="of the soak", aliases=["--soak-force"])
    observation_noise: float = observation_noise(0.1, aliases=["--soak-noise"])
    seed: int = seed(0, of="the soak", aliases=["--soak-seed"])


def _bench(args: argparse.Namespace) -> int:
    apply_defaults(args, BenchCommand)
    if args.soak:
        from ..bench.soak import format_soak, soak
        r = soak(steps=args.total_steps, num_envs=args.num_envs, threads=args.num_threads,
                 force_n=args.push_force_n, noise=args.observation_noise, seed=args.seed)
        print(json.dumps(r, indent=2) if args.json else format_soak(r))
        return 0
    if args.rollout_paths:
        from ..bench.benchmarks import format_rollout_paths, rollout_paths
        if args.train_updates < 1:
            raise ValueError(f"--train-updates {args.train_updates}: --rollout-paths times at least 1 update per path")
        if args.steps_per_env is not None and args.steps_per_env < 1:
            raise ValueError(f"--steps-per-env {args.steps_per_env}: must be >= 1")
        if args.ray_workers < 0 or (args.ray_workers and 8 % args.ray_workers):
            raise ValueError(f"--ray-workers {args.ray_workers}: must be 0 or divide the recipe's 8 envs (1, 2, 4, 8)")
        r = rollout_paths(args.physics_preset[-1], args.seconds, args.train_updates, steps_per_env=args.steps_per_env,
                          ray_workers=args.ray_workers)
        print(json.dumps(r, indent=2) if args.json else format_rollout_paths(r))
        return 0
    from ..bench.benchmarks import format_table, run_benchmarks

    if args.num_envs < 1:
        raise ValueError(f"{typed_flag(args, 'num_envs')} {args.num_envs}: must be >= 1")
    results = run_benchmarks(seconds=args.seconds, with_pybullet=args.pybullet,
                             train_seconds=args.train_seconds, with_sb3=args.sb3,
                             env_bench_envs=args.num_envs, presets=args.physics_preset,
                             train_updates=args.train_updates)
    print(json.dumps(results, indent=2) if args.json else format_table(results))
    return 0


def add_commands(sub) -> None:
    b = sub.add_parser("bench", help="physics, engine and controller throughput, memory; vs PyBullet")
    add_settings_flags(b, BenchCommand)
    b.set_defaults(func=_bench)
