"""What the commands share: argparse types (the seed's lives with the flag generator, `settings_flags`)."""
from __future__ import annotations

from pathlib import Path

from ..settings_flags import SEED_MAX, seed_type  # noqa: F401  (re-exported)


def policy_file(name: str) -> Path | None:
    """The file a --policy value names (a shipped policy's, by its name; 'baseline': none),
    for checking outputs against inputs (files.check_distinct)."""
    from ..paths import named_policy_file
    return named_policy_file(name)
