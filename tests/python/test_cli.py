"""The console command: demo summary and bench figures as JSON."""
import json
import subprocess
import sys


def run(*args):
    return subprocess.run([sys.executable, "-m", "cpgwalk", *args], capture_output=True, text=True)


def test_demo_prints_a_summary():
    r = run("demo", "--scenario", "c", "--seconds", "2")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["scenario"] == "c" and abs(s["sim_seconds"] - 2.0) < 1e-6
    assert s["base_moved_m"] < 0.05 and not s["diverged"] and s["within_joint_limits"]


def test_demo_rejects_bad_scenario():
    r = run("demo", "--scenario", "q")
    assert r.returncode == 2 and "unknown scenario" in r.stderr


def test_bench_json_has_the_figures():
    r = run("bench", "--json", "--seconds", "0.5", "--no-pybullet", "--train-updates", "0")
    assert r.returncode == 0, r.stderr
    b = json.loads(r.stdout)
    cmp_ = b["physics_presets"]
    assert cmp_["presets"] == ["iterations20", "default"]
    for k in ("physics_standing_steps_per_s_1_core", "learning_env_sim_s_per_wall_s_1_env",
              "learning_env_sim_s_per_wall_s_8_envs_2_threads"):
        assert cmp_[k]["iterations20"] > 0 and cmp_[k]["default"] > 0
        assert cmp_[k]["ratio"] == cmp_[k]["default"] / cmp_[k]["iterations20"]
    assert "training_samples_per_s_2_cores" not in cmp_
    for k in ("standing", "moving_targets"):
        assert b["physics"][k]["steps_per_s_1_thread"] > 0
        assert b["physics"][k]["scaling_efficiency_1_to_2"] > 0
    assert set(b["memory_mb_per_world"]) == {"a", "b", "c", "d"}
