"""`cpgwalk evaluate`: the paper's Table I (evaluation/ does the work); one flag per
EvalSettings field, generated."""
from __future__ import annotations

import argparse
import json
import os
import sys
from pathlib import Path

from ..envs import MAX_THREADS
from ..evaluation.settings import EvalSettings
from ..files import check_distinct, check_output_dir, check_output_file, write_atomic
from .common import policy_file
from .flags import add_settings_flags, given_settings


def _evaluate(args: argparse.Namespace) -> int:
    from ..evaluation.runner import _record_dir_check, evaluate, load_policies
    from ..evaluation.settings import policies_physics
    from ..evaluation.table import markdown_table
    given = given_settings(args, EvalSettings)
    settings = EvalSettings(**given).validate()
    threads = args.threads if args.threads is not None else min(2, os.cpu_count() or 1)
    if not 1 <= threads <= MAX_THREADS:
        raise ValueError(f"--threads must be in [1, {MAX_THREADS}], got {threads}")
    # Fail before any policy is loaded or episode run, not after the evaluation.
    check_distinct({"--markdown": args.markdown, "--results": args.results},
                   {"--policy": [policy_file(p) for p in args.policy]})
    if args.markdown:
        check_output_file(args.markdown, "--markdown")
    if args.results:
        check_output_file(args.results, "--results")
    record = check_output_dir(args.record, "--record") if args.record else None
    _record_dir_check(record)
    run_eval = evaluate
    if getattr(args, "ray", None):  # chunks as Ray tasks (evaluation/distributed.py); Ray imported only then
        from ..evaluation.distributed import ray_evaluator
        run_eval = ray_evaluator(args.ray)
    policies = load_policies(args.policy)
    if "physics_preset" not in given:
        settings.physics_preset = policies_physics(policies)
        if not args.quiet:
            print(f"cpgwalk evaluate: physics {settings.physics_preset} (the policies' training physics; "
                  "--physics names another)", file=sys.stderr)
    try:
        result = run_eval(policies, settings, num_threads=threads,
                          results=Path(args.results) if args.results else None,
                          record_dir=record, progress=not args.quiet)
    except KeyboardInterrupt:
        msg = "cpgwalk evaluate: interrupted"
        if args.results:
            msg += f"; finished chunks are in {args.results}: run the same command to resume"
        print(msg, file=sys.stderr)
        return 130
    table = markdown_table(result)
    if args.markdown:
        try:
            Path(args.markdown).parent.mkdir(parents=True, exist_ok=True)
            write_atomic(args.markdown, "# Table I: ours against the paper\n\n" + table)
        except OSError:
            if not args.results:  # the table is all there is of the evaluation: not lost
                print(table)
            raise
        result["markdown"] = str(args.markdown)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(table)
    return 0


def add_commands(sub) -> None:
    e = sub.add_parser("evaluate", help="the paper's Table I: episode duration and reward per second "
                       "per policy, scenario and push force")
    e.add_argument("--policy", nargs="+", default=["shipped"],
                   help="'shipped' (default), 'baseline', or policy .pt files; several for one table")
    add_settings_flags(e, EvalSettings)
    e.add_argument("--threads", type=int, help="C++ threads stepping the envs (default: min(2, cpus))")
    e.add_argument("--results", help="JSON-lines file of finished chunks and rows; rerun to resume")
    e.add_argument("--markdown", help="write Table I (ours beside the paper's figures) here")
    e.add_argument("--record", metavar="DIR", help="write an HTML replay of each configuration's first episode")
    e.add_argument("--json", action="store_true", help="print the rows as JSON")
    e.add_argument("--quiet", action="store_true", help="no progress bar")
    e.add_argument("--ray", metavar="ADDRESS", help="run the chunks as tasks on this Ray cluster ('auto', "
                   "'local', HOST:PORT or ray://HOST:10001); the results equal a local evaluation's")
    e.set_defaults(func=_evaluate)
