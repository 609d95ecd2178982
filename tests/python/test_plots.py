"""The episode and training figures are written from real outputs, and bad inputs are
reported."""
import shutil
import subprocess
import sysconfig

import pytest

from cpgwalk import cli


def _binary():
    return shutil.which("cpgwalk-gait") or shutil.which("cpgwalk-gait", path=sysconfig.get_path("scripts"))


def test_episode_figure_from_the_gait_binary_csv(tmp_path):
    binary = _binary()
    if binary is None:
        pytest.skip("cpgwalk-gait is not installed")
    csv_path = tmp_path / "walk.csv"
    subprocess.run([binary, "--scenario", "a", "--vx", "0.2", "--seconds", "3", "--quiet", "--csv", str(csv_path),
                    "--summary", str(tmp_path / "s.json")], check=True)
    out = tmp_path / "episode.png"
    assert cli.main(["figure", "episode", "--csv", str(csv_path), "--out", str(out)]) == 0
    assert out.stat().st_size > 20_000


@pytest.mark.slow
def test_training_figure_from_a_real_run(tmp_path):
    pytest.importorskip("torch")
    from cpgwalk.rl.config import TrainConfig
    from cpgwalk.rl.trainer import Trainer
    cfg = TrainConfig(scenario="a", total_steps=256, num_envs=2, steps_per_env=64, epochs=1, minibatches=2,
                      hidden=[8], tensorboard=False, checkpoint_every=1)
    Trainer(cfg, tmp_path / "run", quiet=True).run()
    out = tmp_path / "training.png"
    assert cli.main(["figure", "training", "--runs", str(tmp_path / "run"), "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000


def test_bad_figure_inputs(tmp_path, capsys):
    assert cli.main(["figure", "episode", "--csv", str(tmp_path / "none.csv"), "--out", str(tmp_path / "x.png")]) == 2
    bad = tmp_path / "bad.csv"
    bad.write_text("a,b\n1,2\n")
    assert cli.main(["figure", "episode", "--csv", str(bad), "--out", str(tmp_path / "x.png")]) == 2
    assert "not a cpgwalk-gait CSV" in capsys.readouterr().err
