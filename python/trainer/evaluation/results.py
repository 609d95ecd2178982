"""The results file of an evaluation (`--results`): append-only JSON lines, one header
with the settings, then a record per finished chunk (its episodes) and per finished
configuration (its row). Rerunning the same command reads finished chunks back."""
from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Optional

from ..envs.registry import PRE_PRESET_PHYSICS
from ..robots import DEFAULT_ROBOT
from ..files import WriterLock
from .settings import EvalSettings, PolicySpec, force_label

RESULTS_FORMAT = "cpgwalk-evaluation-1"


class ResultsMismatch(ValueError):
    """The results file was written with other settings (or is not a results file)."""


def settings_diff(theirs: dict, key: dict) -> list[str]:
    """The result-affecting settings in which a file's header differs from `key`, as
    "name: file X, now Y". A header without a physics preset is from before presets; one
    without a robot is COMAN's (so is a key without one), and the robot is compared both
    ways: an iCub file is not resumed by COMAN's evaluation, nor COMAN's by iCub's."""
    theirs = dict(theirs)
    theirs.setdefault("physics_preset", PRE_PRESET_PHYSICS)
    mine = dict(key)
    theirs.setdefault("robot", DEFAULT_ROBOT)
    mine.setdefault("robot", DEFAULT_ROBOT)
    return [f"{k}: file {theirs.get(k)!r}, now {v!r}" for k, v in mine.items() if theirs.get(k) != v]


# A chunk record's fields and episode fields, with their types (a results file is read back
# into the table: an edited or damaged one must not go in silently).
_CHUNK_FIELDS = {"policy": str, "policy_sha256": str, "scenario": str, "force_n": (int, float), "chunk": int,
                 "seed": int, "episodes": list}
_EPISODE_FIELDS = {"index": int, "duration_s": (int, float), "reward": (int, float), "capped": bool,
                   "fall_reason": (str, type(None)), "conquered": int}
# An episode's duration is counted in control steps: it may pass the cap by less than one.
_CAP_SLACK_S = 0.5


def _typed(value, types) -> bool:
    if isinstance(value, bool) and bool not in (types if isinstance(types, tuple) else (types,)):
        return False  # JSON true is not a number here
    return isinstance(value, types)


def _check_fields(rec: dict, fields: dict, where: str, missing: str) -> None:
    """ResultsMismatch naming the first of `fields` that `rec` lacks or holds with the wrong type."""
    for field, types in fields.items():
        if field not in rec:
            raise ResultsMismatch(f"{where}: {missing} the field '{field}'")
        if not _typed(rec[field], types):
            raise ResultsMismatch(f"{where}: '{field}' = {rec[field]!r} has the wrong type")


def check_record(rec: dict, where: str, cap_s: float) -> None:
    """ResultsMismatch naming the line and field of a record that is not what evaluate
    writes: missing fields, wrong types, non-finite numbers, out-of-range values (a
    duration longer than the cap, a negative one, a negative force or chunk)."""
    kind = rec.get("type")
    if kind == "config":
        if not isinstance(rec.get("row"), dict):
            raise ResultsMismatch(f"{where}: config record without its row")
        return
    if kind != "chunk":
        raise ResultsMismatch(f"{where}: unknown record type {kind!r} (expected 'chunk' or 'config')")
    _check_fields(rec, _CHUNK_FIELDS, where, "chunk record without")
    if not (math.isfinite(rec["force_n"]) and rec["force_n"] >= 0):
        raise ResultsMismatch(f"{where}: 'force_n' = {rec['force_n']!r} must be a finite number >= 0")
    if rec["chunk"] < 0 or rec["seed"] < 0:
        raise ResultsMismatch(f"{where}: 'chunk' and 'seed' must be >= 0")
    if not rec["episodes"]:
        raise ResultsMismatch(f"{where}: a chunk record without episodes")
    for i, ep in enumerate(rec["episodes"]):
        at = f"{where}: episode {i}"
        if not isinstance(ep, dict):
            raise ResultsMismatch(f"{at}: not an object")
        _check_fields(ep, _EPISODE_FIELDS, at, "without")
        d = ep["duration_s"]
        if not (math.isfinite(d) and 0 <= d <= cap_s + _CAP_SLACK_S):
            raise ResultsMismatch(f"{at}: duration_s = {d!r} is outside [0, the cap {cap_s:g} s]")
        if not math.isfinite(ep["reward"]):
            raise ResultsMismatch(f"{at}: reward = {ep['reward']!r} is not finite")
        if ep["index"] < 0 or ep["conquered"] < 0:
            raise ResultsMismatch(f"{at}: 'index' and 'conquered' must be >= 0")


