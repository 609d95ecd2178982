"""The docs name only what exists: every `cpgwalk <command>` a doc shows in code is a command
of the console tool, every repository path it names in code exists, and every relative
link points at a file. The docs: README.md, docs/*.md and each study's README under
docs/results."""
import re
from pathlib import Path

import pytest

from cpgwalk.cli import build_parser

ROOT = Path(__file__).resolve().parents[2]
DOCS = sorted([ROOT / "README.md", *(ROOT / "docs").glob("*.md"), *(ROOT / "docs" / "results").rglob("README.md")])
# Where a repository path starts; outputs (runs/, /tmp) are not checked.
TOP = ("docs/", "python/", "cpp/", "tests/", "scripts/", "tools/", "configs/", "assets/", "./docs/", "./scripts/")
# A record kept as written: it names its branch's tools, which live in its patches, and the
# file layout of the time (its header says so).
RECORDS = {ROOT / "docs" / "physics_anchor.md"}
# `cpgwalk <command>` where a command starts (not `from cpgwalk import ...`).
COMMAND = re.compile(r"(?:^|[\s(;&|])(?<!from )(?<!import )cpgwalk ([a-z][a-z-]*)")
PLACEHOLDER = re.compile(r"[<>*{}$]|\b[A-Z]{3,}\b|\.\.\.")


def _code(text: str) -> list[str]:
    """The inline code spans and the lines of fenced shell blocks (```bash: commands; an
    untagged block is a diagram, whose names are build targets and layers, not paths)."""
    out, fence = [], None
    for line in text.splitlines():
        if line.lstrip().startswith("```"):
            fence = line.strip()[3:] if fence is None else None
            continue
        if fence is None:
            out += re.findall(r"`([^`]+)`", line)
        elif fence in ("bash", "sh", "console", "python"):
            out.append(line)
    return out


def _commands() -> set[str]:
    parser = build_parser()
    sub = next(a for a in parser._actions if a.dest == "command")
    return set(sub.choices)


def test_the_docs_are_found():
    assert ROOT / "README.md" in DOCS and len([d for d in DOCS if "results" in d.parts]) >= 7


@pytest.mark.parametrize("doc", DOCS, ids=lambda d: str(d.relative_to(ROOT)))
def test_every_command_a_doc_names_exists(doc):
    commands = _commands()
    named = {m for span in _code(doc.read_text()) for m in COMMAND.findall(span)}
    assert named - commands == set(), f"{doc.relative_to(ROOT)} names commands that do not exist"


@pytest.mark.parametrize("doc", [d for d in DOCS if d not in RECORDS], ids=lambda d: str(d.relative_to(ROOT)))
def test_every_path_a_doc_names_exists(doc):
    missing = []
    for span in _code(doc.read_text()):
        for token in re.split(r"[\s,;()=]+", span):
            token = token.strip("'\".:")
            if not token.startswith(TOP) or PLACEHOLDER.search(token):
                continue
            if not ((ROOT / token).exists() or (doc.parent / token).exists()):
                missing.append(token)
    assert missing == [], f"{doc.relative_to(ROOT)} names paths that do not exist"


@pytest.mark.parametrize("doc", DOCS, ids=lambda d: str(d.relative_to(ROOT)))
def test_every_relative_link_points_at_a_file(doc):
    links = re.findall(r"\]\(([^)\s]+)\)", doc.read_text())
    missing = [link for link in links if not re.match(r"[a-z]+:", link) and not link.startswith("#")
               and not (doc.parent / link.split("#")[0]).exists()]
    assert missing == [], f"{doc.relative_to(ROOT)} links to files that do not exist"
