"""`cpgwalk figure`: the paper's figures from this code, episodes and training curves."""
from __future__ import annotations

import argparse
import json
from dataclasses import dataclass
from typing import Optional

from ..files import check_output_file
from ..settings import setting
from ..viz.walk_trace import WARMUP_STEPS
from .flags import add_settings_flags, apply_defaults


@dataclass
class FigureCommand:
    out: str = setting(help="PNG file to write")
    csv: Optional[str] = setting(None, help="episode: the CSV written by cpgwalk-gait --csv")
    runs: Optional[list[str]] = setting(None, help="training: run folders (with progress.csv)")
    # Walk steps, not environment steps (`--steps` of `cpgwalk report`): hence not --steps.
    walk_steps: int = setting(4, help="trajectories: walk steps to draw")
    warmup_steps: int = setting(WARMUP_STEPS, help="trajectories: walk steps walked first so that the command "
                                "filter reaches the command")


def _figure(args: argparse.Namespace) -> int:
    apply_defaults(args, FigureCommand)
    check_output_file(args.out, "--out")
    if args.name == "trajectories":
        from ..viz.figures import trajectories_figure
        summary = trajectories_figure(args.out, steps=args.walk_steps, warmup_steps=args.warmup_steps)
    elif args.name == "episode":
        from ..viz.plots import episode_figure
        if not args.csv:
            raise ValueError("figure episode needs --csv FILE (from cpgwalk-gait --csv)")
        summary = episode_figure(args.csv, args.out)
    else:
        from ..viz.plots import training_figure
        if not args.runs:
            raise ValueError("figure training needs --runs RUN_DIR [RUN_DIR ...]")
        summary = training_figure(args.runs, args.out)
    print(json.dumps(summary, indent=2))
    return 0


def add_commands(sub) -> None:
    f = sub.add_parser("figure", help="draw a figure of the paper from this code")
    f.add_argument("name", choices=["trajectories", "episode", "training"],
                   help="trajectories: the walk engine's oscillators for a four-step walk (Fig. traj); "
                        "episode: COM/ZMP/feet and joint tracking from a cpgwalk-gait CSV; "
                        "training: reward and losses of training runs")
    add_settings_flags(f, FigureCommand)
    f.set_defaults(func=_figure)
