"""`cpgwalk evaluate` (Table I): rows and their keys, capped counts against durations, the
Markdown table with the paper's figures beside ours, resume from a results file without
re-running finished episodes, and bad inputs."""
import importlib.util
import json
import math
import subprocess
import sys

import pytest

from cpgwalk import cli, envs
from cpgwalk.evaluation import runner as ev

CAP = 5.0
TINY = ["evaluate", "--policy", "baseline", "--scenarios", "a", "--episodes", "3", "--cap", str(CAP),
        "--num-envs", "2", "--quiet", "--json"]
ROW_KEYS = {"policy", "scenario", "force_n", "noise", "episodes", "mean_duration_s", "ci95_duration_s",
            "reward_per_s", "ci95_reward_per_s", "capped", "fall_reasons"}


def run(capsys, *args):
    rc = cli.main(list(args))
    out, err = capsys.readouterr()
    return rc, out, err


def counting_env(monkeypatch, interrupt_at_reset=None):
    """Count BatchedEnv constructions and seeded resets inside evaluate; optionally raise
    KeyboardInterrupt at the n-th reset (an interruption at the start of a chunk)."""
    stats = {"constructed": 0, "resets": 0}

    class Counting(envs.BatchedEnv):
        def __init__(self, *a, **k):
            stats["constructed"] += 1
            super().__init__(*a, **k)

        def reset(self, seed=None):
            stats["resets"] += 1
            if interrupt_at_reset is not None and stats["resets"] == interrupt_at_reset:
                raise KeyboardInterrupt
            return super().reset(seed)

    monkeypatch.setattr(ev, "BatchedEnv", Counting)
    return stats


@pytest.mark.slow
def test_tiny_evaluation_rows_capped_and_markdown(tmp_path, capsys):
    md, res = tmp_path / "table.md", tmp_path / "results.jsonl"
    rc, out, err = run(capsys, *TINY, "--forces", "0", "300", "--markdown", str(md), "--results", str(res))
    assert rc == 0, err
    result = json.loads(out)
    rows = result["rows"]
    assert [(r["scenario"], r["force_n"]) for r in rows] == [("a", 0), ("a", 300)]
    records = [json.loads(line) for line in res.read_text().splitlines()]
    assert records[0]["type"] == "header"
    for row in rows:
        assert ROW_KEYS <= set(row), ROW_KEYS - set(row)
        assert row["policy"] == "baseline" and row["noise"] == 0.1 and row["episodes"] == 3
        # The episodes of this configuration, from the results file.
        eps = [e for rec in records if rec["type"] == "chunk" and rec["force_n"] == row["force_n"]
               for e in rec["episodes"]]
        assert sorted(e["index"] for e in eps) == [0, 1, 2]
        for e in eps:
            assert 0 < e["duration_s"] <= CAP + 1e-6
            assert e["capped"] == (abs(e["duration_s"] - CAP) < 1e-4)
            assert (e["fall_reason"] is None) == e["capped"]
        assert row["capped"] == sum(e["capped"] for e in eps)
        assert row["capped"] + sum(row["fall_reasons"].values()) == row["episodes"]
        assert set(row["fall_reasons"]) <= set(envs.FALL_REASONS)
        assert row["mean_duration_s"] == pytest.approx(sum(e["duration_s"] for e in eps) / 3)
        assert row["mean_duration_s"] >= row["capped"] * CAP / 3 - 1e-6
        rps = [e["reward"] / e["duration_s"] for e in eps]
        assert row["reward_per_s"] == pytest.approx(sum(rps) / 3)
        mean = sum(rps) / 3
        s = math.sqrt(sum((x - mean) ** 2 for x in rps) / 2)
        assert row["ci95_reward_per_s"] == pytest.approx(1.96 * s / math.sqrt(3))
    assert [r["row"] for r in records if r["type"] == "config"] == rows
    table = md.read_text()
    assert "| Baseline | 0 N |" in table and "| | 300 N |" in table.replace("|  |", "| |")
    assert "| (a) falls |" in table
    for paper in ("(158)", "(0.46)", "(25)", "(0.42)", "(-0.11)", "(-0.51)"):
        assert paper in table, paper
    for row in rows:
        assert f"{row['mean_duration_s']:.1f} ± " in table
        assert f"{row['reward_per_s']:.2f} ± " in table
    assert "1.96" in table  # the CI is stated


