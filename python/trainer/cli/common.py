"""What the commands share: argparse types."""
from __future__ import annotations

import argparse
from pathlib import Path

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


def policy_file(name: str) -> Path | None:
    """The file a --policy value names (a shipped policy's, by its name; 'baseline': none),
    for checking outputs against inputs (files.check_distinct)."""
    from ..paths import named_policy_file
    return named_policy_file(name)
