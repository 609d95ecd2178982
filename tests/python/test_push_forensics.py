"""The push forensics: every push of a Table I cell's own episodes, its gait and its
outcome, agreeing with what `cpgwalk evaluate` derives from the same episodes' durations."""
import math

import pytest

from cpgwalk.evaluation.push_forensics import collect, lateral_side, markdown, sector, tabulate, wilson
from cpgwalk.evaluation.runner import evaluate, load_policies
from cpgwalk.evaluation.settings import EvalSettings


def test_directions_sides_and_intervals():
    assert [sector(a) for a in (0.0, math.pi / 2, math.pi, -math.pi / 2, -math.pi)] == \
        ["front", "left", "back", "right", "back"]
    assert sector(math.radians(44)) == "front" and sector(math.radians(46)) == "left"
    # Support on the right foot: a push to the robot's right goes over it.
    assert lateral_side(-math.pi / 2, 0) == "over the support foot"
    assert lateral_side(math.pi / 2, 0) == "away from the support foot"
    assert lateral_side(math.pi / 2, 1) == "over the support foot"
    assert lateral_side(0.1, 1) is None
    lo, hi = wilson(5, 10)
    assert lo == pytest.approx(0.2366, abs=1e-4) and hi == pytest.approx(0.7634, abs=1e-4)
    assert wilson(0, 10)[0] == 0.0 and wilson(0, 10)[1] == pytest.approx(0.2775, abs=1e-4)
    assert wilson(0, 0) is None


def test_the_pushes_of_a_cell_agree_with_its_episodes():
    # The baseline on flat ground at 350 N, short episodes: some pushes topple it.
    settings = EvalSettings(scenarios=["a"], forces=[350.0], episodes=6, cap_s=30.0, seed=11, num_envs=3,
                            noise=0.1, physics_preset="dt200_rows").validate()
    spec = load_policies(["baseline"])[0]
    events = collect(spec, settings, "a", 350.0)
    stats = evaluate([spec], settings, progress=False)["rows"][0]  # its push figures come from durations
    assert {e["episode"] for e in events} <= set(range(6))
    falls = sum(e["outcome"] == "fell" for e in events)
    assert falls == stats["push_falls"] >= 1
    # Every push an episode met is in the log: judged, or cut by the cap inside its window.
    assert len(events) == stats["pushes"]
    for e in events:
        assert e["walk_state"] != "Idle" and 0 <= e["phase"] < 1 and abs(e["direction_rad"]) <= math.pi
        assert (e["fall_reason"] is not None) == (e["outcome"] == "fell")
    table = tabulate(events)
    assert table["all"]["falls"] == falls
    assert table["all"]["pushes"] + table["cut"] == len(events)
    assert sum(r["pushes"] for r in table["by_direction"].values()) == table["all"]["pushes"]
    assert sum(r["falls"] for r in table["by_walk_state"].values()) == falls
    assert sum(table["fall_reasons"].values()) == falls
    text = markdown("baseline, (a), 350 N", table)
    assert "| all |" in text and "| walk state: SingleSupport |" in text


def test_the_command_refuses_bad_input_before_any_work(tmp_path, capsys):
    from cpgwalk.cli import main
    assert main(["push-forensics", "--policy", "baseline", "--push-force-n", "300"]) == 2
    assert "--out: give the JSON file" in capsys.readouterr().err
    assert main(["push-forensics", "--policy", "baseline", "--push-force-n", "0", "--out", str(tmp_path / "p.json")]) == 2
    assert "at least one force above 0 N" in capsys.readouterr().err
    assert main(["push-forensics", "--policy", "baseline", "--push-force-n", "300", "--cap-s", "-1",
                 "--out", str(tmp_path / "p.json")]) == 2
    assert "--cap-s" in capsys.readouterr().err
    assert not (tmp_path / "p.json").exists()


def test_the_command_writes_the_pushes_and_their_tables(tmp_path, capsys):
    import json
    from cpgwalk.cli import main
    out, md = tmp_path / "p.json", tmp_path / "p.md"
    assert main(["push-forensics", "--policy", "baseline", "--scenario", "a", "--push-force-n", "350",
                 "--episodes", "2", "--cap-s", "20", "--num-envs", "2", "--seed", "3", "--out", str(out),
                 "--markdown", str(md)]) == 0
    d = json.loads(out.read_text())
    (cell,) = d["cells"]
    assert cell["scenario"] == "a" and cell["force_n"] == 350.0 and cell["policy"] == "baseline"
    assert cell["table"]["all"]["pushes"] + cell["table"]["cut"] == len(cell["pushes"]) >= 1
    assert "| all |" in md.read_text()
