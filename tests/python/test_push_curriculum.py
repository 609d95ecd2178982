"""Training pushes: interval and magnitude variety reach the C++ envs, and the push
curriculum moves its level by its rule, trains under it and resumes exactly."""
import csv
import dataclasses

import numpy as np
import pytest

torch = pytest.importorskip("torch")

from cpgwalk.rl import push_curriculum  # noqa: E402
from cpgwalk.rl.config import ConfigError, TrainConfig  # noqa: E402
from cpgwalk.rl.push_curriculum import PushCurriculum  # noqa: E402
from cpgwalk.rl.trainer import Trainer, make_env  # noqa: E402

TINY = dict(scenario="a", total_steps=6 * 4 * 128, num_envs=4, num_threads=1, steps_per_env=128, epochs=1,
            minibatches=2, checkpoint_every=2, hidden=[16, 16], tensorboard=False, seed=5,
            push_force_n=[100.0, 100.0, 100.0, 0.0], push_curriculum_max_n=2500.0, push_curriculum_step_n=600.0,
            push_curriculum_target=0.2, push_interval_jitter_s=1.0, push_force_min_fraction=0.5,
            init_log_std=-5.0)  # near the baseline: it walks long enough to be pushed


def test_the_level_follows_the_falls_per_push_within_its_bounds():
    c = PushCurriculum(start_n=300, max_n=400, step_n=50, target=0.05, level_n=300)
    assert c.judge(100, 5) == 350        # at the target: up
    assert c.judge(100, 0) == 400
    assert c.judge(100, 0) == 400        # not above the top
    assert c.judge(100, 10) == 400       # between the target and 3 x: kept
    assert c.judge(100, 16) == 350       # above 3 x: down
    assert c.judge(10, 10) == 350        # too few pushes to say anything
    assert c.judge(100, 50) == 300
    assert c.judge(100, 50) == 300       # not below the start


def test_push_variety_reaches_the_envs():
    """The same seed with and without the variety: every 4 s exactly (two pushes in 8.2 s),
    or at other times and magnitudes (other observations)."""
    base = TrainConfig.from_dict(dict(TINY, push_curriculum_max_n=0.0, push_interval_jitter_s=0.0,
                                      push_force_min_fraction=1.0, push_force_n=80.0, num_envs=2))
    runs = []
    for cfg in (base, dataclasses.replace(base, push_interval_jitter_s=1.5, push_force_min_fraction=0.5)):
        env = make_env(cfg)
        env.reset(11)
        obs = [env.step(np.zeros((2, env.action_size), np.float32)).observations for _ in range(410)]
        runs.append((np.array(obs), env.push_counts()[0]))
    (plain, plain_pushes), (varied, _) = runs
    assert (plain_pushes == 2).all()
    assert not np.array_equal(plain, varied)


def _rows(path):
    with open(path, newline="") as fh:
        return list(csv.DictReader(fh))


@pytest.fixture()
def few_pushes_judge(monkeypatch):
    # A tiny run sees a handful of pushes per window; the rule's minimum is for real runs.
    monkeypatch.setattr(push_curriculum, "MIN_PUSHES", 1)


def test_the_curriculum_trains_under_its_level_and_resumes_exactly(tmp_path, few_pushes_judge):
    whole = tmp_path / "whole"
    Trainer(TrainConfig.from_dict(TINY), whole, quiet=True).run()
    rows = _rows(whole / push_curriculum.CURRICULUM_CSV)
    assert [int(r["update"]) for r in rows] == [2, 4, 6]
    assert float(rows[0]["push_force_n"]) == 100.0
    for r, nxt in zip(rows, rows[1:]):
        assert float(nxt["push_force_n"]) == float(r["next_push_force_n"])
    for r in rows:
        pushes, falls, level = int(r["pushes"]), int(r["push_falls"]), float(r["push_force_n"])
        assert pushes > 0  # the three pushed envs, about one push per 4 s each
        rate = falls / pushes
        want = min(2500.0, level + 600) if rate <= 0.2 else (max(100.0, level - 600) if rate > 0.6 else level)
        assert float(r["next_push_force_n"]) == want
    levels = [float(r["push_force_n"]) for r in rows] + [float(rows[-1]["next_push_force_n"])]
    assert max(levels) > 100.0  # it rose: the level is the curriculum's, not the config's

    # Stopped at the checkpoint of update 4 and resumed: the same run.
    part = tmp_path / "part"
    Trainer(TrainConfig.from_dict(dict(TINY, total_steps=4 * 4 * 128)), part, quiet=True).run()
    Trainer(None, part, resume=True, changes={"total_steps": TINY["total_steps"]}, quiet=True).run()
    assert _rows(part / push_curriculum.CURRICULUM_CSV) == rows
    a = torch.load(whole / "checkpoint.pt", weights_only=False)
    b = torch.load(part / "checkpoint.pt", weights_only=False)
    assert a["push_level_n"] == b["push_level_n"] == levels[-1]
    for k, v in a["agent"]["policy"].items():
        assert torch.equal(v, b["agent"]["policy"][k]), k


@pytest.mark.parametrize("change, field", [
    (dict(push_force_n=0.0), "push_curriculum_max_n"),            # nothing to start from
    (dict(push_curriculum_max_n=50.0), "push_curriculum_max_n"),  # below the start
    (dict(ray="local"), "push_curriculum_max_n"),
    (dict(push_interval_jitter_s=4.0), "push_interval_jitter_s"),
    (dict(push_force_min_fraction=1.5), "push_force_min_fraction"),
    (dict(push_curriculum_step_n=0.0), "push_curriculum_step_n"),
    (dict(push_curriculum_target=0.0), "push_curriculum_target"),
])
def test_bad_push_settings_are_refused_naming_the_field(change, field):
    with pytest.raises(ConfigError) as e:
        TrainConfig.from_dict(dict(TINY, **change))
    assert e.value.field == field and field in str(e.value)


def test_truncating_the_log_after_a_resume_keeps_the_rows_bytes(tmp_path):
    """The rows after the checkpoint go; the kept ones stay byte for byte (line endings
    too), equal to a log that never had the dropped rows."""
    from cpgwalk.rl.trainer import append_csv_row
    fields = push_curriculum.CURRICULUM_FIELDS
    rows = [{f: (u if f == "update" else 0.5) for f in fields} for u in (10, 20, 30)]
    whole, short = tmp_path / "whole", tmp_path / "short"
    whole.mkdir()
    short.mkdir()
    for r in rows:
        append_csv_row(whole / push_curriculum.CURRICULUM_CSV, fields, r)
    for r in rows[:2]:
        append_csv_row(short / push_curriculum.CURRICULUM_CSV, fields, r)
    push_curriculum.truncate_log(whole, 20)
    assert (whole / push_curriculum.CURRICULUM_CSV).read_bytes() == (short / push_curriculum.CURRICULUM_CSV).read_bytes()
