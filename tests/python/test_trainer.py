"""The PPO trainer on the real environment: a short run learns without error and writes
its files; bad configs fail before any work; a run killed with SIGKILL and resumed ends
exactly where an uninterrupted run ends."""
import json
import os
import shutil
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
@pytest.mark.slow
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


@pytest.mark.slow  # many console processes, each paying the imports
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


@pytest.mark.parametrize("field,value,why", [
    ("learning_rate", float("inf"), r"must be a finite number"),
    ("learning_rate", "fast", r"must be a finite number"),
    ("learning_rate", 2.0, r"must be in \(0, 1\]"),
    ("epochs", True, r"must be an integer in \[1, "),
    ("epochs", 2.5, r"must be an integer in \[1, "),
    ("num_envs", 5000, r"must be an integer in \[1, 1024\]"),
    ("num_threads", 100000, r"must be an integer in \[1, 64\]"),
    ("init_log_std", float("nan"), r"must be a finite number"),
    ("init_log_std", 5.0, r"must be in \[-10, 1\]"),
    ("symmetry_weight", float("-inf"), r"must be a finite number"),
    ("hidden", [64, True], r"must be a non-empty list of layer sizes in \[1, 4096\]"),
    ("tensorboard", "yes", r"must be true or false"),
    ("scenario", ["b", "a"], r"a list needs one entry per env \(num_envs = 8\), got 2"),
    ("scenario", ["b"] * 7 + ["q"], r"must be one of .*, or a list of them, one per env"),
    ("push_force_n", [0.0] * 7 + [-300.0], r"must be a finite number >= 0 \(N\), or a list of them"),
])
def test_config_values_are_checked_for_type_range_and_finiteness(field, value, why):
    with pytest.raises(ConfigError, match=rf"config field '{field}' = .*: {why}"):
        TrainConfig.from_dict({field: value})


@pytest.mark.slow  # many console processes, each paying the imports
def test_config_file_with_infinity_and_flags_name_the_field(tmp_path):
    cfg = tmp_path / "cfg.json"
    cfg.write_text('{"learning_rate": Infinity}')  # Python's json reads it
    with pytest.raises(ConfigError, match="'learning_rate' = inf: must be a finite number"):
        TrainConfig.load(cfg)
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "train", "--weight", "inf", "--run-dir",
                        str(tmp_path / "r")], capture_output=True, text=True)
    assert r.returncode == 2, r.stderr
    assert "--weight: config field 'symmetry_weight' = inf: must be a finite number" in r.stderr
    assert "Traceback" not in r.stderr and not (tmp_path / "r").exists()


def _train(*args):
    return subprocess.run([sys.executable, "-m", "cpgwalk", "train", *map(str, args)], capture_output=True, text=True)


@pytest.mark.slow
def test_resume_applies_total_steps_and_rejects_what_it_would_ignore(tmp_path):
    run = tmp_path / "run"
    (tmp_path / "cfg.json").write_text(json.dumps(dict(TINY, total_steps=2 * 2 * 64)))
    assert _train("--config", tmp_path / "cfg.json", "--run-dir", run, "--quiet").returncode == 0
    # Flags that would change the run are refused, not dropped.
    r = _train("--resume", run, "--lr", "0.1", "--num-envs", "4", "--quiet")
    assert r.returncode == 2
    assert ("--num-envs, --lr cannot change it (only --total-steps, --num-threads, --snapshot-every-steps, --tensorboard, --ray, "
            "--workers and --quiet apply)") in r.stderr, r.stderr
    r = _train("--resume", run, "--total-steps", 100, "--quiet")
    assert r.returncode == 2 and "has already taken 256 steps; give more" in r.stderr, r.stderr
    # --total-steps raises the budget: the run continues and its config.json says so.
    r = _train("--resume", run, "--total-steps", 4 * 2 * 64, "--quiet")
    assert r.returncode == 0, r.stderr
    assert "resuming" in r.stderr and json.loads(r.stdout)["steps"] == 4 * 2 * 64
    assert json.loads((run / "config.json").read_text())["total_steps"] == 4 * 2 * 64
    # Editing num_envs in the run's config is detected.
    cfg = json.loads((run / "config.json").read_text())
    (run / "config.json").write_text(json.dumps(dict(cfg, num_envs=4, total_steps=10 ** 6)))
    r = _train("--resume", run, "--quiet")
    assert r.returncode == 2
    assert "config.json differs from the run's checkpoint in num_envs (config.json 4, checkpoint 2)" in r.stderr
    (run / "checkpoint.pt").write_bytes(b"")
    r = _train("--resume", run, "--quiet")
    assert r.returncode == 2 and "checkpoint.pt: empty file, not a cpgwalk checkpoint" in r.stderr
    assert "Traceback" not in r.stderr


