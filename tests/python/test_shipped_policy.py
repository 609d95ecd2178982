"""The policy that ships with the package: it loads, fits this build's environment, its
C++ export agrees with it, and `cpgwalk play` uses it by default, under the physics it
was trained under."""
import json

import numpy as np
import pytest

pytest.importorskip("torch")

import cpgwalk  # noqa: E402
from cpgwalk import cli, envs  # noqa: E402
from cpgwalk.rl.policy_file import LoadedPolicy  # noqa: E402
from cpgwalk.paths import SHIPPED_POLICY  # noqa: E402


def test_shipped_policy_fits_the_environment():
    p = LoadedPolicy(SHIPPED_POLICY)
    assert (p.obs_size, p.act_size) == (envs.OBSERVATION_SIZE, envs.ACTION_SIZE)
    assert p.config.scenario == "b" and p.config.algorithm == "ppo+psl"


def test_shipped_export_matches_the_torch_policy():
    p = LoadedPolicy(SHIPPED_POLICY)
    cpp = cpgwalk._core.MlpPolicy(str(SHIPPED_POLICY.with_suffix(".txt")))
    obs = envs.BatchedEnv("b", 2, 1, 0).reset(0)
    assert np.abs(cpp.act(obs) - p(obs)).max() < 1e-5
    assert cpp.physics_preset == p.config.physics_preset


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
