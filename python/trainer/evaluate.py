"""`cpgwalk evaluate`: the paper's Table I. A policy (the baseline walk engine, the shipped
residual policy, or a policy file) walks to objectives in scenarios a-d, pushed every 4 s
for 25 ms in a random horizontal direction, with multiplicative observation noise; each
configuration (policy, scenario, force) runs a number of episodes, each ending at a fall
or at the time cap. Per configuration: mean episode duration t, mean reward per second
r/t (each episode's total reward / its duration, averaged over episodes), both with a 95 %
confidence interval from the normal approximation 1.96 s / sqrt(n) (s: sample standard
deviation over the n episodes), the number of capped episodes and the falls by reason.

Episodes run in parallel in the envs of one BatchedEnv per configuration, in chunks.
A chunk starts with a seeded reset (env i of chunk c gets seed(c) + i, terrain rebuilt)
and runs a fixed range of episode indices: the first num_envs indices start at once in
env order; whenever an env's episode ends, that env starts the next unassigned index
(envs that end in the same step take them in env order). The envs are stepped in lock
step, so the assignment, and every result, is a function of the settings alone, not of
thread timing. Every index that started runs to its end, so long episodes are not cut
short (taking "the first n episodes to end" would favour short ones). The chunk seeds
depend on the seed, the scenario, the force and the chunk, not on the policy, so the
baseline and a trained policy meet the same terrains and pushes.

With --results FILE, every finished chunk (its episodes) and every finished
configuration (its row) is appended to FILE (JSON lines). Run the same command again
after an interruption: finished chunks are read back, not re-run, and the rows equal
those of an uninterrupted run. A file written with other result-affecting settings is
refused (exit 2).
"""
from __future__ import annotations

import hashlib
import json
import math
import os
import sys
import time
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np

from . import PHYSICS_PRESETS, SCENARIOS
from .envs import FALL_REASONS, MAX_ENVS, MAX_THREADS, BatchedEnv
from .outputs import check_output_dir, check_output_file
from .rl.config import PRE_PRESET_PHYSICS
from .rl.progress import ProgressBar

RESULTS_FORMAT = "cpgwalk-evaluation-1"
Z95 = 1.96  # normal approximation of the 95 % confidence interval: Z95 * s / sqrt(n)

# Table I (label tb:results) of the paper, "Results comparison for each simulated
# scenarios": (t in s, r/t) per scenario, 1000 episodes per configuration, 1000 s cap,
# pushes every 4 s for 25 ms, +-10 % observation noise. None: the paper's "-" (the
# baseline fell at the first push, so the row was left out); the baseline's 400 N row is
# omitted from the paper's table altogether.
PAPER_TABLE_I: dict[tuple[str, int], dict[str, Optional[tuple[float, float]]]] = {
    ("baseline", 0): {"a": (158, 0.46), "b": (1, -0.11), "c": (2, -0.51), "d": (2, -0.30)},
    ("baseline", 300): {"a": (25, 0.42), "b": None, "c": None, "d": None},
    ("ours", 0): {"a": (976, 0.94), "b": (520, 0.84), "c": (35, 0.64), "d": (55, 0.50)},
    ("ours", 300): {"a": (332, 0.90), "b": (97, 0.79), "c": (15, 0.25), "d": (29, 0.45)},
    ("ours", 400): {"a": (55, 0.86), "b": (29, 0.74), "c": (12, 0.28), "d": (20, 0.41)},
}
PAPER_EPISODES = 1000
PAPER_CAP_S = 1000.0


class ResultsMismatch(ValueError):
    """The results file was written with other settings (or is not a results file)."""


