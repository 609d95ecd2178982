"""`cpgwalk evaluate`: the paper's Table I (evaluation/ does the work); one flag per
EvalSettings field, generated."""
from __future__ import annotations

import argparse
import json
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from ..envs import MAX_THREADS
from ..evaluation.settings import EvalSettings
from ..files import check_distinct, check_output_dir, check_output_file, write_atomic
from ..settings import setting
from ..envs.shared_settings import json_output, num_threads, policy, quiet, ray
from .common import policy_file
from .flags import add_settings_flags, as_typed, given_settings, settings_from_args, typed_flag


@dataclass
class EvaluateCommand:
    """How `cpgwalk evaluate` runs and where it writes: nothing here changes the results."""
    policy: list[str] = policy(["shipped"], detail="several for one table")
    num_threads: Optional[int] = num_threads(None, detail="they do not change the results; not given: min(2, cpus)",
                                             aliases=["--threads"])
    results: Optional[str] = setting(None, help="JSON-lines file of finished chunks and rows; rerun to resume")
    reuse_results: list[str] = setting(help="other --results files (read only, the same settings): chunks of "
                                       "the same policy file (by its sha256) are copied from them, not rerun",
                                       factory=list, metavar="FILE")
    markdown: Optional[str] = setting(None, help="write Table I (ours beside the paper's figures) here")
    record: Optional[str] = setting(None, help="write an HTML replay of each configuration's first episode "
                                    "into this folder", metavar="DIR")
    json: bool = json_output()
    quiet: bool = quiet()
    ray: Optional[str] = ray(None, of="the chunks as tasks (the results equal a local evaluation's)")


def eval_settings(args: argparse.Namespace) -> tuple[EvalSettings, dict]:
    """The EvalSettings of the flags given (validated, an error naming the flag as typed),
    and which fields were given."""
    given = given_settings(args, EvalSettings)
    try:
        return EvalSettings(**given).validate(), given
    except ValueError as e:
        raise ValueError(as_typed(args, EvalSettings, str(e))) from None


def _evaluate(args: argparse.Namespace) -> int:
    from ..evaluation.runner import _record_dir_check, evaluate, load_policies
    from ..evaluation.settings import take_policies_defaults
    from ..evaluation.table import markdown_table
    settings, given = eval_settings(args)
    flag = typed_flag(args, "num_threads")  # as typed: --num-threads or --threads
    cmd = settings_from_args(args, EvaluateCommand)
    threads = cmd.num_threads if cmd.num_threads is not None else min(2, os.cpu_count() or 1)
    if not 1 <= threads <= MAX_THREADS:
        raise ValueError(f"{flag} must be in [1, {MAX_THREADS}], got {threads}")
    # Fail before any policy is loaded or episode run, not after the evaluation.
    check_distinct({"--markdown": cmd.markdown, "--results": cmd.results},
                   {"--policy": [policy_file(p) for p in cmd.policy], "--reuse-results": cmd.reuse_results})
    if cmd.reuse_results and not cmd.results:
        raise ValueError("--reuse-results needs --results: the chunks it adopts are copied into that file")
    if cmd.markdown:
        check_output_file(cmd.markdown, "--markdown")
    if cmd.results:
        check_output_file(cmd.results, "--results")
    record = check_output_dir(cmd.record, "--record") if cmd.record else None
    _record_dir_check(record)
    run_eval = evaluate
    if cmd.ray:  # chunks as Ray tasks (evaluation/distributed.py); Ray imported only then
        from ..evaluation.distributed import ray_evaluator
        run_eval = ray_evaluator(cmd.ray)
    policies = load_policies(cmd.policy, settings.robot)
    for taken in take_policies_defaults(settings, policies, given):
        if not cmd.quiet:
            print(f"cpgwalk evaluate: {taken}", file=sys.stderr)
    try:
        result = run_eval(policies, settings, num_threads=threads,
                          results=Path(cmd.results) if cmd.results else None,
                          record_dir=record, progress=not cmd.quiet,
                          reuse=[Path(p) for p in cmd.reuse_results])
    except KeyboardInterrupt:
        msg = "cpgwalk evaluate: interrupted"
        if cmd.results:
            msg += f"; finished chunks are in {cmd.results}: run the same command to resume"
        print(msg, file=sys.stderr)
        return 130
    table = markdown_table(result)
    if cmd.markdown:
        try:
            Path(cmd.markdown).parent.mkdir(parents=True, exist_ok=True)
            write_atomic(cmd.markdown, "# Table I: ours against the paper\n\n" + table)
        except OSError:
            if not cmd.results:  # the table is all there is of the evaluation: not lost
                print(table)
            raise
        result["markdown"] = str(cmd.markdown)
    if cmd.json:
        print(json.dumps(result, indent=2))
    else:
        print(table)
    return 0


def add_commands(sub) -> None:
    e = sub.add_parser("evaluate", help="the paper's Table I: episode duration and reward per second "
                       "per policy, scenario and push force")
    add_settings_flags(e, EvaluateCommand)
    add_settings_flags(e, EvalSettings)
    e.set_defaults(func=_evaluate)
