"""The statistics of the studies' reports (cpgwalk.analysis.stats, scipy.stats behind them,
and cpgwalk.analysis.study_report, `cpgwalk report`): Student t intervals,
Welch's test, the value of a run at a step count and the steps to a threshold. They
decide the study's conclusion, so they are checked against published t-table values and
small hand-made logs."""
import math

import numpy as np
import pytest

from cpgwalk.analysis import stats
from cpgwalk.analysis import study_report as report


@pytest.mark.parametrize("df, q", [(1, 12.706), (2, 4.303), (4, 2.776), (10, 2.228), (30, 2.042)])
def test_t_quantiles_match_the_t_table(df, q):
    assert stats.t_quantile_975(df) == pytest.approx(q, abs=1e-3)


def test_two_sided_tail_of_student_t():
    assert stats.t_sf_two_sided(0.0, 5) == pytest.approx(1.0)
    assert stats.t_sf_two_sided(2.228, 10) == pytest.approx(0.05, abs=1e-4)
    # df -> infinity: the normal distribution's 1.96.
    assert stats.t_sf_two_sided(1.96, 1e6) == pytest.approx(0.05, abs=1e-4)


def test_mean_ci_over_three_seeds():
    m, h = stats.mean_ci([1.0, 2.0, 3.0])
    assert m == 2.0 and h == pytest.approx(4.303 * 1.0 / math.sqrt(3), rel=1e-3)
    m, h = stats.mean_ci([5.0])
    assert m == 5.0 and math.isnan(h)  # one seed: no interval


def test_welch_separates_distinct_means_and_not_equal_ones():
    t, p = stats.welch([1.0, 1.1, 0.9], [3.0, 3.2, 2.8])
    # Hand computed: t = -2 / sqrt(0.01/3 + 0.04/3) = -15.49, df = 2.94.
    assert t == pytest.approx(-15.49, abs=0.01) and p < 0.001
    t, p = stats.welch([1.0, 2.0, 3.0], [1.5, 2.0, 2.5])
    assert t == pytest.approx(0.0) and p == pytest.approx(1.0)


def test_holm_multiplies_by_the_remaining_tests_and_stays_monotone():
    # m = 4; sorted p 0.01, 0.02, 0.03, 0.5 -> x4, x3, x2, x1 = 0.04, 0.06, 0.06, 0.5.
    adjusted = stats.holm([0.03, 0.5, 0.01, 0.02])
    assert adjusted == pytest.approx([0.06, 0.5, 0.04, 0.06])
    # Monotone step: a larger raw p never gets a smaller adjusted p than a smaller raw p.
    assert stats.holm([0.010, 0.011]) == pytest.approx([0.02, 0.02])
    assert stats.holm([]) == []


def _log(rewards, batch=1000):
    steps = np.arange(1, len(rewards) + 1, dtype=float) * batch
    return {"steps": steps, "reward_per_episode": np.asarray(rewards, float)}


def test_value_at_averages_the_last_rows_and_refuses_a_run_that_did_not_get_there():
    p = _log([0, 0, 1, 2, 3, 4])  # steps 1000 .. 6000
    assert report.value_at(p, 6000, smooth=2) == pytest.approx(3.5)
    assert report.value_at(p, 4000, smooth=3) == pytest.approx(1.0)
    assert math.isnan(report.value_at(p, 10_000, smooth=2))  # the run stopped at 6000


def test_steps_to_reach_uses_the_smoothed_curve():
    # One lucky row at 3000 does not count; the 2-row average reaches 4 at 6000.
    p = _log([0, 0, 5, 0, 4, 4, 4])
    assert report.steps_to_reach(p, 4.0, smooth=2) == 6000
    assert math.isnan(report.steps_to_reach(p, 9.0, smooth=2))


def _measure(algorithm, asym, norm, dur_lr, len_lr, falls=0):
    gait = {"falls": falls, "step_duration_s": {"left_minus_right": dur_lr}, "step_length_m": {"left_minus_right": len_lr}}
    return {"policy": f"{algorithm}.pt", "algorithm": algorithm, "gait_flat": gait,
            "action_asymmetry_own_states": {"mean": asym, "action_norm": norm},
            "action_asymmetry_baseline_states": {"mean": asym / 2}}


def test_symmetry_table_groups_policies_by_method_and_keeps_the_baseline_gait():
    baseline = {"policy": "baseline", "gait_flat": {"falls": 0, "step_duration_s": {"left_minus_right": -2e-4},
                                                    "step_length_m": {"left_minus_right": 1e-5}}}
    rows = [baseline, _measure("ppo", 1.0, 0.7, -0.002, 0.003), _measure("ppo", 1.2, 0.7, 0.004, -0.001),
            _measure("ppo+psl", 0.3, 0.5, 0.001, 0.002, falls=1)]
    lines, summary = report.symmetry_table({"seed": 123, "rows": rows})
    assert summary["ppo"]["action asymmetry, own states"]["mean"] == pytest.approx(1.1)
    # |L - R| per policy, then the mean: 2 and 4 ms -> 3 ms (signs do not cancel).
    assert summary["ppo"]["step duration abs(L - R) (ms)"]["mean"] == pytest.approx(3.0)
    assert summary["ppo+psl"]["falls in the flat walk"]["values"] == [1.0]
    assert summary["baseline"]["step duration abs(L - R) (ms)"]["mean"] == pytest.approx(0.2)
    assert "action asymmetry, own states" not in summary["baseline"]
    assert any(line.startswith("| baseline (engine alone) | 1 | - |") for line in lines)


def test_evaluation_table_matches_policies_to_their_run_folders(tmp_path):
    import json
    def row(policy, duration, reward):
        return {"type": "config", "row": {"policy": policy, "scenario": "b", "force_n": 0.0, "mean_duration_s": duration,
                                          "ci95_duration_s": 1.0, "mean_reward": reward}}
    lines = [{"type": "header", "settings": {"episodes": 20, "cap_s": 1000.0, "noise": 0.1, "seed": 123,
                                             "physics_preset": "default"}},
             row("baseline", 11.0, 1.0), row("r/ppo1/policy.pt", 10.0, 2.0), row("r/ppo2/policy.pt", 12.0, 4.0),
             row("long/b/snapshots/policy_5.pt", 20.0, 8.0), row("r/psl2/policy.pt", 30.0, 10.0)]
    f = tmp_path / "eval.jsonl"
    f.write_text("\n".join(map(json.dumps, lines)) + "\n")
    runs = {"ppo": ["r/ppo1", "r/ppo2"], "ppo+psl": ["long/b", "r/psl2"]}
    text, summary = report.evaluation_table(f, runs)
    assert summary["(b) 0 N"]["ppo"]["duration_s"] == [10.0, 12.0]
    assert summary["(b) 0 N"]["ppo+psl"]["reward"] == [8.0, 10.0]  # the snapshot under long/b counts as PSL
    assert "ppo vs ppo+psl" in summary["(b) 0 N"]
    assert any("| (b) 0 N | PPO | 2 | 11.0 +- " in line for line in text)
    # A policy outside every run folder is named, not silently dropped ("r/ppo1x" is not "r/ppo1").
    f.write_text("\n".join(map(json.dumps, lines + [row("r/ppo1x/policy.pt", 1.0, 1.0)])) + "\n")
    with pytest.raises(SystemExit, match="r/ppo1x/policy.pt"):
        report.evaluation_table(f, runs)