@dataclass
class EvalSettings:
    """Everything that decides the results (threads do not: the envs are deterministic
    whatever thread steps them)."""
    scenarios: list[str] = field(default_factory=lambda: ["a", "b", "c", "d"])
    forces: list[float] = field(default_factory=lambda: [0.0, 300.0, 400.0])
    noise: float = 0.1
    episodes: int = 20
    cap_s: float = 1000.0
    seed: int = 0
    num_envs: int = 8
    chunk_episodes: int = 16
    push_interval_s: float = 4.0
    push_duration_s: float = 0.025
    physics_preset: str = "default"

    def validate(self) -> "EvalSettings":
        if not self.scenarios:
            raise ValueError("--scenarios: give at least one scenario")
        if self.physics_preset not in PHYSICS_PRESETS:
            raise ValueError(f"--physics must be one of {', '.join(PHYSICS_PRESETS)}, got '{self.physics_preset}'")
        for s in self.scenarios:
            if s not in SCENARIOS:
                raise ValueError(f"unknown scenario '{s}' (choose from {', '.join(SCENARIOS)})")
        if not self.forces:
            raise ValueError("--forces: give at least one force")
        for f in self.forces:
            if not (math.isfinite(f) and f >= 0):
                raise ValueError(f"--forces: a push force must be finite and >= 0 N, got {f}")
        if not (math.isfinite(self.noise) and 0 <= self.noise < 1):
            raise ValueError(f"--noise must be in [0, 1) (0.1 = +-10 %), got {self.noise}")
        if not isinstance(self.episodes, int) or self.episodes < 1:
            raise ValueError(f"--episodes must be an integer >= 1, got {self.episodes}")
        if not (math.isfinite(self.cap_s) and self.cap_s > 0):
            raise ValueError(f"--cap must be a positive number of seconds, got {self.cap_s}")
        if not 1 <= self.num_envs <= MAX_ENVS:
            raise ValueError(f"--num-envs must be in [1, {MAX_ENVS}], got {self.num_envs}")
        if self.chunk_episodes < 1:
            raise ValueError(f"--chunk-episodes must be >= 1, got {self.chunk_episodes}")
        if self.seed < 0:
            raise ValueError(f"--seed must be >= 0, got {self.seed}")
        # Order kept, duplicates dropped.
        self.scenarios = list(dict.fromkeys(self.scenarios))
        self.forces = list(dict.fromkeys(float(f) for f in self.forces))
        return self

    def key(self) -> dict:
        """The settings a results file must share to be resumed."""
        d = asdict(self)
        del d["scenarios"], d["forces"]  # a file may hold any set of configurations
        return d


def force_label(f: float):
    return int(f) if float(f).is_integer() else float(f)


def chunk_seed(seed: int, scenario: str, force_n: float, chunk: int) -> int:
    text = f"cpgwalk-eval|{seed}|{scenario}|{float(force_n)!r}|{chunk}".encode()
    return int.from_bytes(hashlib.blake2b(text, digest_size=8).digest(), "little") >> 2


def chunk_ranges(episodes: int, chunk_episodes: int) -> list[tuple[int, int]]:
    return [(s, min(s + chunk_episodes, episodes)) for s in range(0, episodes, chunk_episodes)]


# ---------------------------------------------------------------- policies

@dataclass
class PolicySpec:
    name: str            # as given: 'baseline', 'shipped' or a path
    policy: Callable[[np.ndarray], np.ndarray]
    source: str          # the file it came from, or 'baseline'
    digest: str          # sha256 of the file ('baseline' for the baseline)

    @property
    def is_baseline(self) -> bool:
        return self.name == "baseline"


def load_policies(names: Sequence[str]) -> list[PolicySpec]:
    from .train_cli import load_policy
    out = []
    for name in dict.fromkeys(names):
        if name != "baseline":
            import torch
            torch.set_num_threads(1)
        policy, source = load_policy(name)
        digest = "baseline" if name == "baseline" else hashlib.sha256(Path(source).read_bytes()).hexdigest()
        out.append(PolicySpec(name, policy, source, digest))
    return out


# ---------------------------------------------------------------- results file

