"""The long run's figure (cpgwalk.analysis.validation_curve, `cpgwalk curve`) with branches: each validated
snapshot is drawn with the run it belongs to (named by its folder), a branch's series
starts at its source's policy at the fork, and the baseline belongs to no run."""
import csv
import json
import subprocess
import sys
from pathlib import Path

from cpgwalk.analysis import validation_curve as curve

_COMMAND = [sys.executable, "-m", "cpgwalk", "curve"]


def _row(policy, scenario, duration, preset="dt200_rows"):
    return {"policy": policy, "scenario": scenario, "force_n": 0, "physics_preset": preset, "episodes": 20,
            "seed": 123, "cap_s": 1000.0, "mean_duration_s": duration, "ci95_duration_s": 1.0,
            "reward_per_s": 0.5, "capped": 0}


def _run(folder: Path, steps: list[int], fork=None):
    folder.mkdir(parents=True)
    with open(folder / "progress.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["update", "steps", "reward_per_episode", "episode_s"])
        for k, s in enumerate(steps):
            w.writerow([k + 1, s, 1.0 + k, 10.0])
    config = {"scenario": "b"}
    if fork:
        config["forked_from"] = [{"checkpoint": f"/tmp/x/{fork[0]}/checkpoint.pt", "steps": fork[1], "update": 1,
                                  "sha256": "0" * 64, "changed": {"lr_schedule": ["constant", "kl"]}}]
    (folder / "config.json").write_text(json.dumps(config))


ROWS = [_row("src/snapshots/policy_5000.pt", "b", 30.0), _row("src/snapshots/policy_10000.pt", "b", 34.0),
        _row("kl/snapshots/policy_10000.pt", "b", 52.0), _row("kl/snapshots/policy_10000.pt", "a", 1000.0),
        _row("baseline", "b", 13.0)]


def test_rows_go_to_their_runs_and_a_branch_starts_at_its_fork(tmp_path):
    _run(tmp_path / "src", [5000, 10000])
    _run(tmp_path / "kl", [5000, 10000], fork=("src", 5000))
    forks = {"kl": curve.fork_points(tmp_path / "kl", ["src", "kl"])}
    assert forks == {"kl": ("src", 5000)} and curve.fork_points(tmp_path / "src", ["src", "kl"]) is None
    found = {(run, scen): [(s, r["mean_duration_s"]) for s, r in pts]
             for run, scen, _, pts in curve.series(ROWS, ["src", "kl"], {}, forks)}
    assert found == {("src", "b"): [(5000, 30.0), (10000, 34.0)],
                     ("kl", "b"): [(5000, 30.0), (10000, 52.0)],  # the source's 5000 first
                     ("kl", "a"): [(10000, 1000.0)]}  # the source's (a) at the fork was not validated


def test_a_branch_of_a_branch_starts_at_its_own_fork(tmp_path):
    _run(tmp_path / "src", [5000, 10000])
    _run(tmp_path / "kl", [5000, 10000], fork=("src", 5000))
    _run(tmp_path / "g", [5000, 10000, 12000], fork=("src", 5000))
    config = json.loads((tmp_path / "g" / "config.json").read_text())
    config["forked_from"].append({**config["forked_from"][0], "checkpoint": "/tmp/y/kl/checkpoint.pt", "steps": 10000})
    (tmp_path / "g" / "config.json").write_text(json.dumps(config))
    assert curve.fork_points(tmp_path / "g", ["src", "kl", "g"]) == ("kl", 10000)


def test_the_figure_and_its_table_are_written(tmp_path):
    _run(tmp_path / "src", [5000, 10000])
    _run(tmp_path / "kl", [5000, 10000], fork=("src", 5000))
    val = tmp_path / "val.jsonl"
    val.write_text("".join(json.dumps({"type": "config", "row": r}) + "\n" for r in ROWS))
    out = tmp_path / "curve.png"
    r = subprocess.run(_COMMAND + ["--run", str(tmp_path / "src"), "--run", str(tmp_path / "kl"),
                        "--validation", str(val), "--out", str(out)], capture_output=True, text=True)
    assert r.returncode == 0, r.stderr
    assert out.stat().st_size > 10_000
    lines = r.stdout.splitlines()
    assert len(lines) == 5 and any(line.split()[:2] == ["kl", "(b)"] and "52.0 +- 1.0 s" in line for line in lines)


def test_two_runs_with_one_folder_name_are_refused(tmp_path):
    _run(tmp_path / "x" / "run", [5000])
    _run(tmp_path / "y" / "run", [5000])
    val = tmp_path / "val.jsonl"
    val.write_text("")
    r = subprocess.run(_COMMAND + ["--run", str(tmp_path / "x" / "run"), "--run",
                        str(tmp_path / "y" / "run"), "--validation", str(val), "--out", str(tmp_path / "c.png")],
                       capture_output=True, text=True)
    assert r.returncode != 0 and "share a folder name" in r.stderr