@pytest.mark.slow
def test_interrupted_evaluation_resumes_without_rerunning(tmp_path, capsys, monkeypatch):
    common = [*TINY, "--chunk-episodes", "2"]  # chunks: episodes [0, 1] and [2]
    rc, out, err = run(capsys, *common, "--forces", "0", "300", "--threads", "1")
    assert rc == 0, err
    reference = json.loads(out)["rows"]

    res = tmp_path / "partial.jsonl"
    # A first call with fewer configurations.
    rc, out, err = run(capsys, *common, "--forces", "0", "--results", str(res))
    assert rc == 0, err
    assert json.loads(out)["rows"] == reference[:1]
    # The full call, interrupted at the start of the second chunk of 300 N (the 0 N
    # configuration is read back, so that is the second seeded reset).
    stats = counting_env(monkeypatch, interrupt_at_reset=2)
    rc, out, err = run(capsys, *common, "--forces", "0", "300", "--results", str(res))
    assert rc == 130 and "resume" in err
    assert stats == {"constructed": 1, "resets": 2}
    # Rerun: only the one unfinished chunk (one episode) is run, in one env, on 2 threads.
    stats = counting_env(monkeypatch)
    rc, out, err = run(capsys, *common, "--forces", "0", "300", "--results", str(res), "--threads", "2")
    assert rc == 0, err
    result = json.loads(out)
    assert stats == {"constructed": 1, "resets": 1}
    assert result["episodes_reused"] == 5 and result["episodes_run"] == 1
    assert result["rows"] == reference
    # Everything is in the file now: nothing is run at all, and nothing is added to it.
    stats = counting_env(monkeypatch)
    before = res.read_bytes()
    rc, out, err = run(capsys, *common, "--forces", "0", "300", "--results", str(res))
    assert rc == 0 and stats["constructed"] == 0
    assert json.loads(out)["rows"] == reference
    assert res.read_bytes() == before

    # Other result-affecting settings: refused, with the difference named.
    rc, out, err = run(capsys, *common, "--forces", "0", "--results", str(res), "--cap", "6")
    assert rc == 2 and "other settings" in err and "cap_s" in err
    # An interrupted last write is dropped and redone.
    with open(res, "a") as fh:
        fh.write('{"type": "chunk", "poli')
    rc, out, err = run(capsys, *common, "--forces", "0", "300", "--results", str(res))
    assert rc == 0, err
    assert json.loads(out)["rows"] == reference


@pytest.mark.parametrize("args, message", [
    (["--policy", "baseline", "--scenarios", "q"], "unknown scenario 'q'"),
    (["--policy", "baseline", "--episodes", "-3"], "--episodes must be an integer in [1, 100000]"),
    (["--policy", "baseline", "--forces", "-300"], "--forces"),
    (["--policy", "baseline", "--cap", "0"], "--cap"),
    (["--policy", "/nonexistent/policy.pt", "--scenarios", "a"], "no policy file"),
])
def test_bad_inputs_exit_2_with_a_message(capsys, args, message):
    rc, out, err = run(capsys, "evaluate", *args)
    assert rc == 2 and message in err and out == ""


def test_bad_input_exit_code_from_the_console():
    r = subprocess.run([sys.executable, "-m", "cpgwalk", "evaluate", "--policy", "baseline", "--episodes", "-1"],
                       capture_output=True, text=True)
    assert r.returncode == 2 and "--episodes" in r.stderr


def test_not_a_results_file(tmp_path, capsys):
    bad = tmp_path / "other.jsonl"
    bad.write_text('{"hello": 1}\n')
    rc, out, err = run(capsys, *TINY, "--forces", "0", "--results", str(bad))
    assert rc == 2 and "not a cpgwalk evaluation results file" in err