class ResultsFile:
    """Append-only JSON lines: one header, then 'chunk' and 'config' records."""

    def __init__(self, path: Path, settings: EvalSettings):
        self.path = Path(path)
        self.key = settings.key()
        self.chunks: dict[tuple[str, str, float, int], list[dict]] = {}
        self.digests: dict[str, str] = {}
        lines = self._read_good_lines()
        if lines:
            header = lines[0]
            if header.get("type") != "header" or header.get("format") != RESULTS_FORMAT:
                raise ResultsMismatch(f"{self.path}: not a cpgwalk evaluation results file")
            theirs = dict(header.get("settings", {}))
            theirs.setdefault("physics_preset", PRE_PRESET_PHYSICS)  # files from before presets
            diff = [f"{k}: file {theirs.get(k)!r}, now {v!r}" for k, v in self.key.items() if theirs.get(k) != v]
            if diff:
                raise ResultsMismatch(f"{self.path} was written with other settings ({'; '.join(diff)}); "
                                      "rerun with the same settings to resume, or use another --results file")
            for rec in lines[1:]:
                if rec.get("type") == "chunk":
                    k = (rec["policy"], rec["scenario"], float(rec["force_n"]), int(rec["chunk"]))
                    self.chunks[k] = rec["episodes"]
                    self.digests.setdefault(rec["policy"], rec["policy_sha256"])
        else:
            self._append({"type": "header", "format": RESULTS_FORMAT, "settings": self.key})

    def _read_good_lines(self) -> list[dict]:
        if not self.path.exists():
            return []
        raw = self.path.read_bytes()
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
                    raise ResultsMismatch(f"{self.path}: not a cpgwalk evaluation results file (line 1 is not "
                                          "its JSON header); use another --results file") from None
                if pos + len(line) == len(raw) and not line.endswith(b"\n"):
                    # An interrupted last write: drop it, it is redone.
                    with open(self.path, "r+b") as fh:
                        fh.truncate(pos)
                    break
                raise ResultsMismatch(f"{self.path}: line {len(out) + 1} is not valid JSON") from None
            pos += len(line)
        return out

    def _append(self, record: dict) -> None:
        self.path.parent.mkdir(parents=True, exist_ok=True)
        with open(self.path, "a") as fh:
            fh.write(json.dumps(record) + "\n")
            fh.flush()
            os.fsync(fh.fileno())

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
        self._append({"type": "config", "row": row})


# ---------------------------------------------------------------- running

def run_chunk(env, policy: Callable[[np.ndarray], np.ndarray], seed: int, first: int, count: int,
              on_episode: Callable[[dict], None] = lambda e: None,
              make_recorder: Optional[Callable[[], object]] = None) -> tuple[list[dict], object]:
    """Episodes first .. first+count-1 in the envs of `env`, reset from `seed` (see the
    module docstring for the assignment of indices to envs). `make_recorder()`, called
    right after the reset, gives a recorder of env 0's first episode (index `first`)."""
    n = env.num_envs
    obs = env.reset(seed)
    recorder = make_recorder() if make_recorder else None
    slot = np.full(n, -1, dtype=np.int64)
    started = min(n, count)
    slot[:started] = np.arange(started)
    ret = np.zeros(n, dtype=np.float64)
    done_eps: dict[int, dict] = {}
    recording = recorder is not None
    while len(done_eps) < count:
        actions = np.ascontiguousarray(policy(obs), dtype=np.float32)
        r = env.step(actions)
        ret += r.rewards
        if recording:
            recorder.record(r)
        ended = np.flatnonzero(r.terminated | r.truncated)
        for i in ended:  # ascending env index: the deterministic tie-break
            k = int(slot[i])
            if k >= 0:
                duration = float(r.episode_seconds[i])
                capped = bool(r.truncated[i]) and not bool(r.terminated[i])
                ep = {"index": first + k, "duration_s": duration, "reward": float(ret[i]),
                      "capped": capped, "fall_reason": None if capped else FALL_REASONS[int(r.fall_reasons[i])],
                      "conquered": int(r.conquered[i])}
                done_eps[k] = ep
                on_episode(ep)
                if i == 0 and k == 0:
                    recording = False
            ret[i] = 0.0
            if started < count:
                slot[i] = started
                started += 1
            else:
                slot[i] = -1
        obs = r.observations
    return [done_eps[k] for k in range(count)], recorder