def _policy_state(run):
    return torch.load(run / "policy.pt", weights_only=False)["policy"]


KILL_UPDATES = 300  # long enough that no machine finishes the run between its first checkpoint and the signal


@pytest.fixture(scope="module")
def whole_run(tmp_path_factory):
    """An uninterrupted run of the killed-run tests' config: their reference."""
    tmp = tmp_path_factory.mktemp("whole")
    cfg = json.dumps(dict(TINY, algorithm="ppo+psl", symmetry_weight=0.05, checkpoint_every=10,
                          total_steps=KILL_UPDATES * 2 * 64))
    (tmp / "cfg.json").write_text(cfg)
    cmd = [sys.executable, "-m", "cpgwalk", "train", "--config", str(tmp / "cfg.json"), "--quiet"]
    subprocess.run(cmd + ["--run-dir", str(tmp / "whole")], check=True, capture_output=True)
    return cmd, tmp / "whole"


@pytest.mark.parametrize("sig", [signal.SIGKILL, signal.SIGINT, signal.SIGUSR1])
@pytest.mark.slow
def test_a_killed_run_resumes_to_the_same_result(tmp_path, whole_run, sig):
    """SIGKILL: nothing runs after it; SIGINT (Ctrl-C): a tidy message, exit 130; SIGUSR1:
    the run goes on to its next checkpoint and stops there, exit 0. Either way the resumed
    run ends bit for bit where an uninterrupted one ends."""
    cmd, whole = whole_run
    killed = tmp_path / "killed"
    # SIGINT back to its default in the child: a suite started from a background job (nohup,
    # `cmd &`) inherits SIGINT ignored, and Python then never raises KeyboardInterrupt.
    proc = subprocess.Popen(cmd + ["--run-dir", str(killed)], stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                            text=True, preexec_fn=lambda: signal.signal(signal.SIGINT, signal.SIG_DFL))
    deadline = time.time() + 120
    # Let it pass its first checkpoint and get into the next updates, then signal it.
    while time.time() < deadline and not (killed / "checkpoint.pt").exists():
        time.sleep(0.05)
    time.sleep(0.2)
    proc.send_signal(sig)
    out, err = proc.communicate()
    if sig == signal.SIGINT:
        assert proc.returncode == 130, err
        assert "cpgwalk train: interrupted at update" in err and "--resume" in err, err
        assert "Traceback" not in err and "KeyboardInterrupt" not in err, err
    if sig == signal.SIGUSR1:
        assert proc.returncode == 0, err
        summary = json.loads(out)
        # It stopped at a checkpoint: the progress log ends there, nothing to redo.
        assert not summary["finished"] and summary["updates"] % 10 == 0 and summary["updates"] >= 10, summary
        assert f"stopped at the checkpoint of update {summary['updates']}" in err, err
        rows = (killed / "progress.csv").read_text().splitlines()
        assert len(rows) == 1 + summary["updates"]
    assert (killed / "checkpoint.pt").exists()
    assert not (killed / "policy.pt").exists(), "the run finished before it was killed: make it longer"
    subprocess.run([sys.executable, "-m", "cpgwalk", "train", "--resume", str(killed), "--quiet"],
                   check=True, capture_output=True)
    a, b = _policy_state(whole), _policy_state(killed)
    for k in a:
        assert torch.equal(a[k], b[k]), k
    rows_a = (whole / "progress.csv").read_text().splitlines()
    rows_b = (killed / "progress.csv").read_text().splitlines()
    assert len(rows_a) == len(rows_b) == KILL_UPDATES + 1
    # Same learning figures (wall-clock columns differ).
    strip = lambda rows: [r.split(",")[:2] + r.split(",")[4:] for r in rows]  # noqa: E731
    assert strip(rows_a) == strip(rows_b)


