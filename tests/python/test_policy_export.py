"""A trained policy exported as plain text runs in C++ (Eigen) with the same outputs as
in torch, and the gait playback binary plays it."""
import json
import shutil
import subprocess
import sysconfig
from pathlib import Path

import numpy as np
import pytest

torch = pytest.importorskip("torch")

import cpgwalk  # noqa: E402
from cpgwalk import envs  # noqa: E402
from cpgwalk.rl.config import TrainConfig  # noqa: E402
from cpgwalk.rl.export import export_mlp_text  # noqa: E402
from cpgwalk.rl.policy_file import LoadedPolicy  # noqa: E402
from cpgwalk.rl.trainer import Trainer  # noqa: E402

pytestmark = pytest.mark.slow  # every test here trains, soaks or needs a trained run (docs/testing.md)


@pytest.fixture(scope="module")
def trained(tmp_path_factory):
    run = tmp_path_factory.mktemp("run")
    cfg = TrainConfig(scenario="a", total_steps=256, num_envs=2, steps_per_env=128, epochs=1, minibatches=2,
                      hidden=[32, 16], activation="elu", tensorboard=False, checkpoint_every=1)
    Trainer(cfg, run, quiet=True).run()
    text = export_mlp_text(run / "policy.pt", run / "policy.txt")
    return run / "policy.pt", text


def test_cpp_and_torch_agree_to_1e_5(trained):
    pt, text = trained
    torch_policy = LoadedPolicy(pt)
    cpp_policy = cpgwalk._core.MlpPolicy(str(text))
    assert (cpp_policy.observation_size, cpp_policy.action_size) == (envs.OBSERVATION_SIZE, envs.ACTION_SIZE)
    rng = np.random.default_rng(0)
    # Observations of the real environment plus random ones far outside the normalizer's range.
    env = envs.BatchedEnv("b", 4, 1, 0)
    obs = np.concatenate([env.reset(0), env.step(np.zeros((4, envs.ACTION_SIZE), np.float32)).observations,
                          rng.normal(0, 3, (32, envs.OBSERVATION_SIZE)).astype(np.float32)])
    diff = np.abs(cpp_policy.act(obs) - torch_policy(obs)).max()
    assert diff < 1e-5


def test_bad_export_files_are_reported(tmp_path, trained):
    _, text = trained
    with pytest.raises(ValueError, match="cannot open"):
        cpgwalk._core.MlpPolicy(str(tmp_path / "missing.txt"))
    truncated = tmp_path / "cut.txt"
    truncated.write_text(text.read_text()[:2000])
    with pytest.raises(ValueError, match="cut.txt: truncated"):
        cpgwalk._core.MlpPolicy(str(truncated))
    wrong = tmp_path / "wrong.txt"
    wrong.write_text("hello 1\n")
    with pytest.raises(ValueError, match="not a cpgwalk MLP export"):
        cpgwalk._core.MlpPolicy(str(wrong))


def test_the_playback_binary_plays_the_policy(tmp_path, trained):
    _, text = trained
    binary = shutil.which("cpgwalk-gait") or shutil.which("cpgwalk-gait", path=sysconfig.get_path("scripts"))
    if binary is None:
        pytest.skip("cpgwalk-gait is not installed")
    out = tmp_path / "summary.json"
    r = subprocess.run([binary, "--policy", str(text), "--scenario", "a", "--seconds", "2", "--quiet",
                        "--summary", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    s = json.loads(out.read_text())
    assert s["mode"] == "policy" and s["sim_seconds"] > 0 and "reward_per_s" in s
    bad = subprocess.run([binary, "--policy", str(tmp_path / "nope.txt"), "--quiet"], capture_output=True, text=True)
    assert bad.returncode == 2 and "--policy" in bad.stderr


def test_the_playback_binary_plays_under_the_policys_training_physics(tmp_path, trained):
    pt, text = trained
    binary = shutil.which("cpgwalk-gait") or shutil.which("cpgwalk-gait", path=sysconfig.get_path("scripts"))
    if binary is None:
        pytest.skip("cpgwalk-gait is not installed")
    trained_under = LoadedPolicy(pt).config.physics_preset
    header = text.read_text().splitlines()[1]
    assert header.endswith(f" physics {trained_under}")
    other = next(p for p in envs.PHYSICS_PRESETS if p != trained_under)
    moved = tmp_path / "moved.txt"
    moved.write_text(text.read_text().replace(header, header.replace(f"physics {trained_under}", f"physics {other}"), 1))
    assert cpgwalk._core.MlpPolicy(str(moved)).physics_preset == other

    def physics(*flags):
        out = tmp_path / "summary.json"
        r = subprocess.run([binary, "--policy", str(moved), "--scenario", "a", "--seconds", "2", "--quiet",
                            "--summary", str(out), *flags], capture_output=True, text=True)
        assert r.returncode == 0, r.stderr
        return json.loads(out.read_text())["physics_preset"]

    assert physics() == other
    assert physics("--physics", trained_under) == trained_under
