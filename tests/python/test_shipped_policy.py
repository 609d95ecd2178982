"""The policies that ship with the package: each loads, fits this build's environment, its
C++ export agrees with it and the commands take it by name; `cpgwalk play` uses `shipped`
by default, under the physics it was trained under."""
import json

import numpy as np
import pytest

pytest.importorskip("torch")

import cpgwalk  # noqa: E402
from cpgwalk import cli, envs  # noqa: E402
from cpgwalk.rl.policy_file import LoadedPolicy  # noqa: E402
from cpgwalk.paths import SHIPPED_POLICIES, SHIPPED_POLICY  # noqa: E402

# What each shipped policy met in training (its help text says the same in words).
TRAINED_ON = {"shipped": ("b", 0.0), "robust": (["a", "b", "c", "d"] * 2, 0.1)}


def test_every_shipped_policy_is_described_here():
    assert set(SHIPPED_POLICIES) == set(TRAINED_ON)


@pytest.mark.parametrize("name", sorted(SHIPPED_POLICIES))
def test_shipped_policy_fits_the_environment(name):
    p = LoadedPolicy(SHIPPED_POLICIES[name].path)
    assert (p.obs_size, p.act_size) == (envs.OBSERVATION_SIZE, envs.ACTION_SIZE)
    assert p.config.algorithm == "ppo+psl"
    assert (p.config.scenario, p.config.observation_noise) == TRAINED_ON[name]


@pytest.mark.parametrize("name", sorted(SHIPPED_POLICIES))
def test_shipped_export_matches_the_torch_policy(name):
    path = SHIPPED_POLICIES[name].path
    p = LoadedPolicy(path)
    cpp = cpgwalk._core.MlpPolicy(str(path.with_suffix(".txt")))
    obs = envs.BatchedEnv("b", 2, 1, 0).reset(0)
    assert np.abs(cpp.act(obs) - p(obs)).max() < 1e-5
    assert cpp.physics_preset == p.config.physics_preset


@pytest.mark.parametrize("name", sorted(SHIPPED_POLICIES))
def test_play_takes_it_by_name(name, capsys):
    assert cli.main(["play", "--policy", name, "--scenario", "a", "--seconds", "1", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["policy"].endswith(SHIPPED_POLICIES[name].file)
    assert summary["episode_s"] > 0


def test_play_uses_it_by_default(capsys):
    assert cli.main(["play", "--scenario", "a", "--seconds", "2", "--json"]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["policy"].endswith("coman_b_ppo_psl.pt")
    assert summary["episode_s"] > 0


def test_play_runs_under_the_policys_training_physics_unless_told(capsys):
    trained = LoadedPolicy(SHIPPED_POLICY).config.physics_preset
    other = next(p for p in envs.PHYSICS_PRESETS if p != trained)
    for flags, expected in (([], trained), (["--physics", other], other)):
        assert cli.main(["play", "--scenario", "a", "--seconds", "0.5", "--json", *flags]) == 0
        assert json.loads(capsys.readouterr().out)["physics_preset"] == expected
    assert cli.main(["play", "--policy", "baseline", "--scenario", "a", "--seconds", "0.5", "--json"]) == 0
    assert json.loads(capsys.readouterr().out)["physics_preset"] == envs.registry.DEFAULT_PHYSICS_PRESET
