"""The `cpgwalk` console command."""
from __future__ import annotations

import argparse
import json
import os
import sys

from .walk_trace import WARMUP_STEPS

SEED_MAX = 2 ** 64 - 1  # the simulator's RNGs take 64-bit seeds


def seed_type(text: str) -> int:
    """argparse type of a seed: an integer in [0, 2**64 - 1]."""
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected an integer in [0, 2**64 - 1], got '{text}'") from None
    if not 0 <= v <= SEED_MAX:
        raise argparse.ArgumentTypeError(f"{v} is outside [0, 2**64 - 1]")
    return v


def _demo(args: argparse.Namespace) -> int:
    from .demo import stand_summary

    summary = stand_summary(args.scenario, args.seconds, args.seed)
    print(json.dumps(summary, indent=2))
    return 0


def _bench(args: argparse.Namespace) -> int:
    if args.soak:
        from .soak import run_command

        return run_command(args)
    from .bench import run_benchmarks

    results = run_benchmarks(seconds=args.seconds, with_pybullet=not args.no_pybullet,
                             train_seconds=args.train_seconds, with_sb3=not args.no_sb3,
                             env_bench_envs=args.envs, presets=args.presets, train_updates=args.train_updates)
    if args.json:
        print(json.dumps(results, indent=2))
    else:
        from .bench import format_table

        print(format_table(results))
    return 0


def _evaluate(args: argparse.Namespace) -> int:
    from .evaluate import run_command

    return run_command(args)


