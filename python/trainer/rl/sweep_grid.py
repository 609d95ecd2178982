"""`cpgwalk sweep --set FIELD=V1,V2 ...`: any TrainConfig setting as a grid axis of a sweep.
Values are separated by commas; a list value (hidden layers, one scenario per env) has its
elements separated by spaces, as on the `cpgwalk train` command line: `--set
"hidden=64 64,128 128"`. One value sets the field for every run, several multiply the runs."""
from __future__ import annotations

import dataclasses
import types
import typing
from typing import Any, Sequence

from .config import TrainConfig

# The fields a sweep sets itself, each from its own flag (or, for the symmetry weight, from
# --weight-msl/--weight-psl by algorithm); and the fields that are records, not settings.
OWN_FLAGS = {**{f: f"the sweep sets it from {flag}" for f, flag in (
    ("algorithm", "--algorithm"), ("seed", "--seed"), ("steps_per_env", "--steps-per-env"),
    ("total_steps", "--total-steps"), ("scenario", "--scenario"), ("num_envs", "--num-envs"),
    ("symmetry_weight", "--weight-msl and --weight-psl (by algorithm)"))},
    "ray": "a sweep's runs collect their rollouts locally; --ray spreads the runs over a Ray cluster"}
RECORDS = ("physics_switches", "forked_from")
SETTABLE = tuple(f.name for f in dataclasses.fields(TrainConfig) if f.name not in OWN_FLAGS and f.name not in RECORDS)

_TRUE, _FALSE = ("true", "on", "yes", "1"), ("false", "off", "no", "0")


def _scalar(t, text: str, field: str) -> Any:
    if t is bool:
        if text.lower() in _TRUE + _FALSE:
            return text.lower() in _TRUE
        raise ValueError(f"--set {field}={text}: expected true or false")
    try:
        return t(text)
    except ValueError:
        raise ValueError(f"--set {field}={text}: expected {'an integer' if t is int else 'a number'}") from None


def _value(field: str, text: str) -> Any:
    """One value of a field from its text, typed as the field is."""
    t = typing.get_type_hints(TrainConfig)[field]
    tokens = text.split()
    if not tokens:
        raise ValueError(f"--set {field}: an empty value")
    origin = typing.get_origin(t)
    if origin is list:
        return [_scalar(typing.get_args(t)[0], x, field) for x in tokens]
    if origin in (typing.Union, types.UnionType):  # `str | list`: one value, or one per env
        scalar = next(a for a in typing.get_args(t) if a is not list)
        values = [_scalar(scalar, x, field) for x in tokens]
        return values[0] if len(values) == 1 else values
    if len(tokens) > 1:
        raise ValueError(f"--set {field}={text}: takes one value per run (separate a grid's values by commas)")
    return _scalar(t, tokens[0], field)


def grid(entries: Sequence[str]) -> dict[str, list]:
    """{field: its values} of the --set entries, each field once."""
    axes: dict[str, list] = {}
    for entry in entries:
        field, eq, values = entry.partition("=")
        field = field.strip().replace("-", "_")
        if not eq:
            raise ValueError(f"--set {entry}: expected FIELD=VALUE[,VALUE...]")
        if field in OWN_FLAGS:
            raise ValueError(f"--set {field}: {OWN_FLAGS[field]}")
        if field not in SETTABLE:
            raise ValueError(f"--set {field}: not a training setting; the settings --set accepts: "
                             f"{', '.join(SETTABLE)}")
        if field in axes:
            raise ValueError(f"--set {field}: given twice (give its values once, separated by commas)")
        axes[field] = [_value(field, v) for v in values.split(",")]
    return axes


def label(value: Any) -> str:
    """A value in a run's folder name."""
    if isinstance(value, list):
        return "+".join(map(str, value))
    return str(value).lower() if isinstance(value, bool) else str(value)
