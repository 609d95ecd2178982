"""`cpgwalk train --fork-from`: a new run from another run's checkpoint. A fork that changes
nothing continues the source exactly; a fork that changes settings records them, carries
the source's history (progress rows, physics switches) and trains under its own config;
what cannot fork is refused before any file is written."""
import json
import subprocess
import sys

import pytest

torch = pytest.importorskip("torch")

from cpgwalk.rl.config import TrainConfig  # noqa: E402
from cpgwalk.rl.trainer import Trainer  # noqa: E402

pytestmark = pytest.mark.slow  # every test here trains, soaks or needs a trained run (docs/testing.md)

TINY = dict(scenario="b", total_steps=4 * 2 * 64, num_envs=2, num_threads=1, steps_per_env=64, epochs=2,
            minibatches=2, checkpoint_every=2, hidden=[16, 16], tensorboard=False, seed=3)
STEPS = 2 * 64  # per update


def _train(*args):
    return subprocess.run([sys.executable, "-m", "cpgwalk", "train", "--quiet", *map(str, args)],
                          capture_output=True, text=True)


def _rows(run):
    # Without wall_s and samples_per_s, which are timings.
    return [r.split(",")[:2] + r.split(",")[4:] for r in (run / "progress.csv").read_text().splitlines()]


def _policy(run):
    return torch.load(run / "checkpoint.pt", weights_only=False)["agent"]["policy"]


@pytest.fixture(scope="module")
def source(tmp_path_factory):
    """A run stopped at its checkpoint of update 2, and the same run carried on to update 4."""
    base = tmp_path_factory.mktemp("fork")
    Trainer(TrainConfig.from_dict(dict(TINY, total_steps=2 * STEPS)), base / "source", quiet=True).run()
    whole = base / "whole"
    Trainer(TrainConfig.from_dict(TINY), whole, quiet=True).run()
    return base / "source", whole


def test_a_fork_that_changes_nothing_continues_the_source_exactly(source, tmp_path):
    src, whole = source
    r = _train("--fork-from", src, "--run-dir", tmp_path / "f", "--total-steps", 4 * STEPS)
    assert r.returncode == 0, r.stderr
    assert "changed: nothing" in r.stderr
    a, b = _policy(whole), _policy(tmp_path / "f")
    for k in a:
        assert torch.equal(a[k], b[k]), k
    assert _rows(tmp_path / "f") == _rows(whole)  # the source's rows up to the fork, then the same updates
    record = json.loads((tmp_path / "f" / "config.json").read_text())["forked_from"]
    assert len(record) == 1 and record[0]["update"] == 2 and record[0]["steps"] == 2 * STEPS
    assert record[0]["changed"] == {} and len(record[0]["sha256"]) == 64


def test_a_fork_with_other_settings_records_them_and_trains_under_them(source, tmp_path):
    src, whole = source
    f = tmp_path / "mixed"
    r = _train("--fork-from", src / "checkpoint.pt", "--run-dir", f, "--total-steps", 4 * STEPS,
               "--scenario", "b", "a", "--lr-schedule", "kl", "--learning-rate", "1e-4")
    assert r.returncode == 0, r.stderr
    cfg = json.loads((f / "config.json").read_text())
    assert cfg["scenario"] == ["b", "a"] and cfg["lr_schedule"] == "kl"
    changed = cfg["forked_from"][0]["changed"]
    assert changed == {"learning_rate": [3e-4, 1e-4], "lr_schedule": ["constant", "kl"], "scenario": ["b", ["b", "a"]]}
    rows = _rows(f)
    assert rows[:3] == _rows(whole)[:3] and len(rows) == 5  # header, the source's 2 updates, the fork's 2
    assert rows[3:] != _rows(whole)[3:]
    # The fork resumes as a run of its own (its checkpoint holds its config).
    r = _train("--resume", f, "--total-steps", 6 * STEPS)
    assert r.returncode == 0, r.stderr
    assert len(_rows(f)) == 7


def test_a_fork_with_a_larger_batch_trains_to_its_step_budget(source, tmp_path):
    """The budget is in steps: a fork from update 2 (2 x 128 steps) to a batch of 4 x 128
    samples takes ceil((6 x 128 - 2 x 128) / 512) = 1 update, not total / batch - 2 < 0
    (a fork from a run's later checkpoint to a larger batch would otherwise stop at once)."""
    src, _ = source
    f = tmp_path / "big"
    r = _train("--fork-from", src / "checkpoint.pt", "--run-dir", f, "--total-steps", 6 * STEPS,
               "--steps-per-env", 4 * 64)
    assert r.returncode == 0, r.stderr
    rows = [line.split(",") for line in (f / "progress.csv").read_text().splitlines()[1:]]
    assert [(int(u), int(s)) for u, s, *_ in rows] == [(1, STEPS), (2, 2 * STEPS), (3, 6 * STEPS)]
    state = torch.load(f / "checkpoint.pt", weights_only=False)
    assert state["updates_done"] == 3 and state["steps_done"] == 6 * STEPS
    # Snapshots follow the steps too (update x batch would put this checkpoint at 3 x 512).
    r = _train("--fork-from", src / "checkpoint.pt", "--run-dir", tmp_path / "snap", "--total-steps", 6 * STEPS,
               "--steps-per-env", 4 * 64, "--snapshot-every-steps", 5 * STEPS)
    assert r.returncode == 0, r.stderr
    assert sorted(p.name for p in (tmp_path / "snap" / "snapshots").iterdir()) == [f"policy_{6 * STEPS}.pt"]


def test_what_cannot_fork_is_refused_before_any_file_is_written(source, tmp_path):
    src, _ = source
    cases = [
        (["--fork-from", tmp_path / "none", "--run-dir", tmp_path / "x"], "no checkpoint there"),
        (["--fork-from", src, "--run-dir", tmp_path / "x", "--total-steps", 2 * STEPS], "already taken 256 steps"),
        (["--fork-from", src, "--run-dir", tmp_path / "x", "--total-steps", 8 * STEPS, "--hidden", "8", "8"],
         "hidden cannot change in a fork"),
        (["--fork-from", src, "--total-steps", 8 * STEPS], "needs --run-dir"),
        (["--fork-from", src, "--run-dir", tmp_path / "x", "--resume", src], "--resume cannot be given"),
        (["--fork-from", src, "--run-dir", src, "--total-steps", 8 * STEPS], "already holds a run"),
        (["--fork-from", src, "--run-dir", tmp_path / "x", "--total-steps", 8 * STEPS, "--epochs", "0"], "--epochs"),
    ]
    for args, why in cases:
        r = _train(*args)
        assert r.returncode == 2 and why in r.stderr, (args, r.stderr)
        assert not (tmp_path / "x").exists(), args
