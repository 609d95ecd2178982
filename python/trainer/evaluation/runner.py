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
import math
import sys
import time
from dataclasses import asdict
from pathlib import Path
from typing import Callable, Optional, Sequence

import numpy as np

from ..envs import FALL_REASONS, BatchedEnv
from ..progress import ProgressBar
from ..robots import DEFAULT_ROBOT
from .pushes import push_stats
from .results import ResultsFile, ResultsMismatch
from .settings import EvalSettings, PolicySpec, chunk_ranges, chunk_seed, force_label, short_names

Z95 = 1.96  # normal approximation of the 95 % confidence interval: Z95 * s / sqrt(n)


def load_policies(names: Sequence[str], robot: str = DEFAULT_ROBOT) -> list[PolicySpec]:
    """The policies by name, each checked to be trained on `robot` (a robot value)."""
    from ..rl.policy_file import load_policy, trained_physics, trained_step_adjustment
    out = []
    for name in dict.fromkeys(names):
        if name != "baseline":
            import torch
            torch.set_num_threads(1)
        policy, source = load_policy(name, robot)
        digest = "baseline" if name == "baseline" else hashlib.sha256(Path(source).read_bytes()).hexdigest()
        out.append(PolicySpec(name, policy, source, digest, trained_physics=trained_physics(policy),
                              trained_step_adjustment=trained_step_adjustment(policy)))
    return out


def run_chunk(env, policy: Callable[[np.ndarray], np.ndarray], seed: int, first: int, count: int,
              on_episode: Callable[[dict], None] = lambda e: None,
              make_recorder: Optional[Callable[[], object]] = None,
              after_step: Optional[Callable[[np.ndarray], None]] = None) -> tuple[list[dict], object]:
    """Episodes first .. first+count-1 in the envs of `env`, reset from `seed` (see the
    module docstring for the assignment of indices to envs). `make_recorder()`, called
    right after the reset, gives a recorder of env 0's first episode (index `first`).
    `after_step(episodes)`, after every step: the episode index each env ran during it
    (-1: an env past its last episode), e.g. to attribute what the env recorded."""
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
        if after_step is not None:
            after_step(np.where(slot >= 0, first + slot, -1))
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
            "fall_reasons": dict(sorted(reasons.items())),
            **(push_stats(episodes, settings.push_interval_s) if force_n > 0 else {})}


def _record_dir_check(record_dir: Optional[Path]):
    if record_dir is None:
        return None
    try:
        from ..viz.replay import ReplayRecorder
    except ImportError as e:
        raise ValueError(f"--record needs cpgwalk.viz.replay.ReplayRecorder, which this installation lacks ({e})") from None
    return ReplayRecorder


def _make_recorder(Recorder, env, scenario: str, seed: int, label: str):
    try:
        return Recorder(env, scenario, seed, label=label)
    except TypeError:  # a recorder without the optional label
        return Recorder(env, scenario, seed)


def prepare(policies: Sequence[PolicySpec], settings: EvalSettings, num_threads: int,
            results: Optional[Path], record_dir: Optional[Path], reuse: Sequence[Path] = ()):
    """Checks shared by the local and the Ray evaluator, before any episode runs: returns
    the replay recorder class (or None), the results file (or None), the chunk ranges and
    the (policy, scenario, force) configurations."""
    settings.validate()
    if num_threads < 1:
        raise ValueError(f"--threads must be >= 1, got {num_threads}")
    Recorder = _record_dir_check(record_dir)
    if reuse and not results:
        raise ValueError("--reuse-results needs --results: the chunks it adopts are copied into that file")
    store = ResultsFile(results, settings) if results else None
    if store:
        for spec in policies:
            store.check_policy(spec)
        store.reuse(reuse)
    ranges = chunk_ranges(settings.episodes, settings.chunk_episodes) + settings.top_up_ranges()
    configs = [(spec, s, f) for spec in policies for s in settings.scenarios for f in settings.forces]
    return Recorder, store, ranges, configs


def make_env(settings: EvalSettings, scenario: str, force_n: float, num_threads: int,
             record_pushes: bool = False) -> BatchedEnv:
    """The envs of one configuration's chunks, built alike by the local and the Ray evaluator
    and the push forensics (the construction seed does not matter: every chunk starts with a
    seeded reset; recording the pushes changes nothing in the episodes)."""
    n = settings.envs_per_chunk
    return BatchedEnv(scenario, n, min(num_threads, n), 0, robot=settings.robot, max_episode_s=settings.cap_s,
                      push_force_n=force_n,
                      observation_noise=settings.noise, push_interval_s=settings.push_interval_s,
                      push_duration_s=settings.push_duration_s, physics_preset=settings.physics_preset,
                      record_pushes=record_pushes, step_adjustment_gain=settings.step_adjustment_gain,
                      step_adjustment_max_m=settings.step_adjustment_max_m,
                      step_adjustment_deadband_m=settings.step_adjustment_deadband_m)


