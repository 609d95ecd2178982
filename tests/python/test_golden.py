"""COMAN's golden digests (coman_golden.py beside this file, tests/golden/coman.json): the walks of the
installed cpgwalk-gait, 2000 env steps on each scenario and the shipped policy's actions are
byte-identical to the recorded ones. Every commit of the robot-file refactor (issue 30) must
keep them; a deliberate change re-records them on main with its reason."""
import json

import pytest

import coman_golden as golden  # tests/python is on pytest's path (rootdir conftest)

RECORDED = json.loads(golden.GOLDEN.read_text())["digests"]


NAMES = {f"gait/{w}" for w in golden.WALKS} | {f"env/{s}" for s in golden.SCENARIOS} | {"policy"}


def recorded(name):
    if name not in RECORDED:
        pytest.skip(f"{name} not recorded yet: python tests/python/coman_golden.py record --only {name.split('/')[0]}")
    return RECORDED[name]


def test_the_golden_file_names_only_known_outputs_and_every_walk():
    assert set(RECORDED) <= NAMES
    assert {f"gait/{w}" for w in golden.WALKS} <= set(RECORDED)


def test_walks_are_byte_identical():
    now = golden.gait_digests(golden.gait_binary(None))
    assert {k: v for k, v in now.items() if RECORDED[f"gait/{k}"] != v} == {}


@pytest.mark.parametrize("scenario", golden.SCENARIOS)
def test_env_steps_are_byte_identical(scenario):
    assert golden.env_digest(scenario) == recorded(f"env/{scenario}")


def test_shipped_policy_actions_are_byte_identical():
    pytest.importorskip("torch")
    assert golden.policy_digest() == recorded("policy")


def test_a_changed_output_changes_its_digest(monkeypatch):
    # The check can fail: a shorter run, or another seed, hashes to another digest.
    monkeypatch.setattr(golden, "ENV_STEPS", 10)
    assert golden.env_digest("a") != recorded("env/a")
