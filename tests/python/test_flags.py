"""The console flags of `train` and `evaluate` are generated from their settings dataclasses
(one flag per field, named after it), and the older flag names still work as aliases."""
import dataclasses

import pytest

from cpgwalk.cli import build_parser
from cpgwalk.cli.flags import flag_name, given_settings, typed_flag
from cpgwalk.evaluation.settings import EvalSettings
from cpgwalk.rl.config import RESUMABLE, TrainConfig


def parse(*argv):
    return build_parser().parse_args(list(argv))


def option_strings(command: str) -> set[str]:
    sub = next(a for a in build_parser()._actions if a.dest == "command")
    return {s for a in sub.choices[command]._actions for s in a.option_strings}


@pytest.mark.parametrize("command,cls", [("train", TrainConfig), ("evaluate", EvalSettings)])
def test_every_field_has_its_flag(command, cls):
    flags = option_strings(command)
    missing = [f.name for f in dataclasses.fields(cls) if flag_name(f.name) not in flags]
    # The fields that are records, not settings: where a run switched physics (written by
    # `train --resume --switch-physics`) and what it was forked from (`train --fork-from`).
    assert missing == (["physics_switches", "forked_from"] if cls is TrainConfig else []), missing


def test_the_older_train_flags_are_aliases():
    args = parse("train", "--lr", "0.001", "--weight", "0.2", "--threads", "2", "--entropy", "0.01",
                 "--scenario", "a", "--hidden", "32", "32", "--seed", "5", "--no-tensorboard")
    given = given_settings(args, TrainConfig)
    assert given == {"scenario": "a", "symmetry_weight": 0.2, "seed": 5, "num_threads": 2, "learning_rate": 0.001,
                     "entropy_coef": 0.01, "hidden": [32, 32], "tensorboard": False}
    assert typed_flag(args, "learning_rate") == "--lr" and typed_flag(args, "seed") == "--seed"
    assert given_settings(parse("train", "--learning-rate", "0.001"), TrainConfig) == {"learning_rate": 0.001}
    # One value of a per-env field is the value, several are one per env.
    assert given_settings(parse("train", "--scenario", "a", "b", "--push-force-n", "0", "300"), TrainConfig) == {
        "scenario": ["a", "b"], "push_force_n": [0.0, 300.0]}
    assert given_settings(parse("train"), TrainConfig) == {}  # nothing given: the config file or defaults


def test_the_older_evaluate_flags_are_aliases_and_defaults_are_the_dataclass():
    args = parse("evaluate", "--cap", "20", "--physics", "iterations20", "--scenarios", "a", "b")
    assert given_settings(args, EvalSettings) == {"scenarios": ["a", "b"], "cap_s": 20.0,
                                                  "physics_preset": "iterations20"}
    settings = EvalSettings(**given_settings(parse("evaluate", "--num-envs", "4"), EvalSettings)).validate()
    assert settings.chunk_episodes == 8  # 2 x num-envs, as before
    assert EvalSettings().validate().chunk_episodes == 16


def test_resumable_fields_are_one_list():
    # The fields a resumed run may change: where, how long and on how many threads it trains, and what it logs.
    assert RESUMABLE == ("total_steps", "num_threads", "snapshot_every_steps", "tensorboard", "ray", "workers")
