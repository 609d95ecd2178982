"""Command-line flags generated from a settings dataclass (`cpgwalk.settings`): one flag
per field, named after it (`learning_rate` -> `--learning-rate`), plus the field's aliases
(`--lr`), its type, choices and help text, the dataclass default shown in the help. A flag
not given leaves the field to the dataclass (or to a config file): its value is None.
Each flag remembers how it was typed, so that an error can name the flag the user gave."""
from __future__ import annotations

import argparse
import dataclasses
import types
import typing
from typing import Any, Optional

from ..settings import default_of, documented_fields
from .common import seed_type

GIVEN = "given_flags"  # Namespace attribute: {field: the flag as typed}


def _remember(namespace: argparse.Namespace, dest: str, option_string: Optional[str]) -> None:
    given = getattr(namespace, GIVEN, None)
    if given is None:
        given = {}
        setattr(namespace, GIVEN, given)
    given[dest] = option_string


class _Store(argparse.Action):
    """Stores the value (one value of a `X | list` field as X, several as a list)."""

    def __init__(self, *args, scalar_or_list: bool = False, **kwargs):
        self.scalar_or_list = scalar_or_list
        super().__init__(*args, **kwargs)

    def __call__(self, parser, namespace, values, option_string=None):
        if self.scalar_or_list and isinstance(values, list) and len(values) == 1:
            values = values[0]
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
    if origin in (typing.Union, types.UnionType):  # `str | list`: one value, or one per env
        scalar = [a for a in typing.get_args(t) if a is not list and typing.get_origin(a) is not list][0]
        return scalar, True, True
    if origin is list:
        return typing.get_args(t)[0], True, False
    return t, False, False


def _show(v: Any) -> str:
    if isinstance(v, list):
        return " ".join(map(str, v)) if v else "none"
    if isinstance(v, bool):
        return "on" if v else "off"
    return repr(v) if v == "" else str(v)


def add_settings_flags(parser, cls) -> None:
    """One flag per documented field of the dataclass `cls`."""
    hints = typing.get_type_hints(cls)
    for f in documented_fields(cls):
        md = f.metadata
        names = [flag_name(f.name), *md["aliases"]]
        help_text = f"{md['help']} (default: {_show(default_of(f))})"
        t = hints[f.name]
        if t is bool:
            parser.add_argument(*names, f"--no-{f.name.replace('_', '-')}", dest=f.name, action=_Switch,
                                default=None, help=help_text)
            continue
        element, several, scalar_or_list = _element(t)
        kwargs: dict = {"dest": f.name, "default": None, "help": help_text, "action": _Store,
                        "type": seed_type if md["kind"] == "seed" else element}
        if several:
            kwargs["nargs"] = "+"
            kwargs["scalar_or_list"] = scalar_or_list
        if md["choices"]:
            kwargs["choices"] = list(md["choices"])
        if md["metavar"]:
            kwargs["metavar"] = md["metavar"]
        parser.add_argument(*names, **kwargs)


def given_settings(args: argparse.Namespace, cls) -> dict[str, Any]:
    """{field: value} of the flags given, in the dataclass's field order."""
    return {f.name: getattr(args, f.name) for f in dataclasses.fields(cls)
            if getattr(args, f.name, None) is not None}


def typed_flag(args: argparse.Namespace, field_name: str) -> str:
    """The flag as the user typed it (`--lr`), else the field's own flag."""
    return (getattr(args, GIVEN, None) or {}).get(field_name) or flag_name(field_name)
