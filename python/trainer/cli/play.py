"""`cpgwalk play`: one episode of a policy, summarized, optionally as an HTML replay."""
from __future__ import annotations

import argparse
import json

from ..envs.registry import DEFAULT_PHYSICS_PRESET, PHYSICS_PRESETS
from ..files import check_distinct, check_output_file
from .common import policy_file, seed_type


def _play(args: argparse.Namespace) -> int:
    from ..rl.policy_file import load_policy, trained_physics
    from ..viz.play import play_episode
    check_distinct({"--replay": args.replay}, {"--policy": policy_file(args.policy)})
    if args.replay:
        check_output_file(args.replay, "--replay")  # before the episode, not after it
    policy, label = load_policy(args.policy)
    physics = args.physics or trained_physics(policy) or DEFAULT_PHYSICS_PRESET
    summary = play_episode(policy, args.scenario, seconds=args.seconds, seed=args.seed,
                           push_force_n=args.push, observation_noise=args.noise, replay=args.replay,
                           physics_preset=physics)
    summary["policy"] = label
    print(json.dumps(summary, indent=2))
    return 0


def add_commands(sub) -> None:
    p = sub.add_parser("play", help="run a policy in a scenario, print a summary, write a replay")
    p.add_argument("--policy", default="shipped", help="'shipped' (default), 'baseline', or a policy .pt file")
    p.add_argument("--scenario", default="b")
    p.add_argument("--seconds", type=float, default=30.0)
    p.add_argument("--seed", type=seed_type, default=0)
    p.add_argument("--push", type=float, default=0.0, help="push force (N) every 4 s for 25 ms")
    p.add_argument("--noise", type=float, default=0.0, help="observation noise half-width (0.1 = +-10%%)")
    p.add_argument("--replay", help="write a self-contained HTML replay of the episode here")
    p.add_argument("--physics", choices=PHYSICS_PRESETS, help="physics preset (default: the one the policy was "
                   f"trained under; {DEFAULT_PHYSICS_PRESET} for the baseline)")
    p.set_defaults(func=_play)
