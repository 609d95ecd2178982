"""The PPO trainer on the real environment: a short run learns without error and writes
its files; bad configs fail before any work; a run killed with SIGKILL and resumed ends
exactly where an uninterrupted run ends."""
import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from cpgwalk.rl.config import ConfigError, TrainConfig  # noqa: E402
from cpgwalk.rl.policy_file import LoadedPolicy  # noqa: E402
from cpgwalk.rl.trainer import Trainer  # noqa: E402

TINY = dict(scenario="a", total_steps=6 * 2 * 64, num_envs=2, num_threads=1, steps_per_env=64, epochs=2,
            minibatches=2, checkpoint_every=2, hidden=[16, 16], tensorboard=False, seed=3)


@pytest.mark.parametrize("algorithm", ["ppo", "ppo+msl", "ppo+psl"])
def test_a_short_run_trains_and_writes_its_files(tmp_path, algorithm):
    cfg = TrainConfig(algorithm=algorithm, symmetry_weight=0.1, **TINY)
    trainer = Trainer(cfg, tmp_path / "run", quiet=True)
    row = trainer.run()
    assert trainer.steps_done == cfg.total_steps
    for name in ("config.json", "checkpoint.pt", "progress.csv", "policy.pt"):
        assert (tmp_path / "run" / name).is_file(), name
    assert np.isfinite(row["policy_loss"]) and np.isfinite(row["value_loss"])
    if algorithm != "ppo":
        assert row["symmetry_loss"] != 0.0
    policy = LoadedPolicy(tmp_path / "run" / "policy.pt")
    assert policy(np.zeros((3, policy.obs_size), np.float32)).shape == (3, policy.act_size)


def test_bad_configs_fail_before_any_work(tmp_path):
    with pytest.raises(ConfigError, match="'algorithm'"):
        TrainConfig(algorithm="sac").validate()
    with pytest.raises(ConfigError, match="'minibatches'"):
        TrainConfig(num_envs=3, steps_per_env=10, minibatches=4).validate()
    with pytest.raises(ConfigError, match="unknown config field"):
        TrainConfig.from_dict({"learning_rat": 1e-3})
    bad = tmp_path / "bad.json"
    bad.write_text("{not json")
    with pytest.raises(ConfigError, match="not valid JSON"):
        TrainConfig.load(bad)
    with pytest.raises(ConfigError, match="not a run folder"):
        Trainer(None, tmp_path / "nothing", resume=True)
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "train", "--scenario", "q", "--run-dir",
                        str(tmp_path / "r")], capture_output=True, text=True)
    assert r.returncode == 2 and "'scenario'" in r.stderr
    assert not (tmp_path / "r").exists()


def _policy_state(run):
    return torch.load(run / "policy.pt", weights_only=False)["policy"]


def test_a_killed_run_resumes_to_the_same_result(tmp_path):
    cfg = json.dumps(dict(TINY, algorithm="ppo+psl", symmetry_weight=0.05, total_steps=10 * 2 * 64))
    (tmp_path / "cfg.json").write_text(cfg)
    cmd = [sys.executable, "-m", "cpgwalk", "train", "--config", str(tmp_path / "cfg.json"), "--quiet"]
    subprocess.run(cmd + ["--run-dir", str(tmp_path / "whole")], check=True, capture_output=True)

    killed = tmp_path / "killed"
    proc = subprocess.Popen(cmd + ["--run-dir", str(killed)], stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
    deadline = time.time() + 120
    # Let it pass its first checkpoint and get into the next updates, then SIGKILL it.
    while time.time() < deadline and not (killed / "checkpoint.pt").exists():
        time.sleep(0.05)
    time.sleep(0.3)
    proc.send_signal(signal.SIGKILL)
    proc.wait()
    assert (killed / "checkpoint.pt").exists()
    assert not (killed / "policy.pt").exists(), "the run finished before it was killed: make it longer"
    subprocess.run([sys.executable, "-m", "cpgwalk", "train", "--resume", str(killed), "--quiet"],
                   check=True, capture_output=True)
    a, b = _policy_state(tmp_path / "whole"), _policy_state(killed)
    for k in a:
        assert torch.equal(a[k], b[k]), k
    rows_a = (tmp_path / "whole" / "progress.csv").read_text().splitlines()
    rows_b = (killed / "progress.csv").read_text().splitlines()
    assert len(rows_a) == len(rows_b) == 11
    # Same learning figures (wall-clock columns differ).
    strip = lambda rows: [r.split(",")[:2] + r.split(",")[4:] for r in rows]  # noqa: E731
    assert strip(rows_a) == strip(rows_b)
