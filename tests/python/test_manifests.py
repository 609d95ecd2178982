"""Each study folder's MANIFEST.sha256 holds (every artifact listed, present, unchanged), and
`cpgwalk manifest` finds each kind of problem."""
from pathlib import Path

import pytest

from cpgwalk.analysis import manifest
from cpgwalk.cli import main

RESULTS = Path(__file__).resolve().parents[2] / "docs" / "results"
STUDIES = sorted(p.parent for p in RESULTS.glob("*/README.md"))


def test_every_study_folder_has_a_manifest():
    assert len(STUDIES) >= 7
    assert [s.name for s in STUDIES if not (s / manifest.NAME).is_file()] == []


@pytest.mark.parametrize("study", STUDIES, ids=lambda s: s.name)
def test_the_manifest_holds(study):
    problems = manifest.check(study)
    if study.name in manifest.LIVE_RUNS:
        # A study with live runs gains validation files as they go: they join its manifest
        # at its next `cpgwalk manifest write`; what is listed must not change.
        problems = [p for p in problems if not p.endswith("present, not in the manifest")]
    assert problems == []


def test_write_then_check_and_each_problem_named(tmp_path, capsys):
    study = tmp_path / "study"
    (study / "run").mkdir(parents=True)
    (study / "a.jsonl").write_text("one\n")
    (study / "run" / "checkpoint.pt").write_bytes(b"\x00\x01")
    (study / "README.md").write_text("# the text, not an artifact\n")
    assert main(["manifest", "write", str(study)]) == 0
    listed = (study / manifest.NAME).read_text().splitlines()
    assert [line.split("  ")[1] for line in listed] == ["a.jsonl", "run/checkpoint.pt"]
    assert main(["manifest", "check", str(study)]) == 0
    (study / "a.jsonl").write_text("two\n")
    (study / "run" / "checkpoint.pt").unlink()
    (study / "b.csv").write_text("new\n")
    capsys.readouterr()
    assert main(["manifest", "check", str(study)]) == 1
    err = capsys.readouterr().err
    assert "a.jsonl: changed" in err and "run/checkpoint.pt: listed, missing" in err
    assert "b.csv: present, not in the manifest" in err


def test_a_folder_without_a_manifest_or_that_is_no_folder(tmp_path, capsys):
    assert main(["manifest", "check", str(tmp_path)]) == 1
    assert "no manifest" in capsys.readouterr().err
    assert main(["manifest", "write", str(tmp_path / "nowhere")]) == 2
    assert "no such study folder" in capsys.readouterr().err
