"""The `cpgwalk` console command."""
from __future__ import annotations

import argparse
import json
import sys


def _demo(args: argparse.Namespace) -> int:
    from .demo import stand_summary

    summary = stand_summary(args.scenario, args.seconds, args.seed)
    print(json.dumps(summary, indent=2))
    return 0


def _bench(args: argparse.Namespace) -> int:
    from .bench import run_benchmarks

    results = run_benchmarks(seconds=args.seconds, with_pybullet=not args.no_pybullet)
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        from .bench import format_table

        print(format_table(results))
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="cpgwalk", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)

    d = sub.add_parser("demo", help="simulate COMAN in a scenario and print a summary")
    d.add_argument("--scenario", default="a", help="a (flat), b (uneven), c (tilting), d (islands)")
    d.add_argument("--seconds", type=float, default=10.0, help="simulated time (s)")
    d.add_argument("--seed", type=int, default=0)
    d.set_defaults(func=_demo)

    b = sub.add_parser("bench", help="physics throughput, threads scaling, memory; vs PyBullet")
    b.add_argument("--json", action="store_true", help="print the figures as JSON")
    b.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per measurement")
    b.add_argument("--no-pybullet", action="store_true", help="skip the PyBullet comparison")
    b.set_defaults(func=_bench)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if getattr(args, "seconds", 1.0) <= 0:
        print("cpgwalk: error: --seconds must be positive", file=sys.stderr)
        return 2
    try:
        return args.func(args)
    except (ValueError, TypeError) as e:
        print(f"cpgwalk: error: {e}", file=sys.stderr)
        return 2