def summarize(spec_name: str, scenario: str, force_n: float, settings: EvalSettings,
              episodes: list[dict]) -> dict:
    d = np.array([e["duration_s"] for e in episodes], dtype=np.float64)
    rps = np.array([e["reward"] / max(e["duration_s"], 1e-9) for e in episodes], dtype=np.float64)
    n = len(episodes)

    def ci(x: np.ndarray) -> Optional[float]:
        return float(Z95 * x.std(ddof=1) / math.sqrt(n)) if n >= 2 else None

    reasons: dict[str, int] = {}
    for e in episodes:
        if not e["capped"]:
            reasons[e["fall_reason"]] = reasons.get(e["fall_reason"], 0) + 1
    return {"policy": spec_name, "scenario": scenario, "force_n": force_label(force_n), "noise": settings.noise,
            "episodes": n, "cap_s": settings.cap_s, "seed": settings.seed,
            "physics_preset": settings.physics_preset, "mean_duration_s": float(d.mean()), "ci95_duration_s": ci(d),
            "min_duration_s": float(d.min()), "max_duration_s": float(d.max()),
            "reward_per_s": float(rps.mean()), "ci95_reward_per_s": ci(rps),
            "mean_reward": float(np.mean([e["reward"] for e in episodes])),
            "mean_objectives_conquered": float(np.mean([e["conquered"] for e in episodes])),
            "capped": sum(1 for e in episodes if e["capped"]),
            "fall_reasons": dict(sorted(reasons.items()))}


def _record_dir_check(record_dir: Optional[Path]):
    if record_dir is None:
        return None
    try:
        from .replay import ReplayRecorder
    except ImportError as e:
        raise ValueError(f"--record needs cpgwalk.replay.ReplayRecorder, which this installation lacks ({e})") from None
    return ReplayRecorder


def _make_recorder(Recorder, env, scenario: str, seed: int, label: str):
    try:
        return Recorder(env, scenario, seed, label=label)
    except TypeError:  # a recorder without the optional label
        return Recorder(env, scenario, seed)


def prepare(policies: Sequence[PolicySpec], settings: EvalSettings, num_threads: int,
            results: Optional[Path], record_dir: Optional[Path]):
    """Checks shared by the local and the Ray evaluator, before any episode runs: returns
    the replay recorder class (or None), the results file (or None), the chunk ranges and
    the (policy, scenario, force) configurations."""
    settings.validate()
    if num_threads < 1:
        raise ValueError(f"--threads must be >= 1, got {num_threads}")
    Recorder = _record_dir_check(record_dir)
    store = ResultsFile(results, settings) if results else None
    if store:
        for spec in policies:
            store.check_policy(spec)
    ranges = chunk_ranges(settings.episodes, settings.chunk_episodes)
    configs = [(spec, s, f) for spec in policies for s in settings.scenarios for f in settings.forces]
    return Recorder, store, ranges, configs