@pytest.mark.slow
def test_a_run_resumed_on_more_threads_continues_bit_for_bit(tmp_path):
    """num_threads is resumable: a run that shared the machine on one thread can take both
    cores once it is alone. Each env is stepped by one thread and depends on no other."""
    cfg = dict(TINY, scenario="b", num_envs=4, total_steps=6 * 4 * 64)
    Trainer(TrainConfig.from_dict(cfg), tmp_path / "whole", quiet=True).run()
    Trainer(TrainConfig.from_dict(dict(cfg, total_steps=2 * 4 * 64)), tmp_path / "split", quiet=True).run()
    t = Trainer(None, tmp_path / "split", resume=True, quiet=True,
                changes={"total_steps": 6 * 4 * 64, "num_threads": 2})
    assert t.config.num_threads == 2 and json.loads((tmp_path / "split" / "config.json").read_text())["num_threads"] == 2
    t.run()
    a, b = _policy_state(tmp_path / "whole"), _policy_state(tmp_path / "split")
    for k in a:
        assert torch.equal(a[k], b[k]), k
    strip = lambda run: [r.split(",")[:2] + r.split(",")[4:]  # noqa: E731
                         for r in (run / "progress.csv").read_text().splitlines()]
    assert strip(tmp_path / "whole") == strip(tmp_path / "split")


@pytest.mark.slow
def test_a_run_switches_its_physics_at_a_checkpoint_and_records_where(tmp_path):
    """--switch-physics: the rest of a long run under a faster preset. Up to the checkpoint
    the run is the one it was; from it on it trains under the new physics, and its
    config.json and checkpoints say where. A run stopped after the switch and before its
    next checkpoint resumes with the switch still pending."""
    steps = lambda updates: updates * 2 * 64  # noqa: E731
    same, switched = tmp_path / "same", tmp_path / "switched"
    Trainer(TrainConfig.from_dict(dict(TINY, scenario="b", total_steps=steps(2))), same, quiet=True).run()
    shutil.copytree(same, switched)
    Trainer(None, same, resume=True, quiet=True, changes={"total_steps": steps(4)}).run()
    t = Trainer(None, switched, resume=True, quiet=True, changes={"total_steps": steps(4)},
                switch_physics_to="dt200_rows")
    record = [{"update": 2, "steps": steps(2), "from": "default", "to": "dt200_rows"}]
    assert t.config.physics_preset == "dt200_rows" and t.config.physics_switches == record
    del t  # stopped before its next checkpoint
    t = Trainer(None, switched, resume=True, quiet=True)
    assert t.config.physics_preset == "dt200_rows" and t.config.physics_switches == record
    t.run()
    saved = torch.load(switched / "checkpoint.pt", weights_only=False)["config"]
    assert saved["physics_preset"] == "dt200_rows" and saved["physics_switches"] == record
    rows = lambda run: [r.split(",")[:2] + r.split(",")[4:]  # noqa: E731
                        for r in (run / "progress.csv").read_text().splitlines()]
    a, b = rows(same), rows(switched)
    assert len(a) == len(b) == 5 and a[:3] == b[:3]  # header and the two updates before the switch
    assert a[3] != b[3] and a[4] != b[4]  # other physics, other rollouts
    # It resumes again from a checkpoint taken after the switch.
    Trainer(None, switched, resume=True, quiet=True, changes={"total_steps": steps(6)}).run()
    with pytest.raises(ConfigError, match="already trains under dt200_rows"):
        Trainer(None, switched, resume=True, quiet=True, switch_physics_to="dt200_rows")
    with pytest.raises(ConfigError, match="must be one of"):
        Trainer(None, switched, resume=True, quiet=True, switch_physics_to="fast")
    empty = tmp_path / "empty"
    empty.mkdir()
    (empty / "config.json").write_text(TrainConfig.from_dict(TINY).to_json())
    with pytest.raises(ConfigError, match="no checkpoint yet"):
        Trainer(None, empty, resume=True, quiet=True, switch_physics_to="dt200_rows")
    r = _train("--switch-physics", "dt200_rows", "--quiet")
    assert r.returncode == 2 and "--switch-physics applies to a resumed run" in r.stderr, r.stderr
    cfg = json.loads((switched / "config.json").read_text())
    cfg["physics_switches"] = [{"update": 2}]
    (switched / "config.json").write_text(json.dumps(cfg))
    with pytest.raises(ConfigError, match="physics_switches"):
        Trainer(None, switched, resume=True, quiet=True)


