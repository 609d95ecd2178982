"""Command-line flags generated from a settings dataclass (`cpgwalk.settings`): one flag
per field, named after its setting (`learning_rate` -> `--learning-rate`), plus the field's
aliases (`--lr`, older names kept for a release), its type, choices and help text, the
dataclass default shown in the help. The argparse dest is the setting's name, so that an
alias lands where its flag does. A flag not given leaves the field to the dataclass (or to
a config file): its value is None. Each flag remembers how it was typed, so that an error
can name the flag the user gave.

Library code (the analysis modules) and the console command (`cli/`) both generate their
flags here, so that this module imports neither."""
from __future__ import annotations

import argparse
import dataclasses
import types
import typing
from typing import Any, Optional

from .settings import default_of, documented_fields, setting_name

GIVEN = "given_flags"  # Namespace attribute: {field: the flag as typed}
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


def _remember(namespace: argparse.Namespace, dest: str, option_string: Optional[str]) -> None:
    given = getattr(namespace, GIVEN, None)
    if given is None:
        given = {}
        setattr(namespace, GIVEN, given)
    given[dest] = option_string


class _Store(argparse.Action):
    """Stores the value (one value of a `X | list` field as X, several as a list)."""

    def __init__(self, *args, scalar_or_list: bool = False, repeatable: bool = False, **kwargs):
        self.scalar_or_list = scalar_or_list
        self.repeatable = repeatable
        super().__init__(*args, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        if self.scalar_or_list and isinstance(values, list) and len(values) == 1:
            values = values[0]
        if self.repeatable and getattr(namespace, self.dest, None):  # `--set a=1 --set b=2`: both
            values = getattr(namespace, self.dest) + values
        setattr(namespace, self.dest, values)
        _remember(namespace, self.dest, option_string)


class _Switch(argparse.Action):
    """--name sets True, --no-name False."""

    def __init__(self, option_strings, dest, **kwargs):
        kwargs.pop("type", None)
        super().__init__(option_strings, dest, nargs=0, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        setattr(namespace, self.dest, not option_string.startswith("--no-"))
        _remember(namespace, self.dest, option_string)


def flag_name(field_name: str) -> str:
    return "--" + field_name.replace("_", "-")


def _element(t) -> tuple[type, bool, bool]:
    """(argparse type, takes several values, one value means a scalar) of a field type."""
    origin = typing.get_origin(t)
    if origin in (typing.Union, types.UnionType) and type(None) in typing.get_args(t):  # `X | None`: X
        rest = [a for a in typing.get_args(t) if a is not type(None)]
        return _element(rest[0] if len(rest) == 1 else typing.Union[tuple(rest)])
    if origin in (typing.Union, types.UnionType):  # `str | list`: one value, or one per env
        scalar = [a for a in typing.get_args(t) if a is not list and typing.get_origin(a) is not list][0]
        return scalar, True, True
    if origin is list:
        return typing.get_args(t)[0], True, False
    return t, False, False


def _show(v: Any) -> str:
    if v is None:
        return "none"
    if isinstance(v, list):
        return " ".join(map(str, v)) if v else "none"
    if isinstance(v, bool):
        return "on" if v else "off"
    return repr(v) if v == "" else str(v)


def _has_default(f: dataclasses.Field) -> bool:
    return f.default is not dataclasses.MISSING or f.default_factory is not dataclasses.MISSING


def alias_note(canonical: str, aliases) -> str:
    return "".join(f"; {a}: alias of {canonical}, to be removed in a release" for a in aliases)


def add_settings_flags(parser, cls) -> None:
    """One flag per documented field of the dataclass `cls` (a field without a default is a
    required flag)."""
    hints = typing.get_type_hints(cls)
    for f in documented_fields(cls):
        md = f.metadata
        name = setting_name(f)
        canonical = flag_name(name)
        names = [canonical, *md["aliases"]]
        shown = f"default: {_show(default_of(f))}" if _has_default(f) else "required"
        # argparse %-formats help texts; ours are plain text (a "10 %" would break --help).
        help_text = f"{md['help']} ({shown}{alias_note(canonical, md['aliases'])})".replace("%", "%%")
        t = hints[f.name]
        if t is bool:
            parser.add_argument(*names, f"--no-{name.replace('_', '-')}", dest=name, action=_Switch,
                                default=None, help=help_text)
            continue
        element, several, scalar_or_list = _element(t)
        kwargs: dict = {"dest": name, "default": None, "help": help_text, "action": _Store,
                        "type": seed_type if md["kind"] == "seed" else element}
        if not _has_default(f):
            kwargs["required"] = True
        if several:
            kwargs["nargs"] = "+"
            kwargs["scalar_or_list"] = scalar_or_list
            kwargs["repeatable"] = md["kind"] == "repeatable"
        if md["choices"]:
            kwargs["choices"] = list(md["choices"])
        if md["metavar"]:
            kwargs["metavar"] = md["metavar"]
        parser.add_argument(*names, **kwargs)


def given_settings(args: argparse.Namespace, cls) -> dict[str, Any]:
    """{field: value} of the flags given, in the dataclass's field order."""
    return {f.name: getattr(args, setting_name(f)) for f in dataclasses.fields(cls)
            if getattr(args, setting_name(f), None) is not None}


def settings_from_args(args: argparse.Namespace, cls):
    """The dataclass `cls` of the flags given, its defaults for the others."""
    return cls(**given_settings(args, cls))


def typed_flag(args: argparse.Namespace, field_name: str, cls=None) -> str:
    """The flag as the user typed it (`--lr`), else the setting's own flag (of the field
    `field_name` of `cls`, whose setting may have another name)."""
    name = field_name
    if cls is not None:
        name = next(setting_name(f) for f in dataclasses.fields(cls) if f.name == field_name)
    return (getattr(args, GIVEN, None) or {}).get(name) or flag_name(name)


def apply_defaults(args: argparse.Namespace, cls) -> argparse.Namespace:
    """The flags of `cls` not given set to its defaults, in place: for a command's own
    settings, read as `args.<setting>` (not for TrainConfig or EvalSettings, whose flags
    not given leave the field to a config file or the dataclass)."""
    for f in documented_fields(cls):
        if getattr(args, setting_name(f), None) is None:
            setattr(args, setting_name(f), default_of(f))
    return args


def as_typed(args: argparse.Namespace, cls, message: str) -> str:
    """A settings error that starts with a setting's own flag (`--push-force-n: ...`), told
    with the flag as the user typed it (`--forces: ...`): the error names what they gave."""
    for f in dataclasses.fields(cls):
        own, typed = flag_name(setting_name(f)), typed_flag(args, f.name, cls)
        rest = message[len(own):]
        if typed != own and message.startswith(own) and not rest[:1].isalnum() and rest[:1] not in "-_":
            return typed + rest
    return message
