"""`cpgwalk play`: one episode of a policy, summarized, optionally as an HTML replay. It is
the main job (scripts/demo.sh): a few sentences for a person and a progress bar on stderr,
the summary as JSON with --json."""
from __future__ import annotations

import argparse
import json
import math
from dataclasses import dataclass
from typing import Optional

from ..envs.registry import DEFAULT_PHYSICS_PRESET
from ..files import check_distinct, check_output_file
from ..settings import setting
from ..envs.shared_settings import (json_output, observation_noise, physics_preset, policy, push_force_n, robot,
                                   step_adjustment_deadband_m, step_adjustment_gain, step_adjustment_max_m,
                                   scenario, seconds, seed)
from .common import policy_file
from .flags import add_settings_flags, apply_defaults, given_settings
from ..progress import ProgressBar


@dataclass
class PlayCommand:
    policy: str = policy("shipped")
    robot: str = robot(detail="the policy must have been trained on it")
    scenario: str = scenario("b")
    seconds: float = seconds(30.0, of="of the episode (it ends earlier if COMAN falls)")
    seed: int = seed(0, of="the episode (terrain, pushes, noise)")
    push_force_n: float = push_force_n(0.0, aliases=["--push"])
    observation_noise: float = observation_noise(0.0, aliases=["--noise"])
    replay: Optional[str] = setting(None, help="write a self-contained HTML replay of the episode here")
    physics_preset: Optional[str] = physics_preset(None, aliases=["--physics"], detail="not given: the one the "
                                                   f"policy was trained under, {DEFAULT_PHYSICS_PRESET} for the baseline")
    # None of the three given: the policy's training setting (off for every shipped policy and the
    # baseline); any given: the flags, the others at their defaults (evaluate's rule).
    step_adjustment_gain: Optional[float] = step_adjustment_gain(None)
    step_adjustment_max_m: float = step_adjustment_max_m()
    step_adjustment_deadband_m: float = step_adjustment_deadband_m()
    json: bool = json_output()


def human_summary(s: dict) -> str:
    """The episode in a few sentences."""
    pushes = f", pushed with {s['push_force_n']:g} N every 4 s" if s["push_force_n"] else ""
    noise = f", observation noise ±{100 * s['observation_noise']:g} %" if s["observation_noise"] else ""
    sa = s.get("step_adjustment")
    adjusted = f", the engine's step adjustment at gain {sa['gain']:g}" if sa else ""
    lines = [f"Played policy {s['policy']} in scenario {s['scenario']} (seed {s['seed']}, physics "
             f"{s['physics_preset']}{pushes}{noise}{adjusted})."]
    if s["fell"]:
        lines.append(f"COMAN fell after {s['episode_s']:.1f} s ({s['fall_reason']}).")
    else:
        lines.append(f"COMAN stayed up for the whole {s['episode_s']:.1f} s.")
    lines.append(f"It walked {s['path_m']:.2f} m, conquered {s['objectives_conquered']} objective(s) and earned "
                 f"a reward of {s['reward']:.1f} ({s['reward_per_s']:.2f} per second).")
    if s.get("replay"):
        lines.append(f"Replay: {s['replay']} (open it in a browser).")
    return "\n".join(lines)


class EpisodeProgress:
    """The episode's simulated seconds as a progress bar on stderr: redrawn every simulated
    second on a terminal, a line at each quarter in a log (no flood of lines)."""

    def __init__(self, seconds: float, stream=None):
        self.bar = ProgressBar(max(1, math.ceil(seconds)), stream=stream, unit="sim s")
        self.every = 1 if self.bar.tty else max(1, math.ceil(seconds / 4))
        self.shown = 0

    def __call__(self, episode_s: float, last: bool = False) -> None:
        s = int(episode_s)
        if s >= self.shown + self.every or (last and s > self.shown):
            self.shown = s
            self.bar.update(min(s, self.bar.total))

    def close(self) -> None:
        self.bar.close()


def _play(args: argparse.Namespace) -> int:
    from ..envs.batched import STEP_ADJUSTMENT_FIELDS
    from ..rl.policy_file import load_policy, trained_physics, trained_step_adjustment
    from ..viz.play import play_episode
    # evaluate's rule (take_policies_defaults): any step-adjustment flag given, the flags decide
    # (the ones not given at their defaults); none given, the policy's own training setting.
    named_adjustment = bool(set(given_settings(args, PlayCommand)) & set(STEP_ADJUSTMENT_FIELDS))
    apply_defaults(args, PlayCommand)
    check_distinct({"--replay": args.replay}, {"--policy": policy_file(args.policy)})
    if args.replay:
        check_output_file(args.replay, "--replay")  # before the episode, not after it
    policy_, label = load_policy(args.policy, args.robot)
    physics = args.physics_preset or trained_physics(policy_) or DEFAULT_PHYSICS_PRESET
    adjust = trained_step_adjustment(policy_)
    if named_adjustment:
        gain = 0.0 if args.step_adjustment_gain is None else args.step_adjustment_gain
        adjust = (gain, args.step_adjustment_max_m, args.step_adjustment_deadband_m)
    progress = EpisodeProgress(args.seconds)
    try:
        summary = play_episode(policy_, args.scenario, seconds=args.seconds, seed=args.seed,
                               push_force_n=args.push_force_n, observation_noise=args.observation_noise,
                               replay=args.replay, physics_preset=physics, progress=progress, robot=args.robot,
                               step_adjustment=adjust)
        progress(summary["episode_s"], last=True)  # where it ended, if between two redraws
    finally:
        progress.close()
    summary["policy"] = label
    summary["step_adjustment"] = None if adjust is None or adjust[0] == 0 else dict(
        zip(("gain", "max_m", "deadband_m"), adjust))
    print(json.dumps(summary, indent=2) if args.json else human_summary(summary))
    return 0


def add_commands(sub) -> None:
    p = sub.add_parser("play", help="run a policy in a scenario, print a summary, write a replay")
    add_settings_flags(p, PlayCommand)
    p.set_defaults(func=_play)