class ResultsFile:
    """Append-only JSON lines: one header, then 'chunk' and 'config' records."""

    def __init__(self, path: Path, settings: EvalSettings):
        self.path = Path(path)
        self.key = settings.key()
        self.chunks: dict[tuple[str, str, float, int], list[dict]] = {}
        self.digests: dict[str, str] = {}
        self.rows: set[str] = set()  # the config rows in the file, so that a rerun adds none twice
        # Chunks of other results files (--reuse-results), by the policy file's sha256: the
        # chunk seeds depend on the settings, scenario, force and chunk only, so the same bytes
        # under the same settings give the same episodes whatever name the policy had there.
        self.donors: dict[tuple[str, str, float, int], tuple[int, list[dict], Path]] = {}
        # One writer at a time: a second evaluation on this file is refused, naming the first.
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self.lock = WriterLock(self.path, f"--results {self.path}", per_process=False)
        lines = self._read_good_lines()
        if lines:
            for rec in self._checked_records(self.path, lines, f"{self.path}", "; rerun with the same settings to "
                                             "resume, or use another --results file"):
                if rec.get("type") == "chunk":
                    k = (rec["policy"], rec["scenario"], float(rec["force_n"]), int(rec["chunk"]))
                    self.chunks[k] = rec["episodes"]
                    self.digests.setdefault(rec["policy"], rec["policy_sha256"])
                elif rec.get("type") == "config":
                    self.rows.add(json.dumps(rec["row"], sort_keys=True))
        else:
            self._append({"type": "header", "format": RESULTS_FORMAT, "settings": self.key})

    def reuse(self, paths) -> None:
        """Read other results files (never written to; one may still be growing under another
        evaluation) for chunks to adopt: they must have this file's settings."""
        for other in map(Path, paths):
            if not other.is_file():
                raise ResultsMismatch(f"--reuse-results {other}: no such file")
            lines = self._read_good_lines(other, truncate=False)
            for rec in self._checked_records(other, lines, f"--reuse-results {other}",
                                             ": its episodes are not samples of these cells"):
                if rec.get("type") == "chunk":
                    k = (rec["policy_sha256"], rec["scenario"], float(rec["force_n"]), int(rec["chunk"]))
                    self.donors.setdefault(k, (rec["seed"], rec["episodes"], other))

    def _checked_records(self, path: Path, lines: list[dict], where: str, hint: str) -> list[dict]:
        """The records after the header of a results file's lines, each checked, once the
        header is shown to be one of these settings (ResultsMismatch naming `where` if not)."""
        if not lines or lines[0].get("type") != "header" or lines[0].get("format") != RESULTS_FORMAT:
            raise ResultsMismatch(f"{where}: not a cpgwalk evaluation results file")
        theirs = dict(lines[0].get("settings", {}))
        diff = settings_diff(theirs, self.key)
        if diff:
            raise ResultsMismatch(f"{where} was written with other settings ({'; '.join(diff)}){hint}")
        for line_no, rec in enumerate(lines[1:], start=2):
            check_record(rec, f"{path}: line {line_no}", float(theirs["cap_s"]))
        return lines[1:]

    def adopt(self, spec: PolicySpec, scenario: str, force_n: float, chunk: int, seed: int) -> Optional[list[dict]]:
        """A chunk of a --reuse-results file run by the same policy bytes, copied into this
        file under this evaluation's name; None when no such file holds it."""
        got = self.donors.get((spec.digest, scenario, float(force_n), chunk))
        if got is None:
            return None
        their_seed, episodes, other = got
        if their_seed != seed:
            raise ResultsMismatch(f"--reuse-results {other}: chunk {chunk} of {scenario}/{force_label(force_n)} N "
                                  f"has seed {their_seed}, these settings give {seed} (an edited file?)")
        self.add_chunk(spec, scenario, force_n, chunk, seed, episodes)
        return episodes

    def _read_good_lines(self, path: Optional[Path] = None, truncate: bool = True) -> list[dict]:
        path = self.path if path is None else path
        if not path.exists():
            return []
        raw = path.read_bytes()
        out, pos = [], 0
        for line in raw.splitlines(keepends=True):
            try:
                if not line.endswith(b"\n"):
                    raise ValueError("unterminated")
                record = json.loads(line)
                if not isinstance(record, dict):
                    raise ValueError("not an object")
                out.append(record)
            except ValueError:
                if not out:
                    # Not even a header: someone else's file, which must not be truncated.
                    raise ResultsMismatch(f"{path}: not a cpgwalk evaluation results file (line 1 is not "
                                          "its JSON header); use another --results file") from None
                if pos + len(line) == len(raw) and not line.endswith(b"\n"):
                    # An interrupted last write (or, in a file being reused, one under way):
                    # drop it; in our own file it is redone.
                    if truncate:
                        with open(path, "r+b") as fh:
                            fh.truncate(pos)
                    break
                raise ResultsMismatch(f"{path}: line {len(out) + 1} is not valid JSON") from None
            pos += len(line)
        return out

    def _append(self, record: dict) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        try:
            with open(self.path, "a") as fh:
                fh.write(json.dumps(record) + "\n")
                fh.flush()
                os.fsync(fh.fileno())
        except OSError as e:  # disk full: say which file (the finished chunks before it are kept)
            raise OSError(e.errno, f"writing {self.path} failed: {e.strerror or e}") from None

    def check_policy(self, spec: PolicySpec) -> None:
        seen = self.digests.get(spec.name)
        if seen is not None and seen != spec.digest:
            raise ResultsMismatch(f"{self.path} holds results of another policy file named '{spec.name}' "
                                  f"(sha256 {seen[:12]}..., now {spec.digest[:12]}...); use another --results file")

    def get_chunk(self, policy: str, scenario: str, force_n: float, chunk: int) -> Optional[list[dict]]:
        return self.chunks.get((policy, scenario, float(force_n), chunk))

    def add_chunk(self, spec: PolicySpec, scenario: str, force_n: float, chunk: int, seed: int,
                  episodes: list[dict]) -> None:
        self.chunks[(spec.name, scenario, float(force_n), chunk)] = episodes
        self.digests.setdefault(spec.name, spec.digest)
        self._append({"type": "chunk", "policy": spec.name, "policy_sha256": spec.digest, "scenario": scenario,
                      "force_n": force_label(force_n), "chunk": chunk, "seed": seed, "episodes": episodes})

    def add_config(self, row: dict) -> None:
        """A finished configuration's row, unless the file holds it already (a rerun of a
        finished command reads every chunk back and leaves the file as it was)."""
        key = json.dumps(row, sort_keys=True)
        if key not in self.rows:
            self.rows.add(key)
            self._append({"type": "config", "row": row})