def evaluate(policies: Sequence[PolicySpec], settings: EvalSettings, num_threads: int = 1,
             results: Optional[Path] = None, record_dir: Optional[Path] = None,
             progress: bool = True, stream=None) -> dict:
    Recorder, store, ranges, configs = prepare(policies, settings, num_threads, results, record_dir)
    stream = stream or sys.stderr
    total_reused = 0
    if store:
        for c in configs:
            for ci_, (a, b) in enumerate(ranges):
                got = store.get_chunk(c[0].name, c[1], c[2], ci_)
                if got is not None:
                    if len(got) != b - a:
                        raise ResultsMismatch(f"{store.path}: chunk {ci_} of {c[0].name}/{c[1]}/{force_label(c[2])} N "
                                              f"holds {len(got)} episodes, expected {b - a}")
                    total_reused += len(got)
    total = len(configs) * settings.episodes
    bar = ProgressBar(total, start=total_reused, stream=stream, unit="episodes", per_minute=True) if progress else None
    done = total_reused
    ran = 0
    rows, replays, notes = [], {}, []
    t0 = time.perf_counter()
    n_envs = min(settings.num_envs, settings.chunk_episodes, settings.episodes)
    for spec, scenario, force in configs:
        episodes: list[dict] = []
        env = None
        for ci_, (a, b) in enumerate(ranges):
            got = store.get_chunk(spec.name, scenario, force, ci_) if store else None
            if got is not None:
                episodes.extend(got)
                if ci_ == 0 and record_dir is not None:
                    notes.append(f"no replay for {spec.name}/{scenario}/{force_label(force)} N: its first episode "
                                 "was read from the results file, not run")
                continue
            if env is None:
                env = BatchedEnv(scenario, n_envs, min(num_threads, n_envs), 0,
                                 max_episode_s=settings.cap_s, push_force_n=force,
                                 observation_noise=settings.noise, push_interval_s=settings.push_interval_s,
                                 push_duration_s=settings.push_duration_s,
                                 physics_preset=settings.physics_preset)
            seed = chunk_seed(settings.seed, scenario, force, ci_)
            make_recorder = ((lambda: _make_recorder(Recorder, env, scenario, seed,
                                                     f"policy {spec.name}, pushes {force_label(force)} N, "
                                                     f"noise ±{100 * settings.noise:g} %"))
                             if (Recorder is not None and ci_ == 0) else None)

            def on_episode(ep: dict) -> None:
                nonlocal done, ran
                done += 1
                ran += 1
                if bar:
                    bar.update(done, **{"config": f"{spec.name}/{scenario}/{force_label(force)}N",
                                        "t": f"{ep['duration_s']:.1f}s"})

            chunk, recorder = run_chunk(env, spec.policy, seed, a, b - a, on_episode, make_recorder)
            if recorder is not None:
                Path(record_dir).mkdir(parents=True, exist_ok=True)
                tag = Path(spec.name).stem if spec.name not in ("baseline", "shipped") else spec.name
                out = Path(record_dir) / f"{tag}_{scenario}_{force_label(force)}N.html"
                recorder.save(str(out))
                replays[f"{spec.name}/{scenario}/{force_label(force)}"] = str(out)
            if store:
                store.add_chunk(spec, scenario, force, ci_, seed, chunk)
            episodes.extend(chunk)
        del env
        row = summarize(spec.name, scenario, force, settings, episodes)
        if store:
            store.add_config(row)
        rows.append(row)
    if bar:
        bar.close()
    for n in notes:
        print(f"cpgwalk evaluate: {n}", file=stream)
    return {"settings": asdict(settings), "policies": {p.name: p.source for p in policies},
            "ci95": "normal approximation: 1.96 * sample std / sqrt(episodes)",
            "rows": rows, "episodes_run": ran, "episodes_reused": total_reused,
            "wall_s": round(time.perf_counter() - t0, 3), "replays": replays}


# ---------------------------------------------------------------- Table I

def _fmt_t(x: float) -> str:
    return f"{x:.0f}" if abs(x) >= 10 else f"{x:.1f}"


def _cell(value: Optional[float], ci: Optional[float], paper: Optional[float], kind: str) -> str:
    fmt = _fmt_t if kind == "t" else (lambda v: f"{v:.2f}")
    paper_s = "–" if paper is None else (f"{paper:g}" if kind == "t" else f"{paper:.2f}")
    if value is None:
        return f"– ({paper_s})"
    ours = fmt(value) + (f" ± {fmt(ci)}" if ci is not None else "")
    return f"{ours} ({paper_s})"