def test_record_writes_a_replay_or_says_why_not(tmp_path, capsys):
    rec = tmp_path / "replays"
    rc, out, err = run(capsys, *TINY, "--forces", "0", "--record", str(rec), "--episodes", "2", "--cap", "1")
    if importlib.util.find_spec("cpgwalk.viz.replay") is None:
        assert rc == 2 and "--record needs cpgwalk.viz.replay" in err
        return
    assert rc == 0, err
    files = list(rec.glob("*.html"))
    assert [f.name for f in files] == ["baseline_a_0N.html"]
    assert files[0].stat().st_size > 0
    assert json.loads(out)["replays"] == {"baseline/a/0": str(files[0])}


def test_policy_files_sharing_a_name_are_labelled_by_the_shortest_distinguishing_path():
    from cpgwalk.evaluation.table import policy_labels
    given = ["baseline", "runs/recipe/control/policy.pt", "runs/recipe/gamma0995/policy.pt",
             "other/b_psl/snapshots/step_10M.pt", "shipped"]
    labels = policy_labels(given)
    assert {p: labels[p] for p in given} == {"baseline": "Baseline", "shipped": "Ours (shipped)",
                      "runs/recipe/control/policy.pt": "Ours (control/policy.pt)",
                      "runs/recipe/gamma0995/policy.pt": "Ours (gamma0995/policy.pt)",
                      "other/b_psl/snapshots/step_10M.pt": "Ours (step_10M.pt)"}
    # The same file twice (an absolute and a relative spelling are different rows) and a
    # path that is a suffix of another still get distinct labels.
    labels = policy_labels(["a/policy.pt", "x/a/policy.pt"])
    assert labels["a/policy.pt"] == "Ours (a/policy.pt)" and labels["x/a/policy.pt"] == "Ours (x/a/policy.pt)"


def test_replays_of_policy_files_sharing_a_name_go_to_distinct_files(tmp_path):
    from cpgwalk.evaluation.runner import replay_file
    from cpgwalk.evaluation.settings import PolicySpec
    specs = [PolicySpec(n, None, n, n) for n in ("baseline", "runs/a/policy.pt", "runs/b/policy.pt", "c/step_1M.pt")]
    files = {s.name: replay_file(tmp_path, s, "b", 300.0, specs)[1].name for s in specs}
    assert files == {"baseline": "baseline_b_300N.html", "runs/a/policy.pt": "a_policy_b_300N.html",
                     "runs/b/policy.pt": "b_policy_b_300N.html", "c/step_1M.pt": "step_1M_b_300N.html"}


@pytest.mark.slow
def test_the_paper_protocol_tops_up_short_configurations_and_keeps_the_first_episodes(tmp_path, capsys):
    """--episodes-short: a configuration whose first --episodes average under --short-s
    runs on to --episodes-short episodes; the first ones are those of the plain run, and a
    results file of the plain run is resumed and topped up without re-running them."""
    base = ["evaluate", "--policy", "baseline", "--scenarios", "b", "--forces", "0", "--cap", "20",
            "--num-envs", "2", "--chunk-episodes", "2", "--quiet", "--json", "--seed", "3"]
    res = tmp_path / "results.jsonl"
    rc, out, err = run(capsys, *base, "--episodes", "3", "--results", str(res))
    assert rc == 0, err
    plain = json.loads(out)["rows"][0]
    assert plain["episodes"] == 3 and plain["mean_duration_s"] < 20
    # Short (the baseline falls on (b) within seconds): topped up to 5, reading the 3 back.
    rc, out, err = run(capsys, *base, "--episodes", "3", "--episodes-short", "5", "--short-s", "20",
                       "--results", str(res), "--markdown", str(tmp_path / "t.md"))
    assert rc == 0, err
    got = json.loads(out)
    row = got["rows"][0]
    assert row["episodes"] == 5 and got["episodes_reused"] == 3 and got["episodes_run"] == 2
    table = (tmp_path / "t.md").read_text()
    assert "5 where the mean duration of the first 3 was under 20 s" in table and "[n=5]" in table
    # The same from scratch, without a file: the same row.
    rc, out, err = run(capsys, *base, "--episodes", "3", "--episodes-short", "5", "--short-s", "20")
    assert json.loads(out)["rows"][0] == row
    # Not short under a lower threshold: no top-up, the plain row.
    rc, out, err = run(capsys, *base, "--episodes", "3", "--episodes-short", "5", "--short-s", "0.5")
    assert json.loads(out)["rows"][0] == plain


