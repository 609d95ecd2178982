"""Pushes per episode and falls per push, from the episodes' durations.

Under evaluation the pushes are regular: the k-th starts at the first engine update at or
after k x interval (k >= 1), so an episode of duration t met ceil(t / interval) - 1 of
them, and its fall (if it fell) belongs to the last one when it came within the fall
window of that push's start (the C++ env's push_fall_window_s, exposed as
_core.PUSH_FALL_WINDOW_S; the push curriculum counts the same falls). The failure rate per
push of a cell is the falls so attributed over all the pushes its episodes met: how often a
push of that force topples the policy, a figure that does not depend on the cap or on how
long the policy survives between pushes.
"""
from __future__ import annotations

import math
from typing import Optional

from .. import _core

PUSH_FALL_WINDOW_S: float = _core.PUSH_FALL_WINDOW_S
_EPS = 1e-9


def pushes_met(duration_s: float, interval_s: float) -> int:
    return max(0, math.ceil(duration_s / interval_s - _EPS) - 1)


def fell_to_push(episode: dict, interval_s: float, window_s: float = PUSH_FALL_WINDOW_S) -> bool:
    n = pushes_met(episode["duration_s"], interval_s)
    return (not episode["capped"]) and n >= 1 and episode["duration_s"] - n * interval_s <= window_s + _EPS


def push_stats(episodes: list[dict], interval_s: float) -> dict:
    """The row fields of a pushed configuration: pushes met, falls within the window of a
    push, pushes survived per episode (mean) and falls per push."""
    met = [pushes_met(e["duration_s"], interval_s) for e in episodes]
    falls = [fell_to_push(e, interval_s) for e in episodes]
    pushes = sum(met)
    survived = [m - f for m, f in zip(met, falls)]
    rate: Optional[float] = sum(falls) / pushes if pushes else None
    return {"pushes": pushes, "push_falls": sum(falls),
            "pushes_survived_per_episode": sum(survived) / len(episodes) if episodes else None,
            "falls_per_push": rate}


def paper_falls_per_push(mean_duration_s: float, interval_s: float) -> Optional[float]:
    """The paper gives only mean durations: for a cell in which (nearly) every episode
    falls to a push, one fall per about t / interval pushes."""
    met = mean_duration_s / interval_s
    return 1.0 / met if met >= 1 else None