def markdown_table(result: dict) -> str:
    """Table I in the paper's layout: rows policy x force, per scenario t (s) and r/t;
    each cell is ours, with the paper's figure in parentheses."""
    st = result["settings"]
    scen = ["a", "b", "c", "d"]
    by = {(r["policy"], r["scenario"], float(r["force_n"])): r for r in result["rows"]}
    policies = list(dict.fromkeys(r["policy"] for r in result["rows"]))
    lines = [
        "| | Force | " + " | ".join(f"({s}) t (s) | ({s}) r/t" for s in scen) + " |",
        "|---|---|" + "---|---|" * len(scen),
    ]
    for p in policies:
        kind = "baseline" if p == "baseline" else "ours"
        label = "Baseline" if kind == "baseline" else f"Ours ({p if p == 'shipped' else Path(p).name})"
        forces = list(dict.fromkeys(float(r["force_n"]) for r in result["rows"] if r["policy"] == p))
        for j, f in enumerate(forces):
            paper = PAPER_TABLE_I.get((kind, int(f)) if float(f).is_integer() else (kind, f), {})
            cells = []
            for s in scen:
                r = by.get((p, s, f))
                pv = paper.get(s) if paper else None
                cells.append(_cell(r and r["mean_duration_s"], r and r["ci95_duration_s"], pv and pv[0], "t"))
                cells.append(_cell(r and r["reward_per_s"], r and r["ci95_reward_per_s"], pv and pv[1], "r"))
            lines.append(f"| {label if j == 0 else ''} | {force_label(f)} N | " + " | ".join(cells) + " |")
    note = (f"Each cell: ours ± 95 % CI (normal approximation, 1.96 s/√n) and, in parentheses, the paper's "
            f"Table I ({PAPER_EPISODES} episodes, {PAPER_CAP_S:.0f} s cap). Ours: {st['episodes']} episodes per "
            f"configuration, {st['cap_s']:g} s cap, pushes every {st['push_interval_s']:g} s for "
            f"{1000 * st['push_duration_s']:g} ms, observation noise ±{100 * st['noise']:g} %, seed {st['seed']}. "
            "– : not evaluated (ours) or left out of the paper's table.")
    return "\n".join(lines) + "\n\n" + note + "\n"


# ---------------------------------------------------------------- command

def run_command(args) -> int:
    settings = EvalSettings(scenarios=list(args.scenarios), forces=list(args.forces), noise=args.noise,
                            episodes=args.episodes, cap_s=args.cap, seed=args.seed, num_envs=args.num_envs,
                            chunk_episodes=args.chunk_episodes or 2 * args.num_envs,
                            physics_preset=args.physics).validate()
    threads = args.threads if args.threads is not None else min(2, os.cpu_count() or 1)
    if not 1 <= threads <= MAX_THREADS:
        raise ValueError(f"--threads must be in [1, {MAX_THREADS}], got {threads}")
    # Fail before any policy is loaded or episode run, not after the evaluation.
    if args.markdown:
        check_output_file(args.markdown, "--markdown")
    if args.results:
        check_output_file(args.results, "--results")
    record = check_output_dir(args.record, "--record") if args.record else None
    _record_dir_check(record)
    run_eval = evaluate
    if getattr(args, "ray", None):  # chunks as Ray tasks (evaluate_ray.py); Ray imported only then
        from .evaluate_ray import ray_evaluator
        run_eval = ray_evaluator(args.ray)
    policies = load_policies(args.policy)
    try:
        result = run_eval(policies, settings, num_threads=threads,
                          results=Path(args.results) if args.results else None,
                          record_dir=record, progress=not args.quiet)
    except KeyboardInterrupt:
        msg = "cpgwalk evaluate: interrupted"
        if args.results:
            msg += f"; finished chunks are in {args.results}: run the same command to resume"
        print(msg, file=sys.stderr)
        return 130
    table = markdown_table(result)
    if args.markdown:
        Path(args.markdown).parent.mkdir(parents=True, exist_ok=True)
        Path(args.markdown).write_text("# Table I: ours against the paper\n\n" + table)
        result["markdown"] = str(args.markdown)
    if args.json:
        print(json.dumps(result, indent=2))
    else:
        print(table)
    return 0
