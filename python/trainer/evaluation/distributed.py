"""`cpgwalk evaluate --ray ADDRESS`: the evaluation's chunks as Ray tasks.

A chunk (see runner.py) is a pure function of the settings, the configuration (policy,
scenario, force) and the chunk index: a fresh BatchedEnv of the local evaluation's size,
reset from the chunk's seed, runs the chunk's episode indices. So each chunk can run
anywhere: here it is one Ray task, on a fresh env, with the policy file's bytes shipped
through the object store (the workers need the package, not the file). The driver keeps
everything else: the results file, the rows, the table, the replays' files.

Equal to a local evaluation: the driver walks the configurations and chunks in the local
order and appends each chunk's record (and each configuration's row once its chunks are
in) in that order, so an uninterrupted evaluation writes the same results file byte for
byte, the same rows and the same Table I, and a results file of one kind resumes with the
other. Chunks that finished on the cluster but are not yet in that order when the
evaluation is interrupted are written before it exits (out of order: the file is keyed by
chunk, a resume reads them all the same), so little is lost: only chunks still running.

A task whose worker dies is retried by Ray (max_retries): being a pure function, the retry
gives the same episodes.
"""
from __future__ import annotations

import functools
import hashlib
import sys
import tempfile
import time
from dataclasses import asdict
from pathlib import Path
from typing import Optional, Sequence

from ..files import write_atomic
from ..progress import ProgressBar
from .results import ResultsMismatch
from .runner import (_make_recorder, bar_total, make_env, no_replay_note, prepare, replay_file, replay_label,
                     result, reused_chunks, run_chunk, summarize, top_up_to_run)
from .settings import EvalSettings, PolicySpec, chunk_seed, force_label

TASK_RETRIES = 3

_policy_cache: dict[str, object] = {}  # per worker process: sha256 -> loaded policy


def _policy_from_bytes(name: str, data: Optional[bytes], digest: str):
    if data is None:
        from ..envs import BaselinePolicy
        return BaselinePolicy()
    if digest not in _policy_cache:
        import torch
        torch.set_num_threads(1)  # as the local evaluation (load_policies)
        from ..rl.policy_file import LoadedPolicy
        if hashlib.sha256(data).hexdigest() != digest:
            raise ValueError(f"policy {name}: the bytes received do not match sha256 {digest[:12]}...")
        with tempfile.TemporaryDirectory() as d:
            path = Path(d) / (Path(name).name if name.endswith(".pt") else "policy.pt")
            path.write_bytes(data)
            _policy_cache[digest] = LoadedPolicy(path)
    return _policy_cache[digest]


def chunk_task(policy_name: str, policy_bytes: Optional[bytes], digest: str, scenario: str, force: float,
               settings: dict, threads: int, seed: int, first: int, count: int,
               record_label: Optional[str]) -> tuple[list[dict], Optional[bytes]]:
    """One chunk, on a fresh env built as the local evaluation builds it (runner.make_env);
    with a label, also the HTML replay of its first episode (as bytes: the driver writes
    the file)."""
    policy = _policy_from_bytes(policy_name, policy_bytes, digest)
    env = make_env(EvalSettings(**settings), scenario, force, threads)
    make_recorder = None
    if record_label is not None:
        from ..viz.replay import ReplayRecorder
        make_recorder = lambda: _make_recorder(ReplayRecorder, env, scenario, seed, record_label)  # noqa: E731
    episodes, recorder = run_chunk(env, policy, seed, first, count, make_recorder=make_recorder)
    html = None
    if recorder is not None:
        with tempfile.TemporaryDirectory() as d:
            html = Path(recorder.save(str(Path(d) / "replay.html"))).read_bytes()
    return episodes, html


def ray_evaluator(address: str):
    """`evaluate`'s drop-in for --ray; imports Ray now, so a missing Ray fails before any work."""
    from ..rl.distributed import import_ray
    import_ray("--ray")
    return functools.partial(evaluate_on_ray, address=address)


