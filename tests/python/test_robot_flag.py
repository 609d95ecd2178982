"""--robot on play, evaluate and train: one setting (envs/shared_settings.py), default COMAN;
an unknown robot is an error naming it and the known robots before any work; a policy
trained on another robot is refused naming both; a run's config records its robot."""
import json
import subprocess
import sys

import pytest
import torch

from cpgwalk.evaluation.settings import EvalSettings
from cpgwalk.paths import SHIPPED_POLICY
from cpgwalk.rl.config import TrainConfig
from cpgwalk.rl.policy_file import load_policy
from test_robot_choice import other_robot  # tests/python is on pytest's path (rootdir conftest)


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "cpgwalk", *args], capture_output=True, text=True, cwd=cwd,
                          timeout=600)


@pytest.mark.parametrize("command", [["play"], ["evaluate", "--episodes", "1"], ["train", "--total-steps", "64"]])
def test_an_unknown_robot_fails_before_any_work(command, tmp_path):
    r = run(*command, "--robot", "nobot", cwd=tmp_path)
    assert r.returncode == 2, r.stderr
    assert "unknown robot 'nobot'" in r.stderr and "known: coman" in r.stderr, r.stderr
    assert not (tmp_path / "runs").exists()  # train made no run folder


def test_play_on_coman_by_name_is_the_default():
    given = run("play", "--robot", "coman", "--seconds", "1", "--json")
    default = run("play", "--seconds", "1", "--json")
    assert given.returncode == 0 and default.returncode == 0, given.stderr + default.stderr
    assert json.loads(given.stdout) == json.loads(default.stdout)


def test_play_refuses_a_policy_trained_on_another_robot(tmp_path):
    d = torch.load(SHIPPED_POLICY, weights_only=False)
    d["robot"] = "testbot"
    other = tmp_path / "testbot.pt"
    torch.save(d, other)
    for command in (["play", "--seconds", "1"], ["evaluate", "--episodes", "1"]):
        r = run(*command, "--policy", str(other))
        assert r.returncode == 2, r.stderr
        assert "trained on robot 'testbot', not on robot 'coman'" in r.stderr, r.stderr


def test_the_train_config_records_the_robot():
    assert json.loads(TrainConfig().to_json())["robot"] == "coman"
    old = json.loads(TrainConfig().to_json())
    del old["robot"]  # a config.json from before robots could be chosen: COMAN's
    assert TrainConfig.from_dict(old).robot == "coman"
    with pytest.raises(ValueError, match="config field 'robot' = 'nobot': unknown robot 'nobot'"):
        TrainConfig(robot="nobot").validate()


def test_comans_results_key_is_the_one_before_robots():
    key = EvalSettings().validate().key()
    assert "robot" not in key  # results files written before --robot are still resumed
    with pytest.raises(ValueError, match="--robot: unknown robot 'nobot'"):
        EvalSettings(robot="nobot").validate()


def test_a_policy_file_refuses_another_robot_naming_both(tmp_path):
    # The shipped file predates robots: it is COMAN's.
    policy, _ = load_policy(str(SHIPPED_POLICY), "coman")
    assert policy.robot == "coman"
    d = torch.load(SHIPPED_POLICY, weights_only=False)
    assert "robot" not in d and "robot" not in d["config"]
    d["robot"] = "testbot"
    other = tmp_path / "testbot_policy.pt"
    torch.save(d, other)
    with pytest.raises(ValueError) as e:
        load_policy(str(other), "coman")
    assert "trained on robot 'testbot', not on robot 'coman'" in str(e.value)
    policy, _ = load_policy(str(other), str(other_robot(tmp_path)))  # its own robot: accepted
    assert policy.robot == "testbot"
    with pytest.raises(ValueError, match="unknown robot 'nobot'"):
        load_policy(str(SHIPPED_POLICY), "nobot")