def reused_chunks(store: Optional[ResultsFile], configs: list, ranges: list,
                  first_chunks: int, seed: int) -> dict[tuple[int, int], list[dict]]:
    # `ranges`: the first chunks and, from index `first_chunks` on, the top-up's; a top-up
    # chunk is in the file only if it ran.
    """The chunks already in the results file, or adopted into it from a --reuse-results
    file, by (configuration, chunk) index; a chunk of the wrong size is an error."""
    reused: dict[tuple[int, int], list[dict]] = {}
    for c_i, (spec, scenario, force) in enumerate(configs if store else []):
        for ci_, (a, b) in enumerate(ranges):
            got = store.get_chunk(spec.name, scenario, force, ci_)
            if got is None:
                got = store.adopt(spec, scenario, force, ci_, chunk_seed(seed, scenario, force, ci_))
            if got is not None:
                if len(got) != b - a:
                    top_up = ci_ >= first_chunks
                    raise ResultsMismatch(f"{store.path}: chunk {ci_} of {spec.name}/{scenario}/{force_label(force)} N "
                                          f"holds {len(got)} episodes, expected {b - a}"
                                          + (" (a top-up chunk: it was written with another --episodes-short)"
                                             if top_up else ""))
                reused[(c_i, ci_)] = got
    return reused


def bar_total(settings: EvalSettings, configs: list, reused: dict) -> int:
    """The progress bar's first total: every configuration's first episodes and the top-up
    episodes read back from the file; top_up_to_run() adds a configuration's others once
    it needs them."""
    return len(configs) * settings.episodes + sum(len(v) for (_, ci_), v in reused.items()
                                                  if ci_ >= settings.first_chunks)


def top_up_to_run(ranges: list, first_chunks: int, c_i: int, reused: dict) -> int:
    """Episodes of configuration c_i's top-up that are not in the results file."""
    return sum(b - a for k, (a, b) in enumerate(ranges) if k >= first_chunks and (c_i, k) not in reused)


def replay_label(spec: PolicySpec, force_n: float, settings: EvalSettings) -> str:
    return f"policy {spec.name}, pushes {force_label(force_n)} N, noise ±{100 * settings.noise:g} %"


def replay_file(record_dir: Path, spec: PolicySpec, scenario: str, force_n: float,
                policies: Sequence[PolicySpec]) -> tuple[str, Path]:
    """(key in the result's "replays", the HTML file) of a configuration's replay; the file
    is named by the policy's short name among `policies` (runs/a/policy.pt: a_policy)."""
    Path(record_dir).mkdir(parents=True, exist_ok=True)
    short = short_names([p.name for p in policies])[spec.name]
    tag = short[:-3] if short.endswith(".pt") else short
    tag = tag.replace("/", "_").replace("\\", "_")
    return (f"{spec.name}/{scenario}/{force_label(force_n)}",
            Path(record_dir) / f"{tag}_{scenario}_{force_label(force_n)}N.html")


def no_replay_note(spec: PolicySpec, scenario: str, force_n: float) -> str:
    return (f"no replay for {spec.name}/{scenario}/{force_label(force_n)} N: its first episode was read from the "
            "results file, not run")


def result(settings: EvalSettings, policies: Sequence[PolicySpec], rows: list, ran: int, reused: int,
           t0: float, replays: dict) -> dict:
    """What an evaluation returns (and `--json` prints)."""
    return {"settings": asdict(settings), "policies": {p.name: p.source for p in policies},
            "ci95": "normal approximation: 1.96 * sample std / sqrt(episodes)",
            "rows": rows, "episodes_run": ran, "episodes_reused": reused,
            "wall_s": round(time.perf_counter() - t0, 3), "replays": replays}


def evaluate(policies: Sequence[PolicySpec], settings: EvalSettings, num_threads: int = 1,
             results: Optional[Path] = None, record_dir: Optional[Path] = None,
             progress: bool = True, stream=None, reuse: Sequence[Path] = ()) -> dict:
    Recorder, store, ranges, configs = prepare(policies, settings, num_threads, results, record_dir, reuse)
    stream = stream or sys.stderr
    first_chunks = settings.first_chunks
    reused = reused_chunks(store, configs, ranges, first_chunks, settings.seed)
    total_reused = sum(len(v) for v in reused.values())
    total = bar_total(settings, configs, reused)
    bar = ProgressBar(total, start=total_reused, stream=stream, unit="episodes", per_minute=True) if progress else None
    done = total_reused
    ran = 0
    rows, replays, notes = [], {}, []
    t0 = time.perf_counter()
    for c_i, (spec, scenario, force) in enumerate(configs):
        episodes: list[dict] = []
        env = None
        for ci_, (a, b) in enumerate(ranges):
            if ci_ == first_chunks:  # the first chunks are done: top up, or not
                if not settings.needs_top_up(episodes):
                    break
                if bar:
                    bar.total += top_up_to_run(ranges, first_chunks, c_i, reused)
            got = reused.get((c_i, ci_))
            if got is not None:
                episodes.extend(got)
                if ci_ == 0 and record_dir is not None:
                    notes.append(no_replay_note(spec, scenario, force))
                continue
            if env is None:
                env = make_env(settings, scenario, force, num_threads)
            seed = chunk_seed(settings.seed, scenario, force, ci_)
            make_recorder = ((lambda: _make_recorder(Recorder, env, scenario, seed,
                                                     replay_label(spec, force, settings)))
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
                key, out = replay_file(record_dir, spec, scenario, force, policies)
                recorder.save(str(out))
                replays[key] = str(out)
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
    return result(settings, policies, rows, ran, total_reused, t0, replays)
