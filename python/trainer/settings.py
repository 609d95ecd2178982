"""Settings declared once. A field of a settings dataclass (`rl.config.TrainConfig`,
`evaluation.settings.EvalSettings`) carries its own documentation: the help text of its
command-line flag, the flag's older aliases, its choices, and for a training run whether
it may change when the run is resumed. The console command generates one flag per field
from these (`settings_flags.py`), as CleanRL's scripts generate theirs from their Args
dataclass: adding a setting is adding a field."""
from __future__ import annotations

import dataclasses
from typing import Any, Callable, Optional, Sequence


def setting(default: Any = dataclasses.MISSING, *, help: str, factory: Optional[Callable[[], Any]] = None,
            aliases: Sequence[str] = (), choices: Optional[Sequence[str]] = None, resumable: bool = False,
            kind: Optional[str] = None, metavar: Optional[str] = None, name: Optional[str] = None) -> Any:
    """A dataclass field with its documentation.

    help: the flag's help text (and the field's documentation).
    aliases: further flags for the field, e.g. ``--lr`` beside ``--learning-rate``.
    choices: the accepted strings (argparse checks them too).
    resumable: a training run resumed with another value continues exactly (its results do
        not depend on it): such fields may be given with ``cpgwalk train --resume``.
    kind: "seed" for a 64-bit seed (its flag takes integers in [0, 2**64 - 1]);
        "repeatable" for a list whose flag may be given several times, each adding to it.
    name: the setting's name on the command line (its flag and argparse dest), where it is
        not the field's: a field that keeps an older name in files already written (an
        evaluation's `noise` is `--observation-noise`, the name every command gives it).
    """
    metadata = {"help": help, "aliases": tuple(aliases), "choices": tuple(choices) if choices else None,
                "resumable": resumable, "kind": kind, "metavar": metavar, "name": name}
    if factory is not None:
        return dataclasses.field(default_factory=factory, metadata=metadata)
    return dataclasses.field(default=default, metadata=metadata)


def documented_fields(cls) -> list[dataclasses.Field]:
    """The fields of `cls` declared with `setting`, in declaration order."""
    return [f for f in dataclasses.fields(cls) if "help" in f.metadata]


def default_of(f: dataclasses.Field) -> Any:
    return f.default_factory() if f.default is dataclasses.MISSING else f.default


def setting_name(f: dataclasses.Field) -> str:
    """The setting's name on the command line: `name`, else the field's."""
    return f.metadata.get("name") or f.name
