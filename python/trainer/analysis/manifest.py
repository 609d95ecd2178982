"""`cpgwalk manifest`: a study folder's artifacts by sha256, in `MANIFEST.sha256` beside
them, in the format of `sha256sum` (so `sha256sum -c MANIFEST.sha256` checks it too).

    cpgwalk manifest write docs/results/psl_study     # (re)generate the manifest
    cpgwalk manifest check docs/results/psl_study     # every file listed, present and unchanged

The manifest lists every file git tracks (or, outside a git work tree, every file) under
the folder: the study's artifacts. Not listed: the manifest itself, the README (the study's
text, not an artifact), and each run that is still training (listed in `LIVE_RUNS`): its
folder and its log change at every leg, and a manifest that had to follow them would be
stale most of the time."""
from __future__ import annotations

import argparse
import hashlib
import subprocess
import sys
from pathlib import Path

NAME = "MANIFEST.sha256"
# Per study folder: the runs still training (each its folder and its <run>.log) and the
# files regenerated as they go (the long run's curve, redrawn at each validation).
LIVE_RUNS = {"long_run": ("b_psl_kl", "b_psl_kl_g999", "curve.png"), "tracks": ("paper_b32k_cpp", "robust_b32k_cpp", "robust_sa_b32k_cpp", "curve.png")}


def _sha256(path: Path) -> str:
    h = hashlib.sha256()
    with path.open("rb") as f:
        for block in iter(lambda: f.read(1 << 20), b""):
            h.update(block)
    return h.hexdigest()


def _skipped(folder: Path, rel: str) -> bool:
    live = LIVE_RUNS.get(folder.resolve().name, ())
    if rel == NAME or rel.rsplit("/", 1)[-1] == "README.md":
        return True
    return any(rel in (d, d + ".log") or rel.startswith(d + "/") for d in live)


def artifacts(folder: Path) -> list[str]:
    """The files the manifest covers, relative to the folder, sorted."""
    if not folder.is_dir():
        raise FileNotFoundError(f"{folder}: no such study folder")
    try:
        out = subprocess.run(["git", "ls-files", "-z", "--", "."], cwd=folder, capture_output=True, check=True)
        files = [f for f in out.stdout.decode().split("\0") if f]
    except (OSError, subprocess.CalledProcessError):  # no git, or not a work tree: every file
        files = [p.relative_to(folder).as_posix() for p in folder.rglob("*") if p.is_file()]
    return sorted(f for f in files if not _skipped(folder, f) and (folder / f).is_file())


def write(folder: Path) -> Path:
    lines = [f"{_sha256(folder / f)}  {f}" for f in artifacts(folder)]
    out = folder / NAME
    out.write_text("\n".join(lines) + "\n")
    return out


def check(folder: Path) -> list[str]:
    """The problems, one line each (empty: the manifest holds)."""
    path = folder / NAME
    if not path.is_file():
        return [f"{path}: no manifest (cpgwalk manifest write {folder})"]
    listed: dict[str, str] = {}
    problems = []
    for n, line in enumerate(path.read_text().splitlines(), 1):
        digest, sep, name = line.partition("  ")
        if not sep or len(digest) != 64 or not name:
            problems.append(f"{path}:{n}: not '<sha256>  <path>'")
            continue
        listed[name] = digest
    for name, digest in sorted(listed.items()):
        f = folder / name
        if not f.is_file():
            problems.append(f"{name}: listed, missing")
        elif _sha256(f) != digest:
            problems.append(f"{name}: changed (sha256 {_sha256(f)[:12]}..., the manifest says {digest[:12]}...)")
    for name in artifacts(folder):
        if name not in listed:
            problems.append(f"{name}: present, not in the manifest")
    return problems


def add_arguments(ap: argparse.ArgumentParser) -> None:
    ap.add_argument("action", choices=("write", "check"))
    ap.add_argument("folders", nargs="+", type=Path, help="study folders, e.g. docs/results/psl_study")


def run(args: argparse.Namespace) -> int:
    bad = 0
    for folder in args.folders:
        if args.action == "write":
            print(f"{write(folder)}: {len(artifacts(folder))} files")
            continue
        problems = check(folder)
        for p in problems:
            print(f"{folder}: {p}", file=sys.stderr)
        print(f"{folder}: {'OK' if not problems else f'{len(problems)} problems'}")
        bad += bool(problems)
    return 1 if bad else 0


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="cpgwalk manifest", description=__doc__.split("\n\n")[0])
    add_arguments(ap)
    return run(ap.parse_args(argv))
