"""`cpgwalk bench --soak`, small: every scenario stepped with pushes, noise and random
residuals; no non-finite value reaches the observations, and the counts are printed."""
import json
import subprocess
import sys

import pytest

pytestmark = pytest.mark.slow  # every test here trains, soaks or measures (docs/testing.md)


def soak(*extra):
    return subprocess.run([sys.executable, "-m", "cpgwalk", "bench", "--soak", "--soak-steps", "2000",
                           "--soak-envs", "2", *extra], capture_output=True, text=True)


def test_soak_counts_and_no_nan_observations():
    r = soak("--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["env_steps"] >= 2000 and s["rounds"] == 4
    assert set(s["per_scenario"]) == {"a", "b", "c", "d"}
    assert all(v["env_steps"] >= 500 for v in s["per_scenario"].values())
    assert s["nonfinite_observation_rows"] == 0 and s["nonfinite_observation_values"] == 0
    assert s["nonfinite_rewards"] == 0 and s["errors"] == 0
    assert s["episodes"] == s["capped"] + sum(s["falls"].values())
    assert s["diverged"] == s["falls"].get("simulation diverged", 0)
    assert s["rss_mb_start"] > 0 and s["rss_mb_end"] > 0 and s["wall_s"] > 0
    assert s["settings"]["push_force_n"] == 300 and s["settings"]["observation_noise"] == 0.1


def test_soak_prints_its_counts():
    r = soak("--soak-seed", "1")
    assert r.returncode == 0, r.stderr
    for text in ("env steps", "episodes", "falls", "diverged", "non-finite observations: 0 rows",
                 "resident memory: start", "wall time"):
        assert text in r.stdout, text


def test_bench_json_has_the_learning_env_and_training_figures():
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "bench", "--json", "--seconds", "0.5", "--no-pybullet",
                        "--train-seconds", "1", "--no-sb3", "--envs", "2"], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    b = json.loads(r.stdout)
    le = b["learning_env"]
    for k in ("one_env", "2_envs_1_thread", "2_envs_2_threads"):
        assert le[k]["env_steps_per_s"] > 0 and le[k]["sim_s_per_wall_s"] > 0
    assert le["scaling_efficiency_1_to_2"] > 0
    for k in ("ours_ppo_1_core", "ours_ppo_2_cores", "ours_ppo_psl_1_core"):
        assert b["training"][k]["samples_per_s"] > 0 and b["training"][k]["updates"] >= 1
