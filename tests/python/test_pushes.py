"""Pushes per episode and falls per push (evaluation/pushes.py): the figures derived from
durations are the simulator's own counts, and Table I's push table shows them."""
import numpy as np

from cpgwalk.envs import BatchedEnv
from cpgwalk.evaluation import pushes
from cpgwalk.evaluation.table import pushes_table


def test_durations_give_the_pushes_met_and_the_falls_they_caused():
    assert [pushes.pushes_met(t, 4.0) for t in (0.5, 3.98, 4.0, 4.005, 7.99, 8.0, 8.02, 1000.0)] == \
        [0, 0, 0, 1, 1, 1, 2, 249]
    w = pushes.PUSH_FALL_WINDOW_S
    assert w == 2.0
    assert pushes.fell_to_push({"duration_s": 4.0 + w, "capped": False}, 4.0)
    assert not pushes.fell_to_push({"duration_s": 4.0 + w + 0.02, "capped": False}, 4.0)
    assert not pushes.fell_to_push({"duration_s": 5.0, "capped": True}, 4.0)
    assert not pushes.fell_to_push({"duration_s": 3.0, "capped": False}, 4.0)  # before any push
    st = pushes.push_stats([{"duration_s": 9.0, "capped": False}, {"duration_s": 13.0, "capped": False},
                            {"duration_s": 20.0, "capped": True}], 4.0)
    # 2 + 3 + 4 pushes; the first fell 1 s after its second push, the second 1 s after its third.
    assert st == {"pushes": 9, "push_falls": 2, "pushes_survived_per_episode": (1 + 2 + 4) / 3,
                  "falls_per_push": 2 / 9}


def test_the_figures_from_durations_are_the_simulators_counts():
    """The baseline under 350 N pushes every 4 s: for each env's first episode, the pushes
    the C++ env started and the falls it counted within the window equal those derived
    from the episode's duration alone."""
    n = 6
    env = BatchedEnv("a", n, 1, 0, push_force_n=350.0, max_episode_s=40.0)
    env.reset(21)
    first: dict[int, tuple] = {}
    zero = np.zeros((n, env.action_size), np.float32)
    for _ in range(2100):
        r = env.step(zero)
        counts, falls = env.push_counts()
        for i in np.flatnonzero(r.terminated | r.truncated):
            if i not in first:
                first[i] = (float(r.episode_seconds[i]), bool(r.truncated[i] and not r.terminated[i]),
                            int(counts[i]), int(falls[i]))
        if len(first) == n:
            break
    assert len(first) == n
    fell = 0
    for duration, capped, count, push_falls in first.values():
        ep = {"duration_s": duration, "capped": capped}
        assert pushes.pushes_met(duration, 4.0) == count
        assert int(pushes.fell_to_push(ep, 4.0)) == push_falls
        fell += push_falls
    assert fell >= 1  # 350 N topples the engine alone at some push (Table I: every 300 N episode falls)


def test_the_push_table_shows_pushed_rows_only():
    row = dict(policy="baseline", scenario="a", force_n=300, episodes=3, pushes=9, push_falls=2,
               pushes_survived_per_episode=7 / 3, falls_per_push=2 / 9)
    result = {"settings": {"push_interval_s": 4.0},
              "rows": [dict(row, force_n=0, falls_per_push=None), row]}
    text = pushes_table(result)
    assert "| Baseline | 300 N | 2.3 | 22.2 % (16.0 %) |" in text  # the paper's baseline: 25 s at 300 N on (a)
    assert "| 0 N |" not in text
    assert pushes_table({"settings": {"push_interval_s": 4.0}, "rows": [dict(row, force_n=0)]}) == ""