def evaluate_on_ray(policies: Sequence[PolicySpec], settings: EvalSettings, num_threads: int = 1,
                    results: Optional[Path] = None, record_dir: Optional[Path] = None,
                    progress: bool = True, stream=None, reuse: Sequence[Path] = (), address: str = "auto") -> dict:
    from ..rl.distributed import connect, import_ray
    ray = import_ray("--ray")
    Recorder, store, ranges, configs = prepare(policies, settings, num_threads, results, record_dir, reuse)
    stream = stream or sys.stderr
    threads = min(num_threads, settings.envs_per_chunk)
    first_chunks = settings.first_chunks
    reused = reused_chunks(store, configs, ranges, first_chunks, settings.seed)  # in the results file already
    total_reused = sum(len(v) for v in reused.values())

    owns_ray = connect(ray, address)
    t0 = time.perf_counter()
    task = ray.remote(num_cpus=threads, max_retries=TASK_RETRIES)(chunk_task)
    payload = {}
    for spec in policies:
        if spec.is_baseline:
            payload[spec.name] = None
        else:
            data = Path(spec.source).read_bytes()
            if hashlib.sha256(data).hexdigest() != spec.digest:
                raise ResultsMismatch(f"policy file {spec.source} changed while the evaluation started")
            payload[spec.name] = ray.put(data)
    settings_dict = asdict(settings)
    futures: dict[tuple[int, int], object] = {}

    def submit(c_i: int, chunks: range) -> None:
        spec, scenario, force = configs[c_i]
        for ci_ in chunks:
            if (c_i, ci_) in reused:
                continue
            a, b = ranges[ci_]
            label = replay_label(spec, force, settings) if (Recorder is not None and ci_ == 0) else None
            futures[(c_i, ci_)] = task.remote(spec.name, payload[spec.name], spec.digest, scenario, force,
                                              settings_dict, threads,
                                              chunk_seed(settings.seed, scenario, force, ci_), a, b - a, label)

    # Every configuration's first chunks at once; a top-up's once its first chunks are known.
    for c_i in range(len(configs)):
        submit(c_i, range(first_chunks))

    total = bar_total(settings, configs, reused)
    bar = ProgressBar(total, start=total_reused, stream=stream, unit="episodes", per_minute=True) if progress else None
    done, ran = total_reused, 0
    rows, replays, notes = [], {}, []
    written: set[tuple[int, int]] = set()

    def write_chunk(key, episodes) -> None:
        spec, scenario, force = configs[key[0]]
        if store:
            store.add_chunk(spec, scenario, force, key[1], chunk_seed(settings.seed, scenario, force, key[1]),
                            episodes)
        written.add(key)

    try:
        for c_i, (spec, scenario, force) in enumerate(configs):
            episodes: list[dict] = []
            for ci_ in range(len(ranges)):
                if ci_ == first_chunks:  # the first chunks are done: top up, or not
                    if not settings.needs_top_up(episodes):
                        break
                    submit(c_i, range(first_chunks, len(ranges)))
                    if bar:
                        bar.total += top_up_to_run(ranges, first_chunks, c_i, reused)
                key = (c_i, ci_)
                if key in reused:
                    episodes.extend(reused[key])
                    if ci_ == 0 and record_dir is not None:
                        notes.append(no_replay_note(spec, scenario, force))
                    continue
                chunk, html = ray.get(futures[key])
                if html is not None:
                    replay_key, out = replay_file(record_dir, spec, scenario, force, policies)
                    write_atomic(out, html)
                    replays[replay_key] = str(out)
                write_chunk(key, chunk)
                episodes.extend(chunk)
                done += len(chunk)
                ran += len(chunk)
                if bar:
                    bar.update(done, **{"config": f"{spec.name}/{scenario}/{force_label(force)}N",
                                        "chunk": ci_})
            row = summarize(spec.name, scenario, force, settings, episodes)
            if store:
                store.add_config(row)
            rows.append(row)
    except BaseException:
        # Interrupted (or a task failed): keep every chunk that has finished, then stop the rest.
        for key, fut in futures.items():
            if key in written:
                continue
            ready, _ = ray.wait([fut], timeout=0)
            if ready:
                try:
                    write_chunk(key, ray.get(ready[0])[0])
                except Exception:  # that chunk failed: it is run again on resume
                    pass
            else:
                ray.cancel(fut, force=True)
        raise
    finally:
        if bar:
            bar.close()
        if owns_ray:
            ray.shutdown()
    for n in notes:
        print(f"cpgwalk evaluate: {n}", file=stream)
    return result(settings, policies, rows, ran, total_reused, t0, replays) | {
        "ray": {"address": address, "tasks": len(futures), "cpus_per_task": threads}}
