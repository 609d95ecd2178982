"""`cpgwalk demo`: COMAN holding its standing pose in a scenario, summarized."""
from __future__ import annotations

import argparse
import json

from ..envs.registry import SCENARIO_HELP
from .common import seed_type


def _demo(args: argparse.Namespace) -> int:
    from ..bench.stand import stand_summary

    summary = stand_summary(args.scenario, args.seconds, args.seed)
    print(json.dumps(summary, indent=2))
    return 0


def add_commands(sub) -> None:
    d = sub.add_parser("demo", help="simulate COMAN in a scenario and print a summary")
    d.add_argument("--scenario", default="a", help=SCENARIO_HELP)
    d.add_argument("--seconds", type=float, default=10.0, help="simulated time (s)")
    d.add_argument("--seed", type=seed_type, default=0)
    d.set_defaults(func=_demo)