def _figure(args: argparse.Namespace) -> int:
    from .outputs import check_output_file
    check_output_file(args.out, "--out")
    if args.name == "trajectories":
        from .figures import trajectories_figure
        summary = trajectories_figure(args.out, steps=args.steps, warmup_steps=args.warmup_steps)
    elif args.name == "episode":
        from .plots import episode_figure
        if not args.csv:
            raise ValueError("figure episode needs --csv FILE (from cpgwalk-gait --csv)")
        summary = episode_figure(args.csv, args.out)
    else:
        from .plots import training_figure
        if not args.runs:
            raise ValueError("figure training needs --runs RUN_DIR [RUN_DIR ...]")
        summary = training_figure(args.runs, args.out)
    print(json.dumps(summary, indent=2))
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="cpgwalk", description=__doc__)
    sub = p.add_subparsers(dest="command", required=True)

    d = sub.add_parser("demo", help="simulate COMAN in a scenario and print a summary")
    d.add_argument("--scenario", default="a", help="a (flat), b (uneven), c (tilting), d (islands)")
    d.add_argument("--seconds", type=float, default=10.0, help="simulated time (s)")
    d.add_argument("--seed", type=seed_type, default=0)
    d.set_defaults(func=_demo)

    b = sub.add_parser("bench", help="physics, engine and controller throughput, memory; vs PyBullet")
    b.add_argument("--json", action="store_true", help="print the figures as JSON")
    b.add_argument("--seconds", type=float, default=20.0, help="simulated seconds per measurement")
    b.add_argument("--no-pybullet", action="store_true", help="skip the PyBullet comparison")
    b.add_argument("--envs", type=int, default=8, help="envs of the batched learning-env measurement")
    b.add_argument("--train-seconds", type=float,
                   help="wall seconds per training-throughput measurement (default: half of --seconds; 0 skips)")
    b.add_argument("--no-sb3", action="store_true", help="skip the stable-baselines3 training comparison")
    b.add_argument("--presets", nargs="+", default=["iterations20", "default"],
                   help="physics presets measured side by side (one preset: no comparison)")
    b.add_argument("--train-updates", type=int, default=3,
                   help="timed updates of the shipped recipe per preset in the comparison (0: skip training)")
    b.add_argument("--soak", action="store_true",
                   help="instead: the soak run (all scenarios, pushes, noise, random residuals)")
    b.add_argument("--soak-steps", type=int, default=1_000_000, help="env steps of the soak, over all envs")
    b.add_argument("--soak-envs", type=int, default=8)
    b.add_argument("--soak-threads", type=int, default=2)
    b.add_argument("--soak-force", type=float, default=300.0, help="push force (N) every 4 s")
    b.add_argument("--soak-noise", type=float, default=0.1, help="observation noise half-width")
    b.add_argument("--soak-seed", type=seed_type, default=0)
    b.set_defaults(func=_bench)

    f = sub.add_parser("figure", help="draw a figure of the paper from this code")
    f.add_argument("name", choices=["trajectories", "episode", "training"],
                   help="trajectories: the walk engine's oscillators for a four-step walk (Fig. traj); "
                        "episode: COM/ZMP/feet and joint tracking from a cpgwalk-gait CSV; "
                        "training: reward and losses of training runs")
    f.add_argument("--csv", help="episode: the CSV written by cpgwalk-gait --csv")
    f.add_argument("--runs", nargs="+", help="training: run folders (with progress.csv)")
    f.add_argument("--out", required=True, help="PNG file to write")
    f.add_argument("--steps", type=int, default=4, help="steps to draw")
    f.add_argument("--warmup-steps", type=int, default=WARMUP_STEPS,
                   help="steps walked first so that the command filter reaches the command")
    f.set_defaults(func=_figure)

    from .train_cli import add_commands
    add_commands(sub)

    e = sub.add_parser("evaluate", help="the paper's Table I: episode duration and reward per second "
                       "per policy, scenario and push force")
    e.add_argument("--policy", nargs="+", default=["shipped"],
                   help="'shipped' (default), 'baseline', or policy .pt files; several for one table")
    e.add_argument("--scenarios", nargs="+", default=["a", "b", "c", "d"])
    e.add_argument("--forces", nargs="+", type=float, default=[0.0, 300.0, 400.0],
                   help="push forces (N), every 4 s for 25 ms in a random horizontal direction")
    e.add_argument("--noise", type=float, default=0.1,
                   help="multiplicative observation noise half-width (0.1 = U[0.9, 1.1])")
    e.add_argument("--episodes", type=int, default=20, help="episodes per configuration (the paper: 1000)")
    e.add_argument("--cap", type=float, default=1000.0, help="episode time cap (s)")
    e.add_argument("--seed", type=seed_type, default=0)
    e.add_argument("--physics", default="default",
                   help="physics preset (cpgwalk.PHYSICS_PRESETS): default, or iterations20 (the previous settings)")
    e.add_argument("--num-envs", type=int, default=8, help="parallel envs per configuration")
    e.add_argument("--threads", type=int, help="C++ threads stepping them (default: min(2, cpus))")
    e.add_argument("--chunk-episodes", type=int,
                   help="episodes per chunk, the unit of resume (default 2 x num-envs)")
    e.add_argument("--results", help="JSON-lines file of finished chunks and rows; rerun to resume")
    e.add_argument("--markdown", help="write Table I (ours beside the paper's figures) here")
    e.add_argument("--record", metavar="DIR", help="write an HTML replay of each configuration's first episode")
    e.add_argument("--json", action="store_true", help="print the rows as JSON")
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    e.add_argument("--ray", metavar="ADDRESS", help="run the chunks as tasks on this Ray cluster ('auto', "
                   "'local', HOST:PORT or ray://HOST:10001); the results equal a local evaluation's")
    e.set_defaults(func=_evaluate)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if getattr(args, "seconds", 1.0) <= 0:
        print("cpgwalk: error: --seconds must be positive", file=sys.stderr)
        return 2
    try:
        return args.func(args)
    except (ValueError, TypeError, FileNotFoundError) as e:
        print(f"cpgwalk: error: {e}", file=sys.stderr)
        return 2
    except BrokenPipeError:  # the reader went away (`cpgwalk ... | head`): nothing to say
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())  # no second error at exit
        return 1
    except OSError as e:  # a disk or permission failure while running, not bad input
        print(f"cpgwalk: error: {e}", file=sys.stderr)
        return 1
    except KeyboardInterrupt:  # commands with something to resume say so themselves
        print("\ncpgwalk: interrupted", file=sys.stderr)
        return 130
