"""`cpgwalk study`: a study folder's runs found from their configs, each started or resumed
with the command its state needs, finished runs skipped, bad configs named. (Dry runs: the
training itself is `cpgwalk train`'s, tested in test_trainer.py.)"""
import json

from cpgwalk.cli import main

CONFIG = {"scenario": "b", "algorithm": "ppo", "seed": 1, "total_steps": 2048, "num_envs": 2, "num_threads": 1,
          "steps_per_env": 512}
HEADER = "update,steps,wall_s\n"


def _study(tmp_path):
    s = tmp_path / "study"
    s.mkdir()
    for name in ("fresh", "half", "done"):
        (s / f"{name}.json").write_text(json.dumps(CONFIG))
    for name, steps in (("half", 1024), ("done", 2048)):
        (s / name).mkdir()
        (s / name / "config.json").write_text(json.dumps(CONFIG))
        (s / name / "checkpoint.pt").write_bytes(b"")
        (s / name / "progress.csv").write_text(HEADER + f"1,{steps},1.0\n")
    (s / "report.json").write_text(json.dumps({"steps": 5}))  # not a run config: no "algorithm"
    return s


def test_status_says_where_each_run_stands(tmp_path, capsys):
    s = _study(tmp_path)
    assert main(["study", "status", str(s)]) == 0
    lines = {line.split()[0]: line for line in capsys.readouterr().out.splitlines()}
    assert set(lines) == {"fresh", "half", "done"}
    assert lines["done"].endswith("finished") and "1,024 of       2,048" in lines["half"]
    assert lines["half"].endswith("resumable") and lines["fresh"].endswith("not started")


def test_run_starts_resumes_and_skips(tmp_path, capsys):
    s = _study(tmp_path)
    assert main(["study", "run", str(s), "--dry-run"]) == 0
    out = capsys.readouterr().out
    assert "cpgwalk train --config fresh.json --run-dir fresh --quiet > fresh.log" in out
    assert "cpgwalk train --resume half --quiet > half.log" in out
    assert "done: finished at 2,048 steps, skipped" in out
    assert main(["study", "run", str(s), "--dry-run", "--only", "half"]) == 0
    assert "fresh" not in capsys.readouterr().out


def test_bad_studies_are_named(tmp_path, capsys):
    s = _study(tmp_path)
    assert main(["study", "run", str(s), "--dry-run", "--only", "nosuch"]) == 2
    assert "--only nosuch: not a run of" in capsys.readouterr().err
    (s / "broken.json").write_text(json.dumps(dict(CONFIG, num_envs=0)))
    assert main(["study", "status", str(s)]) == 2
    assert "num_envs" in capsys.readouterr().err
    assert main(["study", "status", str(tmp_path / "nowhere")]) == 2
    assert "no such study folder" in capsys.readouterr().err
    empty = tmp_path / "empty"
    empty.mkdir()
    assert main(["study", "status", str(empty)]) == 2
    assert "no run configs" in capsys.readouterr().err
