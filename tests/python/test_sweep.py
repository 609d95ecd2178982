"""The sweep runs real (tiny) trainings one after another, in processes, or on Ray, and
draws the evolution figure."""
import json

import pytest

pytest.importorskip("torch")

from cpgwalk.rl.sweep import run_sweep  # noqa: E402


def progress(run_dir):
    import csv
    with open(f"{run_dir}/progress.csv", newline="") as fh:
        return list(csv.DictReader(fh))

TINY = dict(steps_per_env=[64], seeds=[0], total_steps=256, scenario="a", num_envs=2)


@pytest.mark.slow
def test_local_sweep_trains_each_run_and_plots(tmp_path):
    result = run_sweep(tmp_path, algorithms=["ppo", "ppo+psl"], **TINY)
    assert len(result["runs"]) == 2
    for run in result["runs"]:
        assert int(progress(run["run_dir"])[-1]["steps"]) == 256
    assert (tmp_path / "evolution.png").stat().st_size > 10_000
    specs = json.loads((tmp_path / "sweep.json").read_text())
    assert {s["config"]["algorithm"] for s in specs} == {"ppo", "ppo+psl"}


@pytest.mark.slow
def test_parallel_processes_give_the_same_curves(tmp_path):
    a = run_sweep(tmp_path / "seq", algorithms=["ppo+msl"], **dict(TINY, seeds=[0, 1]))
    b = run_sweep(tmp_path / "par", algorithms=["ppo+msl"], parallel=2, **dict(TINY, seeds=[0, 1]))
    for ra, rb in zip(a["runs"], b["runs"]):
        learned = lambda rows: [(r["steps"], r["policy_loss"], r["value_loss"], r["symmetry_loss"]) for r in rows]  # noqa: E731
        assert learned(progress(ra["run_dir"])) == learned(progress(rb["run_dir"]))


@pytest.mark.slow
def test_ray_sweep(tmp_path, ray_module):
    ray = ray_module
    try:
        result = run_sweep(tmp_path, algorithms=["ppo"], ray_address="local", **TINY)
    finally:
        ray.shutdown()
    assert result["runs"][0]["steps"] == 256


def test_bad_sweeps_are_rejected(tmp_path):
    with pytest.raises(ValueError, match="unknown algorithm"):
        run_sweep(tmp_path, algorithms=["sac"], **TINY)
    with pytest.raises(ValueError, match="parallel"):
        run_sweep(tmp_path, algorithms=["ppo"], parallel=0, **TINY)
