"""The `cpgwalk` console command: one module per command (or family), each adding its
subcommands with `add_commands(sub)`. Commands import the library; nothing in the library
imports a command module."""
from __future__ import annotations

import argparse
import os
import sys

from . import analysis, bench, demo, evaluate, figure, play, push_forensics, study, train


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="cpgwalk", description="The `cpgwalk` console command.")
    sub = p.add_subparsers(dest="command", required=True)
    demo.add_commands(sub)
    bench.add_commands(sub)
    figure.add_commands(sub)
    train.add_commands(sub)   # export-policy, train
    play.add_commands(sub)
    train.add_sweep(sub)
    evaluate.add_commands(sub)
    push_forensics.add_commands(sub)
    analysis.add_commands(sub)  # compare, compare-tables, report, symmetry, curve, manifest
    study.add_commands(sub)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    seconds = getattr(args, "seconds", None)  # None: not given, the command's default
    if seconds is not None and seconds <= 0:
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
