"""cpgwalk.analysis.compare (`cpgwalk compare`), the tests behind the studies' claims about
the long run's snapshots: Fisher's exact test against published examples, and the per-cell comparison
of results files (each episode counted once, one reference, one set of settings)."""
import json
from pathlib import Path

import pytest

from cpgwalk.analysis import compare as sc


# (8, 12, 0, 20): the tables as unlikely are x = 8 and x = 0, so p = 2 C(20, 8) / C(40, 8).
@pytest.mark.parametrize("table, p", [((3, 1, 1, 3), 0.4857), ((1, 9, 11, 3), 0.002759), ((8, 12, 0, 20), 0.003276),
                                      ((0, 20, 0, 20), 1.0)])
def test_fisher_exact_matches_published_values(table, p):
    assert sc.fisher_exact(*table) == pytest.approx(p, abs=5e-5)


def _file(path, episodes_by_policy, seed=123, engine=None):
    settings = {"noise": 0.1, "cap_s": 1000.0, "seed": seed, "num_envs": 4, "chunk_episodes": 8,
                "push_interval_s": 4.0, "push_duration_s": 0.025, "physics_preset": "dt200_rows", **(engine or {})}
    lines = [{"type": "header", "format": "cpgwalk-evaluation-1", "settings": settings}]
    for policy, durations in episodes_by_policy.items():
        eps = [{"index": i, "duration_s": d, "reward": 0.5 * d, "capped": d == 1000.0,
                "fall_reason": None if d == 1000.0 else "base tilted too far"} for i, d in enumerate(durations)]
        lines.append({"type": "chunk", "policy": policy, "policy_sha256": policy * 2, "scenario": "a", "force_n": 0,
                      "chunk": 0, "seed": 1, "episodes": eps})
    path.write_text("\n".join(json.dumps(x) for x in lines) + "\n")
    return str(path)


def test_each_cell_against_the_reference(tmp_path, capsys):
    a = _file(tmp_path / "a.jsonl", {"baseline": [1000.0] * 4, "old": [1000.0] * 4})
    b = _file(tmp_path / "b.jsonl", {"baseline": [1000.0] * 4, "new": [100.0, 200.0, 300.0, 1000.0]})
    assert sc.main(["--reference", "old", a, b]) == 0
    out = capsys.readouterr().out
    rows = {line.split(" | ")[1]: line for line in out.splitlines() if line.startswith("| (a)")}
    assert set(rows) == {"old", "baseline", "new"}  # the baseline in both files counted once
    assert "| 4 | 1000.0 +- 0.0 | 1000.0 |" in rows["baseline"]
    assert "(reference)" in rows["old"]
    assert "| 400.0 +- " in rows["new"] and "| 250.0 | 0.50 +- 0.00 | 3 |" in rows["new"]
    assert rows["new"].endswith(f"| {sc.fisher_exact(3, 1, 0, 4):.3f} |")


def test_a_name_given_to_other_bytes_is_another_policy(tmp_path, capsys):
    """A shipped name whose file was replaced: its rows in an older results file and in a
    newer one are two policies, not one cell of mixed episodes."""
    a = _file(tmp_path / "a.jsonl", {"ref": [1000.0] * 2, "robust": [100.0, 100.0]})
    b = tmp_path / "b.jsonl"
    lines = Path(a).read_text().splitlines()
    chunk = dict(json.loads(lines[2]), policy_sha256="f" * 64, episodes=[
        dict(json.loads(lines[2])["episodes"][0], index=i, duration_s=300.0) for i in range(2)])
    b.write_text("\n".join([lines[0], json.dumps(chunk)]) + "\n")
    assert sc.main(["--reference", "ref", a, str(b)]) == 0
    rows = {line.split(" | ")[1]: line for line in capsys.readouterr().out.splitlines() if line.startswith("| (a)")}
    old, new = "robust@" + ("robust" * 2)[:8], "robust@ffffffff"
    assert set(rows) == {"ref", old, new}
    assert "| 2 | 100.0 +- 0.0 |" in rows[old] and "| 2 | 300.0 +- 0.0 |" in rows[new]


