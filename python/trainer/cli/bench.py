"""`cpgwalk bench`: the benchmark figures, or with --soak the soak run."""
from __future__ import annotations

import argparse
import json

from ..envs.registry import DEFAULT_PHYSICS_PRESET, PRE_PRESET_PHYSICS
from .common import seed_type


def _bench(args: argparse.Namespace) -> int:
    if args.soak:
        from ..bench.soak import format_soak, soak
        r = soak(steps=args.soak_steps, num_envs=args.soak_envs, threads=args.soak_threads,
                 force_n=args.soak_force, noise=args.soak_noise, seed=args.soak_seed)
        print(json.dumps(r, indent=2) if args.json else format_soak(r))
        return 0
    if args.rollout_paths:
        from ..bench.benchmarks import format_rollout_paths, rollout_paths
        if args.train_updates < 1:
            raise ValueError(f"--train-updates {args.train_updates}: --rollout-paths times at least 1 update per path")
        if args.steps_per_env is not None and args.steps_per_env < 1:
            raise ValueError(f"--steps-per-env {args.steps_per_env}: must be >= 1")
        r = rollout_paths(args.presets[-1], args.seconds, args.train_updates, steps_per_env=args.steps_per_env)
        print(json.dumps(r, indent=2) if args.json else format_rollout_paths(r))
        return 0
    from ..bench.benchmarks import format_table, run_benchmarks

    results = run_benchmarks(seconds=args.seconds, with_pybullet=not args.no_pybullet,
                             train_seconds=args.train_seconds, with_sb3=not args.no_sb3,
                             env_bench_envs=args.envs, presets=args.presets, train_updates=args.train_updates)
    print(json.dumps(results, indent=2) if args.json else format_table(results))
    return 0


def add_commands(sub) -> None:
    b = sub.add_parser("bench", help="physics, engine and controller throughput, memory; vs PyBullet")
    b.add_argument("--json", action="store_true", help="print the figures as JSON")
    b.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per measurement")
    b.add_argument("--no-pybullet", action="store_true", help="skip the PyBullet comparison")
    b.add_argument("--envs", type=int, default=8, help="envs of the batched learning-env measurement")
    b.add_argument("--train-seconds", type=float,
                   help="wall seconds per training-throughput measurement (default: half of --seconds; 0 skips)")
    b.add_argument("--no-sb3", action="store_true", help="skip the stable-baselines3 training comparison")
    b.add_argument("--presets", nargs="+", default=[PRE_PRESET_PHYSICS, DEFAULT_PHYSICS_PRESET],
                   help="physics presets measured side by side (one preset: no comparison; "
                        f"default: {PRE_PRESET_PHYSICS}, the settings before presets, then {DEFAULT_PHYSICS_PRESET})")
    b.add_argument("--train-updates", type=int, default=3,
                   help="timed updates of the shipped recipe per preset in the comparison (0: skip training)")
    b.add_argument("--rollout-paths", action="store_true",
                   help="instead: the env-only ceiling (8 envs, 2 threads, zero residuals) and training samples/s "
                        "of the shipped recipe with the policy acting in torch and in C++ (--rollout), side by "
                        "side under the last of --presets (e.g. --presets dt200_rows); --seconds per ceiling "
                        "measurement, --train-updates timed updates per path")
    b.add_argument("--steps-per-env", type=int, default=None,
                   help="with --rollout-paths: a shorter rollout than the recipe's 1,024 (a quick check only)")
    b.add_argument("--soak", action="store_true",
                   help="instead: the soak run (all scenarios, pushes, noise, random residuals)")
    b.add_argument("--soak-steps", type=int, default=1_000_000, help="env steps of the soak, over all envs")
    b.add_argument("--soak-envs", type=int, default=8)
    b.add_argument("--soak-threads", type=int, default=2)
    b.add_argument("--soak-force", type=float, default=300.0, help="push force (N) every 4 s")
    b.add_argument("--soak-noise", type=float, default=0.1, help="observation noise half-width")
    b.add_argument("--soak-seed", type=seed_type, default=0)
    b.set_defaults(func=_bench)
