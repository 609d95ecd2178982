"""`cpgwalk study`: the runs of a study folder, started, resumed or listed in one way.

A study folder holds one training config per run, `<name>.json` (a JSON object with an
"algorithm" field: a `cpgwalk train --config` file), beside that run's folder `<name>/`.

    cpgwalk study status docs/results/psl_study     # each run: steps done of its budget
    cpgwalk study run docs/results/psl_study        # start or resume every unfinished run

`run` starts one background `cpgwalk train` process per unfinished run, in the study
folder, its output in `<name>.log`: `--resume <name>` where `<name>/checkpoint.pt` exists,
else `--config <name>.json --run-dir <name>`. Runs that reached their budget are skipped.
Each process steps its envs on the threads its config names (the studies' configs: one),
so N runs keep N cores busy. Stop them at their next checkpoint, losing nothing, with
SIGUSR1 to each process id it prints (SIGTERM stops at once, losing the updates since the
last checkpoint); rerunning `run` resumes them."""
from __future__ import annotations

import argparse
import csv
import json
import subprocess
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Optional

from ..rl.config import TrainConfig
from ..settings import setting
from .flags import add_settings_flags, apply_defaults


@dataclass
class StudyRunCommand:
    only: Optional[list[str]] = setting(None, help="only these runs", metavar="NAME")
    dry_run: bool = setting(False, help="print the commands, start nothing")


@dataclass(frozen=True)
class StudyRun:
    name: str
    total_steps: int
    done_steps: int      # 0 before the first checkpoint
    has_checkpoint: bool

    @property
    def finished(self) -> bool:
        return self.has_checkpoint and self.done_steps >= self.total_steps

    def command(self) -> list[str]:
        if self.has_checkpoint:
            return ["cpgwalk", "train", "--resume", self.name, "--quiet"]
        return ["cpgwalk", "train", "--config", f"{self.name}.json", "--run-dir", self.name, "--quiet"]


def _done_steps(run_dir: Path) -> int:
    progress = run_dir / "progress.csv"
    if not progress.is_file():
        return 0
    with progress.open(newline="") as f:
        rows = list(csv.DictReader(f))
    return int(rows[-1]["steps"]) if rows else 0


def study_runs(folder: Path) -> list[StudyRun]:
    """The study's runs, by name; a config that does not load is refused by name."""
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder}: no such study folder")
    runs = []
    for path in sorted(folder.glob("*.json")):
        try:
            d = json.loads(path.read_text())
        except json.JSONDecodeError:
            continue  # not a config (the studies keep other JSON beside their configs)
        if not isinstance(d, dict) or "algorithm" not in d:
            continue
        cfg = TrainConfig.from_dict(d)  # a broken config is an error, not a skipped run
        run_dir = folder / path.stem
        if (run_dir / "config.json").is_file():  # the budget a resume continues to
            cfg = TrainConfig.load(run_dir / "config.json")
        runs.append(StudyRun(path.stem, cfg.total_steps, _done_steps(run_dir),
                             (run_dir / "checkpoint.pt").is_file()))
    if not runs:
        raise ValueError(f"{folder}: no run configs (<name>.json with an \"algorithm\" field)")
    return runs


def _status(args: argparse.Namespace) -> int:
    for r in study_runs(args.folder):
        state = "finished" if r.finished else "resumable" if r.has_checkpoint else "not started"
        print(f"{r.name:>16s}  {r.done_steps:>11,d} of {r.total_steps:>11,d} steps  {state}")
    return 0


def _run(args: argparse.Namespace) -> int:
    apply_defaults(args, StudyRunCommand)
    runs = study_runs(args.folder)
    if args.only:
        unknown = sorted(set(args.only) - {r.name for r in runs})
        if unknown:
            raise ValueError(f"--only {', '.join(unknown)}: not a run of {args.folder} "
                             f"(its runs: {', '.join(r.name for r in runs)})")
        runs = [r for r in runs if r.name in args.only]
    for r in runs:
        if r.finished:
            print(f"{r.name}: finished at {r.done_steps:,d} steps, skipped")
            continue
        shown = " ".join(r.command())
        if args.dry_run:
            print(f"(cd {args.folder} && {shown} > {r.name}.log 2>&1 &)")
            continue
        cmd = [sys.executable, "-m", "cpgwalk"] + r.command()[1:]
        with (args.folder / f"{r.name}.log").open("w") as log:
            p = subprocess.Popen(cmd, cwd=args.folder, stdout=log, stderr=subprocess.STDOUT,
                                 stdin=subprocess.DEVNULL, start_new_session=True)
        print(f"{r.name}: pid {p.pid}: {shown} (log {args.folder / r.name}.log)")
    return 0


def add_commands(sub) -> None:
    p = sub.add_parser("study", help="start, resume or list the runs of a study folder",
                       description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    actions = p.add_subparsers(dest="study_action", required=True)
    s = actions.add_parser("status", help="each run's steps against its budget")
    s.add_argument("folder", type=Path)
    s.set_defaults(func=_status)
    r = actions.add_parser("run", help="start or resume every unfinished run, one process each")
    r.add_argument("folder", type=Path)
    add_settings_flags(r, StudyRunCommand)
    r.set_defaults(func=_run)
