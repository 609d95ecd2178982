"""The console command: demo summary (sentences, or JSON with --json) and bench figures as JSON."""
import json
import subprocess
import sys

import pytest


def run(*args):
    return subprocess.run([sys.executable, "-m", "cpgwalk", *args], capture_output=True, text=True)


def test_demo_prints_a_summary():
    r = run("demo", "--scenario", "c", "--seconds", "2", "--json")
    assert r.returncode == 0, r.stderr
    s = json.loads(r.stdout)
    assert s["scenario"] == "c" and abs(s["sim_seconds"] - 2.0) < 1e-6
    assert s["base_moved_m"] < 0.05 and not s["diverged"] and s["within_joint_limits"]


def test_demo_says_what_happened_without_json():
    r = run("demo", "--scenario", "c", "--seconds", "2")
    assert r.returncode == 0, r.stderr
    assert r.stdout.startswith("COMAN stood in scenario c (seed 0) for 2 simulated s")
    assert "it stayed within its joint limits" in r.stdout and "{" not in r.stdout


def test_demo_rejects_bad_scenario():
    r = run("demo", "--scenario", "q")
    assert r.returncode == 2 and "unknown scenario" in r.stderr


@pytest.mark.slow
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


def test_bench_rollout_paths_reports_both_paths_and_the_ceiling():
    """The command of issue 27's figures, on a tiny setting (its figures mean nothing here:
    they are taken on an idle machine with the defaults)."""
    r = run("bench", "--rollout-paths", "--json", "--seconds", "0.2", "--train-updates", "1",
            "--steps-per-env", "8", "--presets", "default")
    assert r.returncode == 0, r.stderr
    b = json.loads(r.stdout)
    ceiling = b["ceiling_env_steps_per_s_8_envs_2_threads"]
    assert b["preset"] == "default" and ceiling > 0
    for path in ("python", "cpp"):
        v = b[path]
        assert v["rollout"] == path and v["batch"] == 8 * 8 and v["updates"] == 1 and v["env_threads"] == 2
        assert v["samples_per_s"] > 0 and v["fraction_of_ceiling"] == v["samples_per_s"] / ceiling
    assert b["ratio_cpp_to_python"] == b["cpp"]["samples_per_s"] / b["python"]["samples_per_s"]
    _error(run("bench", "--rollout-paths", "--train-updates", "0"), "--train-updates 0: --rollout-paths times")
    _error(run("bench", "--rollout-paths", "--ray-workers", "3"), "--ray-workers 3: must be 0 or divide")


@pytest.mark.slow  # starts a one-machine Ray cluster
def test_bench_rollout_paths_on_ray_workers_adds_both_paths_there():
    r = run("bench", "--rollout-paths", "--json", "--seconds", "0.2", "--train-updates", "1",
            "--steps-per-env", "8", "--presets", "default", "--ray-workers", "2")
    assert r.returncode == 0, r.stderr
    b = json.loads(r.stdout)
    for key, path in (("python_ray", "python"), ("cpp_ray", "cpp")):
        v = b[key]
        assert v["rollout"] == path and v["ray_workers"] == 2 and v["env_threads"] == 1 and v["batch"] == 8 * 8
        assert v["samples_per_s"] > 0
    assert b["python"]["ray_workers"] == 0 and b["cpp"]["ray_workers"] == 0
    assert b["ratio_cpp_ray_to_python_ray"] == b["cpp_ray"]["samples_per_s"] / b["python_ray"]["samples_per_s"]


# ---- bad input to the console command: exit 2, a message naming it, no traceback -------

def _error(r, message):
    assert r.returncode == 2, (r.returncode, r.stderr)
    assert message in r.stderr, r.stderr
    assert "Traceback" not in r.stderr and "incompatible function arguments" not in r.stderr, r.stderr


@pytest.mark.slow  # many console processes, each paying the imports
def test_unwritable_outputs_fail_before_any_work(tmp_path):
    a_file = tmp_path / "a_file"
    a_file.write_text("x")
    results = tmp_path / "results.jsonl"
    quick = ["evaluate", "--policy", "baseline", "--scenarios", "a", "--forces", "0", "--episodes", "1",
             "--cap", "1", "--quiet", "--results", str(results)]
    _error(run(*quick, "--markdown", str(tmp_path)), f"--markdown {tmp_path}: is a directory; give a file name")
    _error(run(*quick, "--markdown", str(a_file / "t.md")), f"{a_file} is a file, not a directory")
    _error(run(*quick, "--record", str(a_file)), f"--record {a_file}: is a file, not a directory")
    assert not results.exists(), "the evaluation started before the output paths were checked"
    _error(run("play", "--policy", "baseline", "--seconds", "1", "--replay", str(tmp_path)),
           f"--replay {tmp_path}: is a directory")
    _error(run("export-policy", "shipped", "--out", str(tmp_path)), f"--out {tmp_path}: is a directory")
    _error(run("train", "--run-dir", str(a_file)), f"--run-dir {a_file}: is a file, not a directory")
    _error(run("figure", "trajectories", "--out", str(tmp_path)), f"--out {tmp_path}: is a directory")


@pytest.mark.slow  # many console processes, each paying the imports
def test_a_results_file_that_is_not_ours_is_left_alone(tmp_path):
    other = tmp_path / "notes.txt"
    other.write_text("my notes, one line, no newline")
    _error(run("evaluate", "--policy", "baseline", "--scenarios", "a", "--forces", "0", "--episodes", "1",
               "--cap", "1", "--quiet", "--results", str(other)),
           "not a cpgwalk evaluation results file (line 1 is not its JSON header)")
    assert other.read_text() == "my notes, one line, no newline"


def test_seeds_and_counts_out_of_range():
    _error(run("evaluate", "--seed", "-1"), "argument --seed: -1 is outside [0, 2**64 - 1]")
    _error(run("play", "--seed", "1.5"), "argument --seed: expected an integer in [0, 2**64 - 1], got '1.5'")
    _error(run("evaluate", "--num-envs", "5000"), "--num-envs must be in [1, 1024], got 5000")
    _error(run("evaluate", "--threads", "100000"), "--threads must be in [1, 64], got 100000")


@pytest.mark.slow  # many console processes, each paying the imports
def test_bad_policy_files(tmp_path):
    garbage = tmp_path / "garbage.pt"
    garbage.write_bytes(b"not a policy" * 50)
    _error(run("play", "--policy", str(garbage), "--seconds", "1"), "garbage.pt: not a readable cpgwalk policy file")
    _error(run("evaluate", "--policy", str(garbage)), "garbage.pt: not a readable cpgwalk policy file")
    (tmp_path / "empty.pt").write_bytes(b"")
    _error(run("export-policy", str(tmp_path / "empty.pt"), "--out", str(tmp_path / "p.txt")),
           "empty.pt: empty file, not a cpgwalk policy file")


def test_every_command_prints_its_help():
    # argparse %-formats help texts: a plain "10 %" in one of them broke `evaluate --help`.
    import argparse
    from cpgwalk.cli import build_parser
    parser = build_parser()
    parser.format_help()
    commands = [a for a in parser._actions if isinstance(a, argparse._SubParsersAction)]
    assert commands
    for name, sub in commands[0].choices.items():
        text = sub.format_help()
        assert "usage:" in text, name
    assert "10 % noise" in commands[0].choices["evaluate"].format_help()