@pytest.mark.parametrize("flags, message", [
    (["--episodes", "20", "--episodes-short", "10"], "--episodes-short must be 0 .* >= --episodes \\(20\\)"),
    (["--episodes-short", "100", "--short-s", "0"], "--short-s must be a positive number"),
])
def test_bad_top_up_settings_are_refused(capsys, flags, message):
    rc, out, err = run(capsys, *TINY, *flags)
    assert rc == 2
    assert __import__("re").search(message, err), err


def test_the_falls_table_counts_each_cell_by_reason():
    from cpgwalk.evaluation.table import falls_table
    row = dict(policy="baseline", force_n=0, episodes=20, mean_duration_s=9.0, ci95_duration_s=1.0,
               reward_per_s=0.1, ci95_reward_per_s=0.1)
    result = {"rows": [dict(row, scenario="a", fall_reasons={}),
                       dict(row, scenario="b", fall_reasons={"base tilted too far": 3, "base too low": 1,
                                                             "a body other than the feet touched the terrain": 16}),
                       dict(row, scenario="c", force_n=300, fall_reasons={"touched the water": 2, "new reason": 1})]}
    lines = falls_table(result).splitlines()
    assert lines[2] == "| Baseline | 0 N | 0 of 20 | 20 of 20: contact 16, tilt 3, low 1 | – | – |"
    assert lines[3] == "|  | 300 N | – | – | 3 of 20: water 2, new reason 1 | – |"


def test_every_fall_reason_has_a_short_name():
    from cpgwalk.evaluation.table import FALL_SHORT
    assert set(envs.FALL_REASONS) - {"none"} == set(FALL_SHORT)


def test_evaluation_runs_under_the_physics_the_policies_were_trained_under(tmp_path, capsys):
    torch = pytest.importorskip("torch")
    from cpgwalk.paths import SHIPPED_POLICY
    from cpgwalk.rl.policy_file import LoadedPolicy
    trained = LoadedPolicy(SHIPPED_POLICY).config.physics_preset
    other = next(p for p in envs.PHYSICS_PRESETS if p != trained)
    quick = ["evaluate", "--scenarios", "a", "--forces", "0", "--episodes", "1", "--cap", "0.2", "--num-envs", "1",
             "--json"]

    def physics(*flags):
        rc, out, err = run(capsys, *quick, *flags)
        assert rc == 0, err
        return {r["physics_preset"] for r in json.loads(out)["rows"]}, err

    rows, err = physics("--policy", "baseline", "shipped")
    assert rows == {trained} and f"physics {trained} (the policies' training physics" in err
    assert physics("--policy", "baseline", "--quiet")[0] == {envs.registry.DEFAULT_PHYSICS_PRESET}
    assert physics("--policy", "shipped", "--physics", other, "--quiet")[0] == {other}
    # Two policies trained under different physics: the table needs one named.
    d = torch.load(SHIPPED_POLICY, weights_only=False)
    d["config"]["physics_preset"] = other
    torch.save(d, tmp_path / "other.pt")
    rc, _, err = run(capsys, *quick, "--quiet", "--policy", "shipped", str(tmp_path / "other.pt"))
    assert rc == 2 and "trained under different physics presets" in err and f"other.pt: {other}" in err, err


