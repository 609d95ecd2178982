"""What happens at the pushes a policy fails: every push of a Table I cell's own episodes
(the same chunks, seeds and settings as `cpgwalk evaluate`), with the gait at its start
(the walk engine's state, support foot and progress through the step), its direction in
the robot's heading frame, and what came of it within the fall window (survived, fell and
why, how soon). Tabulated by direction, by gait state and by the side the push goes to
relative to the support foot, each with its falls per push and a 95 % Wilson interval.

The measurement behind the explanation of each Table I cell that stays below the paper's.
"""
from __future__ import annotations

import math
from collections import Counter
from typing import Optional

import numpy as np

from .. import _core
from ..envs import FALL_REASONS
from .runner import make_env, run_chunk
from .settings import EvalSettings, PolicySpec, chunk_ranges, chunk_seed

WALK_STATES: list[str] = list(_core.WALK_STATES)
OUTCOMES: list[str] = list(_core.PUSH_OUTCOMES)
SECTORS = ("front", "left", "back", "right")  # of the force, in the robot's heading frame
LATERAL = 0.5  # |sin(direction)| above which a push counts as sideways


def wilson(falls: int, n: int) -> Optional[tuple[float, float]]:
    """95 % Wilson score interval of a proportion."""
    if n == 0:
        return None
    z = 1.959963984540054
    p = falls / n
    centre = (p + z * z / (2 * n)) / (1 + z * z / n)
    half = z * math.sqrt(p * (1 - p) / n + z * z / (4 * n * n)) / (1 + z * z / n)
    return max(0.0, centre - half), min(1.0, centre + half)


def sector(direction_rad: float) -> str:
    """front: within 45 deg of the heading; left, back, right likewise."""
    k = int(math.floor((direction_rad + math.pi / 4) / (math.pi / 2))) % 4
    return SECTORS[k]


def lateral_side(direction_rad: float, support_foot: int) -> Optional[str]:
    """For a sideways push: 'over the support foot' (towards the support leg's side,
    which the stance leg can brace) or 'away from the support foot' (towards the swing
    leg's side, which only the next step can catch); None for a push along the heading."""
    s = math.sin(direction_rad)
    if abs(s) < LATERAL:
        return None
    towards_left = s > 0
    support_left = support_foot == 1
    return "over the support foot" if towards_left == support_left else "away from the support foot"


def collect(spec: PolicySpec, settings: EvalSettings, scenario: str, force_n: float,
            num_threads: int = 1) -> list[dict]:
    """Every settled push of the cell's episodes (indices 0 .. episodes-1, Table I's
    chunks and seeds), each a dict with its episode index."""
    env = make_env(settings, scenario, force_n, num_threads, record_pushes=True)
    events: list[dict] = []

    def take(episode_of_env: np.ndarray) -> None:
        got = env.take_push_events()
        for k in range(len(got["env"])):
            episode = int(episode_of_env[int(got["env"][k])])
            if episode < 0:
                continue  # an env past its last counted episode
            events.append({"episode": episode, "episode_s": float(got["episode_s"][k]),
                           "force_n": float(got["force_n"][k]), "direction_rad": float(got["direction_rad"][k]),
                           "walk_state": WALK_STATES[int(got["walk_state"][k])],
                           "support_foot": int(got["support_foot"][k]), "phase": float(got["phase"][k]),
                           "step_time_s": float(got["step_time_s"][k]),
                           "outcome": OUTCOMES[int(got["outcome"][k])],
                           "fall_reason": FALL_REASONS[int(got["fall_reason"][k])]
                           if OUTCOMES[int(got["outcome"][k])] == "fell" else None,
                           "fall_after_s": float(got["fall_after_s"][k])})

    for c, (first, last) in enumerate(chunk_ranges(settings.episodes, settings.chunk_episodes)):
        env.take_push_events()  # nothing from the previous chunk's leftover envs
        run_chunk(env, spec.policy, chunk_seed(settings.seed, scenario, force_n, c), first, last - first,
                  after_step=take)
    events.sort(key=lambda e: (e["episode"], e["episode_s"]))
    return events


def _rate(group: list[dict]) -> dict:
    judged = [e for e in group if e["outcome"] in ("survived", "fell")]  # a cut push has no outcome
    falls = sum(e["outcome"] == "fell" for e in judged)
    ci = wilson(falls, len(judged))
    return {"pushes": len(judged), "falls": falls,
            "falls_per_push": falls / len(judged) if judged else None,
            "ci95": list(ci) if ci else None}


def tabulate(events: list[dict]) -> dict:
    """Falls per push overall and by direction, gait state, support side and step phase;
    the reasons and timing of the falls."""
    by = lambda key: {k: _rate([e for e in events if key(e) == k])  # noqa: E731
                      for k in sorted({key(e) for e in events if key(e) is not None})}
    fell = [e for e in events if e["outcome"] == "fell"]
    return {"all": _rate(events),
            "by_direction": by(lambda e: sector(e["direction_rad"])),
            "by_walk_state": by(lambda e: e["walk_state"]),
            "by_side": by(lambda e: lateral_side(e["direction_rad"], e["support_foot"])),
            "by_step_phase": by(lambda e: f"{min(int(e['phase'] * 4), 3) * 25}-{min(int(e['phase'] * 4), 3) * 25 + 25} %"),
            "fall_reasons": dict(Counter(e["fall_reason"] for e in fell).most_common()),
            "fall_after_s_median": float(np.median([e["fall_after_s"] for e in fell])) if fell else None,
            "cut": sum(e["outcome"] == "cut" for e in events)}


def markdown(title: str, table: dict) -> str:
    """The tabulation as a markdown table: one row per group."""
    median = table["fall_after_s_median"]
    reasons = ", ".join(f"{k} {v}" for k, v in table["fall_reasons"].items()) or "none"
    lines = [f"**{title}**: {table['all']['falls']} falls in {table['all']['pushes']} pushes (falls by reason: "
             f"{reasons}; median time from push to fall {'-' if median is None else f'{median:.2f}'} s)", "",
             "| group | pushes | falls | falls per push [95 % CI] |", "|---|---|---|---|"]

    def row(name: str, r: dict) -> str:
        if not r["pushes"]:
            return f"| {name} | 0 | 0 | - |"
        lo, hi = r["ci95"]
        return f"| {name} | {r['pushes']} | {r['falls']} | {r['falls_per_push']:.3f} [{lo:.3f}, {hi:.3f}] |"
    lines.append(row("all", table["all"]))
    for part in ("by_direction", "by_walk_state", "by_side", "by_step_phase"):
        for k, r in table[part].items():
            lines.append(row(f"{part[3:].replace('_', ' ')}: {k}", r))
    return "\n".join(lines) + "\n"