@pytest.mark.slow
def test_a_mixed_batch_trains_and_a_ray_share_gets_its_envs(tmp_path):
    """scenario and push_force_n may list one entry per env; the run is named after the
    scenarios, and envs(first, count) is the config of a worker's share."""
    cfg = TrainConfig.from_dict(dict(TINY, num_envs=4, scenario=["b", "b", "a", "a"],
                                     push_force_n=[0.0, 300.0, 0.0, 300.0]))
    assert cfg.scenario_label == "a+b"
    share = cfg.envs(2, 2)
    assert share.num_envs == 2 and share.scenario == ["a", "a"] and share.push_force_n == [0.0, 300.0]
    share.validate()
    row = Trainer(cfg, tmp_path / "mixed", quiet=True).run()
    assert row["steps"] == cfg.total_steps and np.isfinite(row["reward_per_episode"])


@pytest.mark.slow
def test_snapshots_every_n_steps_for_validation_curves(tmp_path):
    # 8 updates of 128 steps, checkpoints every 2 (256 steps): snapshots past 300 and 600 and 900.
    cfg = TrainConfig.from_dict(dict(TINY, total_steps=8 * 2 * 64, snapshot_every_steps=300))
    Trainer(cfg, tmp_path / "run", quiet=True).run()
    got = sorted(p.name for p in (tmp_path / "run" / "snapshots").iterdir())
    assert got == ["policy_1024.pt", "policy_512.pt", "policy_768.pt"]
    assert LoadedPolicy(tmp_path / "run" / "snapshots" / "policy_512.pt").config == cfg


@pytest.mark.slow
def test_snapshots_are_not_repeated_at_a_final_checkpoint_off_the_period(tmp_path):
    # 7 updates of 128 steps, checkpoints at updates 5 and 7: one snapshot, past 512 steps.
    cfg = TrainConfig.from_dict(dict(TINY, total_steps=7 * 2 * 64, checkpoint_every=5, snapshot_every_steps=512))
    Trainer(cfg, tmp_path / "run", quiet=True).run()
    assert sorted(p.name for p in (tmp_path / "run" / "snapshots").iterdir()) == ["policy_640.pt"]


@pytest.mark.slow
def test_a_run_from_before_physics_presets_resumes_under_its_own_physics(tmp_path):
    """config.json and checkpoint written before presets existed (no physics_preset): the
    run continues under iterations20, the settings it was trained in, and says so in its
    config.json."""
    run = tmp_path / "old"
    cfg = TrainConfig.from_dict(dict(TINY, total_steps=2 * 2 * 64))
    Trainer(cfg, run, quiet=True).run()
    old = json.loads((run / "config.json").read_text())
    del old["physics_preset"]
    (run / "config.json").write_text(json.dumps(old))
    state = torch.load(run / "checkpoint.pt", weights_only=False)
    del state["config"]["physics_preset"]
    del state["content_sha256"]  # a checkpoint from then carried no checksum either
    torch.save(state, run / "checkpoint.pt")
    t = Trainer(None, run, resume=True, quiet=True, changes={"total_steps": 4 * 2 * 64})
    assert t.config.physics_preset == "iterations20"
    assert json.loads((run / "config.json").read_text())["physics_preset"] == "iterations20"
    t.run()