@pytest.mark.slow
def test_chunks_of_the_same_policy_bytes_are_adopted_from_other_results_files(tmp_path, capsys, monkeypatch):
    """--reuse-results: a policy file's chunks in another results file (same settings) are
    copied, whatever the policy was called there, and give the rows a rerun gives; the
    other file is read only, even with a write under way; other bytes or settings rerun or
    are refused."""
    from cpgwalk.paths import SHIPPED_POLICIES
    src = SHIPPED_POLICIES["shipped"].path
    for d in ("one", "two"):
        (tmp_path / d).mkdir()
        (tmp_path / d / "policy.pt").write_bytes(src.read_bytes())
    common = [*TINY, "--forces", "0", "--chunk-episodes", "2"]
    first = tmp_path / "first.jsonl"
    rc, out, err = run(capsys, *common, "--policy", "baseline", str(tmp_path / "one" / "policy.pt"),
                       "--results", str(first))
    assert rc == 0, err
    reference = json.loads(out)["rows"]
    with open(first, "a") as fh:  # another evaluation's write under way
        fh.write('{"type": "chunk", "poli')
    donor = first.read_bytes()

    second = tmp_path / "second.jsonl"
    stats = counting_env(monkeypatch)
    rc, out, err = run(capsys, *common, "--policy", "baseline", str(tmp_path / "two" / "policy.pt"),
                       "--results", str(second), "--reuse-results", str(first))
    assert rc == 0, err
    result = json.loads(out)
    assert stats["constructed"] == 0 and result["episodes_run"] == 0 and result["episodes_reused"] == 6
    assert first.read_bytes() == donor
    strip = lambda rows: [{k: v for k, v in r.items() if k != "policy"} for r in rows]
    assert strip(result["rows"]) == strip(reference)
    records = [json.loads(line) for line in second.read_text().splitlines()]
    chunks = [r for r in records if r["type"] == "chunk"]
    assert len(chunks) == 4 and {r["policy"] for r in chunks} == {"baseline", str(tmp_path / "two" / "policy.pt")}
    # The adopted file resumes on its own, with nothing to run.
    stats = counting_env(monkeypatch)
    rc, out, err = run(capsys, *common, "--policy", "baseline", str(tmp_path / "two" / "policy.pt"),
                       "--results", str(second))
    assert rc == 0 and stats["constructed"] == 0

    # Other policy bytes are run, not adopted.
    stats = counting_env(monkeypatch)
    rc, out, err = run(capsys, *common, "--policy", "robust", "--results", str(tmp_path / "third.jsonl"),
                       "--reuse-results", str(first))
    assert rc == 0 and stats["constructed"] == 1 and json.loads(out)["episodes_run"] == 3

    # Refused before any work: other settings, no --results, a missing file, the results file itself.
    for args, message in [(["--cap", "6", "--results", str(tmp_path / "x.jsonl"), "--reuse-results", str(first)],
                           "other settings"),
                          (["--reuse-results", str(first)], "needs --results"),
                          (["--results", str(tmp_path / "y.jsonl"), "--reuse-results", str(tmp_path / "none.jsonl")],
                           "no such file"),
                          (["--results", str(second), "--reuse-results", str(second)], "is the input")]:
        rc, out, err = run(capsys, *common, "--policy", "baseline", *args)
        assert rc == 2 and message in err, (args, err)


def test_a_results_file_of_another_robot_is_neither_resumed_nor_reused(tmp_path, capsys):
    """COMAN's key has no robot (older files are COMAN's): the robot is compared both ways."""
    icub = tmp_path / "icub.jsonl"
    header = {"type": "header", "format": "cpgwalk-evaluation-1",
              "settings": {"noise": 0.1, "robot": "icub", "episodes": 3, "cap_s": CAP, "seed": 0, "num_envs": 2,
                           "chunk_episodes": 8, "push_interval_s": 4.0, "push_duration_s": 0.025,
                           "physics_preset": "default"}}
    icub.write_text(json.dumps(header) + "\n")
    rc, out, err = run(capsys, *TINY, "--forces", "0", "--seed", "0", "--physics-preset", "default",
                       "--results", str(icub))
    assert rc == 2 and "robot: file 'icub', now 'coman'" in err, err
    rc, out, err = run(capsys, *TINY, "--forces", "0", "--seed", "0", "--physics-preset", "default",
                       "--results", str(tmp_path / "coman.jsonl"), "--reuse-results", str(icub))
    assert rc == 2 and "robot: file 'icub', now 'coman'" in err, err
