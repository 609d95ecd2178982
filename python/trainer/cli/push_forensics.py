"""`cpgwalk push-forensics`: what happens at the pushes of Table I's pushed cells
(evaluation/push_forensics.py does the work): the same settings and episodes as
`cpgwalk evaluate`, every push recorded with the gait at its start and its outcome."""
from __future__ import annotations

import argparse
import json
import sys
from dataclasses import dataclass
from typing import Optional

from ..envs import MAX_THREADS
from ..envs.shared_settings import json_output, num_threads, policy
from ..evaluation.settings import EvalSettings
from ..files import check_distinct, check_output_file, write_atomic
from ..settings import setting
from .common import policy_file
from .evaluate import eval_settings
from .flags import add_settings_flags, settings_from_args


@dataclass
class PushForensicsCommand:
    """Where `cpgwalk push-forensics` writes: nothing here changes the pushes."""
    policy: list[str] = policy(["shipped"], detail="one tabulation each")
    num_threads: int = num_threads(1, detail="they do not change the results")
    out: Optional[str] = setting(None, help="JSON file of every push and the tabulations (required)")
    markdown: Optional[str] = setting(None, help="write the tabulations as markdown tables here")
    json: bool = json_output()


def _push_forensics(args: argparse.Namespace) -> int:
    from ..evaluation.push_forensics import collect, markdown, tabulate
    from ..evaluation.runner import load_policies
    from ..evaluation.settings import take_policies_defaults
    settings, given = eval_settings(args)
    cmd = settings_from_args(args, PushForensicsCommand)
    if not cmd.out:
        raise ValueError("--out: give the JSON file to write the pushes to")
    if not 1 <= cmd.num_threads <= MAX_THREADS:
        raise ValueError(f"--num-threads must be in [1, {MAX_THREADS}], got {cmd.num_threads}")
    forces = [f for f in settings.forces if f > 0]
    if not forces:
        raise ValueError("--push-force-n: give at least one force above 0 N (a cell without pushes has none to study)")
    check_distinct({"--out": cmd.out, "--markdown": cmd.markdown},
                   {"--policy": [policy_file(p) for p in cmd.policy]})
    check_output_file(cmd.out, "--out")
    if cmd.markdown:
        check_output_file(cmd.markdown, "--markdown")
    policies = load_policies(cmd.policy, settings.robot)
    take_policies_defaults(settings, policies, given)
    result = {"settings": {k: v for k, v in vars(settings).items()}, "cells": []}
    text = []
    for spec in policies:
        for scenario in settings.scenarios:
            for force in forces:
                events = collect(spec, settings, scenario, force, cmd.num_threads)
                table = tabulate(events)
                result["cells"].append({"policy": spec.name, "policy_sha256": spec.digest, "scenario": scenario,
                                        "force_n": force, "table": table, "pushes": events})
                text.append(markdown(f"{spec.name}, ({scenario}), {force:g} N", table))
                print(f"cpgwalk push-forensics: {spec.name} ({scenario}) {force:g} N: {table['all']['falls']} falls "
                      f"in {table['all']['pushes']} pushes", file=sys.stderr)
    write_atomic(cmd.out, json.dumps(result, indent=1) + "\n")
    if cmd.markdown:
        write_atomic(cmd.markdown, "# Push forensics\n\n" + "\n".join(text))
    print(json.dumps({"out": cmd.out, "cells": len(result["cells"])}) if cmd.json else "\n".join(text))
    return 0


def add_commands(sub) -> None:
    p = sub.add_parser("push-forensics", help="every push of Table I's pushed cells: the gait at its start, its "
                       "direction and outcome, and falls per push by direction, gait state and side")
    add_settings_flags(p, PushForensicsCommand)
    add_settings_flags(p, EvalSettings)
    p.set_defaults(func=_push_forensics)