def test_the_same_policy_with_the_step_adjustment_is_another_line(tmp_path, capsys):
    """The same bytes and episode seeds on an engine with the step adjustment: compared with
    themselves without it, not merged into (or dropped from) one cell."""
    off = _file(tmp_path / "off.jsonl", {"robust": [100.0, 200.0]})
    adjusted = {"step_adjustment_gain": 0.5, "step_adjustment_max_m": 0.08, "step_adjustment_deadband_m": 0.03}
    on = _file(tmp_path / "on.jsonl", {"robust": [400.0, 600.0]}, engine=adjusted)
    assert sc.main(["--reference", "robust", off, on]) == 0  # the whole label names the one without
    rows = {line.split(" | ")[1]: line for line in capsys.readouterr().out.splitlines() if line.startswith("| (a)")}
    assert set(rows) == {"robust", "robust+step adjustment 0.5/0.03"}
    assert "(reference)" in rows["robust"]
    assert "| 2 | 500.0 +- " in rows["robust+step adjustment 0.5/0.03"]


def test_refusals_name_the_problem(tmp_path, capsys):
    a = _file(tmp_path / "a.jsonl", {"p1": [10.0, 20.0], "p2": [30.0, 40.0]})
    assert sc.main(["--reference", "p", a]) == 2
    assert "matches 2 policies" in capsys.readouterr().err
    b = _file(tmp_path / "b.jsonl", {"p1": [10.0, 20.0]}, seed=7)
    assert sc.main(["--reference", "p1", a, b]) == 2
    err = capsys.readouterr().err
    assert "b.jsonl: other settings" in err and "'seed': (123, 7)" in err, err
    icub = json.loads(Path(a).read_text().splitlines()[0])
    icub["settings"]["robot"] = "icub"  # a file without a robot is COMAN's
    (tmp_path / "i.jsonl").write_text(json.dumps(icub) + "\n")
    assert sc.main(["--reference", "p1", a, str(tmp_path / "i.jsonl")]) == 2
    assert "'robot': ('coman', 'icub')" in capsys.readouterr().err
    (tmp_path / "c.jsonl").write_text('{"type": "chunk"}\n')
    assert sc.main(["--reference", "p1", str(tmp_path / "c.jsonl")]) == 2
    assert "not a results header" in capsys.readouterr().err


def test_sign_test_matches_the_binomial():
    assert sc.sign_test(7, 0) == pytest.approx(2 / 128)
    assert sc.sign_test(6, 1) == pytest.approx(2 * 8 / 128)
    assert sc.sign_test(3, 3) == 1.0


def test_summary_counts_cells_against_the_reference(tmp_path, capsys):
    a = _file(tmp_path / "a.jsonl", {"ref": [1000.0] * 2, "new": [1000.0, 400.0], "other": [1000.0] * 2})
    b = tmp_path / "b.jsonl"
    lines = Path(a).read_text().splitlines()
    chunk = json.loads(lines[1])
    extra = []
    for policy, durations in {"ref": [10.0, 30.0], "new": [40.0, 40.0]}.items():
        extra.append(dict(chunk, policy=policy, policy_sha256=policy * 2, scenario="b",
                          episodes=[dict(chunk["episodes"][0], index=i, duration_s=d, capped=False)
                                    for i, d in enumerate(durations)]))
    b.write_text("\n".join([lines[0]] + [json.dumps(x) for x in extra]) + "\n")
    assert sc.main(["--reference", "ref", a, str(b)]) == 0
    rows = {line.split(" | ")[0][2:]: line for line in capsys.readouterr().out.splitlines()
            if line.startswith("| new |") or line.startswith("| other |")}
    # new: (a) 700 against 1000 (shorter), (b) 40 against 20 (longer); gmean sqrt(0.7 * 2)
    assert rows["new"] == f"| new | 2 | 1 | 1 | 1.000 | {(0.7 * 2) ** 0.5:.2f} | 1 of 2 |"
    assert rows["other"] == "| other | 1 | 0 | 0 | - | 1.00 | 0 of 2 |"
