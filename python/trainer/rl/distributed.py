"""One training run over a Ray cluster: `cpgwalk train --ray ADDRESS --workers W`.

What runs where
  The learner (the process running `cpgwalk train`) is the local `Trainer`: it holds the
  one PpoAgent (networks, optimizer, normalizer), the run's RNG, the checkpoints and the
  logs, and runs the same update. Only its env is replaced, by a `WorkerPool` of W Ray
  actors (`RolloutWorker`). Worker k owns a BatchedEnv of w = num_envs / W envs: the local
  trainer's envs k*w .. k*w + w - 1. The C++ BatchedEnv seeds env i of a reset with
  seed + i, so worker k resets with seed + k*w and its envs are exactly those envs.

What crosses the wire, per update (numpy arrays only, never torch objects or graphs)
  - to all workers, put once in the object store (the broadcast): the policy's weights
    (float32) and the normalizer's mean and variance (float64);
  - to worker k: its [T, w, A] share of the exploration noise, and a reset seed when its
    envs are to be reset (after a checkpoint, or when it replaces a lost worker);
  - back from worker k: observations [T, w, O], actions, log-probs, rewards, terminated
    and done flags, the final observations of the episodes that ended (only those rows:
    the other next-states are the following observations) and the last observations.

Why the distributed run equals the local one
  The learner draws the noise from its generator exactly as the local trainer does, one
  [N, A] standard normal per step, so the generator is consumed alike. A worker evaluates
  the policy on an [N, O] batch with its own rows at their places k*w .. k*w + w - 1 (the
  others zero): the CPU matrix kernels sum in an order that depends on the batch shape,
  so a [w, O] batch would give results differing in the last bit, while in the same shape
  a row's result does not depend on the other rows. The learner then rebuilds the [T, N]
  rollout in the local env order and runs the local trainer's own code on it (episode
  counting, values, GAE, the PPO/MSL/PSL update, the normalizer update). The normalizer's
  statistics are therefore those of all the workers' samples, merged exactly, in the same
  order. Result: with the same seed and num_envs, the run is the local run bit for bit,
  whatever W (tested with 1, 2 and the local trainer), on machines whose CPUs pick the
  same kernels; on a cluster mixing CPU generations the forward passes may differ in the
  last bit. The cost: each worker's policy pass has num_envs rows, not w.

On the C++ rollout path (`rollout: cpp`, rl/cpp_rollout.py) a worker runs its envs with
  the policy in C++ on its share of the same noise; a row's action depends on that row
  alone there, so no full-shape batch is needed. The log-probs are computed by the learner
  on the assembled rollout (one batched pass, as the local trainer does), so the run again
  equals the local run on the same path bit for bit.

Faults
  A worker whose process dies (or whose node is lost) is replaced by a new actor, which
  rebuilds the same envs, resets them from a seed derived from the run seed, the update and
  the slot (or from the pending reset seed if one was due) and collects that worker's
  share of the batch again; the other shares are kept. The run goes on and says so on
  stderr and in `workers.log` of the run folder. From there on the run differs from an
  uninterrupted one (those envs' episodes were cut), as any run with a different env
  history would; the episodes cut are not counted. An exception raised by the worker's
  code is a bug, not a fault: it stops the run.

Checkpoints are the local trainer's (the workers hold no state the learner does not have,
besides the envs, which are reset after every checkpoint), so `--resume` works as before,
also with another number of workers or none.

Ray is imported only by `import_ray`, which runs only for a run that uses Ray ('ray' set).
"""
from __future__ import annotations

import csv
import dataclasses
import hashlib
import os
import socket
import sys
import time
from pathlib import Path
from typing import Optional

import numpy as np
import torch

from .agent import PpoAgent
from .cpp_rollout import fill_log_probs, run_cpp_rollout
from .config import ConfigError, TrainConfig
from .trainer import (CONFIG_JSON, Rollout, Trainer, append_csv_row, apply_resume_changes, collect_rollout,
                      count_episodes, make_env, rollout_batch)

WORKERS_LOG = "workers.log"
DISTRIBUTED_CSV = "distributed.csv"
DISTRIBUTED_FIELDS = ["update", "workers", "round_trip_ms", "worker_rollout_ms", "overhead_ms",
                      "broadcast_ms", "assemble_ms", "to_workers_kb", "from_workers_kb", "replaced"]
MAX_REPLACEMENTS_PER_SLOT = 3  # per update: a slot that keeps dying stops the run


def import_ray(flag: str = "--ray"):
    """Ray, or a ConfigError naming the flag that asked for it."""
    try:
        import ray  # noqa: PLC0415  (optional: only for cluster runs)
    except ImportError as e:
        raise ConfigError(f"{flag} needs Ray, which is not installed here ({e}); install it with "
                          "pip install 'cpgwalk[ray]' (on the head and on every worker node)") from None
    return ray


def connect(ray, address: str) -> bool:
    """Join (or, with 'local', start) the cluster; True if this call started Ray here, so
    that the caller shuts it down. An already initialized Ray (a test's, a notebook's) is used."""
    if ray.is_initialized():
        return False
    if address == "local":
        # Ray starts its workers at nice 15 (its worker_niceness), so beside any other
        # process on the machine they all but stop (86 samples/s against 2,900, see
        # docs/cluster.md). A cluster this call starts runs them at the driver's priority
        # unless the user set RAY_worker_niceness; a joined cluster keeps its own setting.
        os.environ.setdefault("RAY_worker_niceness", "0")
        # Anyone who reaches a Ray cluster's ports can run code on it (Ray has no
        # authentication): the cluster this call starts listens on 127.0.0.1 only (Ray's
        # gRPC servers bind to the loopback when the node's address is 127.0.0.1), and
        # without the dashboard (a web server that submits jobs). docs/cluster.md.
        ray.init(address="local", log_to_driver=True, include_dashboard=False, _node_ip_address="127.0.0.1")
        return True
    ray.init(address=address, log_to_driver=True)
    return True


def lost_worker_errors(ray) -> tuple:
    """Ray's errors for an actor that is gone (process killed, node lost), as opposed to an
    exception raised by the worker's code (RayTaskError)."""
    ex = ray.exceptions
    names = ("RayActorError", "ActorDiedError", "ActorUnavailableError", "ObjectLostError",
             "OwnerDiedError", "NodeDiedError", "WorkerCrashedError")
    return tuple(getattr(ex, n) for n in names if hasattr(ex, n))


def replacement_seed(run_seed: int, updates_done: int, slot: int, replacement: int) -> int:
    """Reset seed of the envs of a worker that replaces a lost one: a function of the run,
    not of the time the fault happened, so the log tells exactly what was run."""
    text = f"cpgwalk-replace|{run_seed}|{updates_done}|{slot}|{replacement}".encode()
    return int.from_bytes(hashlib.blake2b(text, digest_size=8).digest(), "little") >> 2


# ---------------------------------------------------------------- the worker (a Ray actor)

class RolloutWorker:
    """Envs first_env .. first_env + num_envs - 1 of a run, and a copy of its policy."""

    def __init__(self, config: dict, first_env: int, num_envs: int):
        # One torch thread: the policy pass is small, the envs have their own C++ threads,
        # and the same thread count as the learner keeps the kernels' summation order.
        torch.set_num_threads(1)
        cfg = TrainConfig.from_dict(config)
        self.total_envs = cfg.num_envs
        self.rollout = cfg.rollout
        self.first, self.count = first_env, num_envs
        # The construction seed does not matter (every rollout starts after a seeded reset);
        # it is the local trainer's env seed of these envs all the same.
        self.env = make_env(dataclasses.replace(cfg.envs(first_env, num_envs), seed=(cfg.seed + first_env) % 2 ** 64,
                                                num_threads=min(cfg.num_threads, num_envs)))
        self.agent = PpoAgent(cfg, self.env.observation_size, self.env.action_size, mirrors=[])
        self.obs: Optional[np.ndarray] = None

    def info(self) -> dict:
        return {"pid": os.getpid(), "host": socket.gethostname(), "control_period_s": self.env.control_period_s,
                "observation_size": self.env.observation_size, "action_size": self.env.action_size}

    def _set_weights(self, weights: dict) -> None:
        self.agent.policy.load_state_dict({k: torch.from_numpy(np.array(v)) for k, v in weights["policy"].items()})
        self.agent.normalizer.restore(weights["normalizer"])
        self.agent.sync_normalizer()

    def _act(self, obs: np.ndarray, noise: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        # The local trainer's batch shape, this worker's rows in their places (see the module doc).
        a, b = self.first, self.first + self.count
        full_obs = np.zeros((self.total_envs, obs.shape[1]), np.float32)
        full_obs[a:b] = obs
        full_noise = np.zeros((self.total_envs, noise.shape[1]), np.float32)
        full_noise[a:b] = noise
        action, logp = self.agent.act(full_obs, noise=full_noise)
        return action[a:b], logp[a:b]

    def rollout(self, weights: dict, noise: np.ndarray, reset_seed: Optional[int], steps: int) -> tuple[dict, float]:
        t0 = time.perf_counter()
        self._set_weights(weights)
        if reset_seed is not None:
            self.obs = self.env.reset(reset_seed)
        if self.obs is None:
            raise RuntimeError("RolloutWorker.rollout before the envs were reset")
        noise = np.asarray(noise, dtype=np.float32)
        if self.rollout == "cpp":
            # Each env's actions depend only on its own row: no need for the full batch shape.
            # The learner computes the log-probs (fill_log_probs), in the local trainer's pass.
            r = run_cpp_rollout(self.env, self.agent, self.obs, noise)
        else:
            r = collect_rollout(self.env, lambda o, t: self._act(o, noise[t]), self.obs, steps)
        self.obs = r.last_obs
        return pack_rollout(r), time.perf_counter() - t0


def pack_rollout(r: Rollout) -> dict:
    """A rollout for the wire: next_obs is sent only where an episode ended (elsewhere it is
    the next step's observation, or the last observation)."""
    ended = r.done.astype(bool)
    return {"obs": r.obs, "actions": r.actions, "log_probs": r.log_probs, "rewards": r.rewards,
            "terminated": r.terminated.astype(bool), "done": ended, "final_obs": r.next_obs[ended],
            "last_obs": r.last_obs}


def unpack_into(dst: Rollout, a: int, b: int, p: dict) -> None:
    """Writes a packed share into envs a..b-1 of the full rollout, exactly as the local
    trainer's loop would have filled them."""
    dst.obs[:, a:b] = p["obs"]
    dst.actions[:, a:b] = p["actions"]
    dst.log_probs[:, a:b] = p["log_probs"]
    dst.rewards[:, a:b] = p["rewards"]
    dst.terminated[:, a:b] = p["terminated"]
    dst.done[:, a:b] = p["done"]
    nxt = dst.next_obs[:, a:b]  # a view: assignments below land in dst
    nxt[:-1] = p["obs"][1:]
    nxt[-1] = p["last_obs"]
    nxt[p["done"]] = p["final_obs"]
    dst.last_obs[a:b] = p["last_obs"]


def _nbytes(x) -> int:
    if isinstance(x, np.ndarray):
        return x.nbytes
    if isinstance(x, dict):
        return sum(_nbytes(v) for v in x.values())
    return 0


# ---------------------------------------------------------------- the learner's side

class WorkerPool:
    """The W rollout workers, standing in for the local trainer's BatchedEnv."""

    def __init__(self, config: TrainConfig, on_event=lambda msg: None):
        ray = self.ray = import_ray()
        self.config = config
        self.on_event = on_event
        self.owns_ray = connect(ray, config.ray)
        self.lost_errors = lost_worker_errors(ray)
        self.n_workers = config.workers
        self.per_worker = config.num_envs // config.workers
        self.cpus = min(config.num_threads, self.per_worker)
        need = self.n_workers * self.cpus
        have = ray.cluster_resources().get("CPU", 0)
        if need > have:
            self.close()
            raise ConfigError(f"--workers {self.n_workers} x {self.cpus} CPU each (--threads, at most "
                              f"num_envs / workers) need {need} CPUs; the Ray cluster ({config.ray}) has {have:g}")
        # SPREAD: on a cluster, put the workers on different nodes where possible.
        self.actor_class = ray.remote(num_cpus=self.cpus, max_restarts=0,
                                      scheduling_strategy="SPREAD")(RolloutWorker)
        self.config_dict = dataclasses.asdict(config)
        self.workers = [self._spawn(k) for k in range(self.n_workers)]
        self.infos = ray.get([w.info.remote() for w in self.workers])
        first = self.infos[0]
        self.observation_size, self.action_size = first["observation_size"], first["action_size"]
        self.control_period_s = first["control_period_s"]
        self.num_envs = config.num_envs
        self.pending_reset: list[Optional[int]] = [None] * self.n_workers
        self.replacements = 0
        self.last_stats: dict = {}

    def envs_of(self, k: int) -> tuple[int, int]:
        return k * self.per_worker, (k + 1) * self.per_worker

    def _spawn(self, k: int):
        a, _ = self.envs_of(k)
        return self.actor_class.remote(self.config_dict, a, self.per_worker)

    def reset(self, seed: int):
        """The local env's seeded reset, done by each worker at its next rollout."""
        for k in range(self.n_workers):
            self.pending_reset[k] = seed + self.envs_of(k)[0]
        return None  # the observations stay on the workers

    def _replace(self, k: int, error: Exception, updates_done: int) -> None:
        ray = self.ray
        old = self.infos[k]
        try:
            ray.kill(self.workers[k], no_restart=True)
        except Exception:  # already gone: that is why it is replaced
            pass
        self.replacements += 1
        # Said before waiting: a replacement may wait for a free CPU (or a new node).
        self.on_event(f"update {updates_done + 1}: worker {k} (pid {old['pid']} on {old['host']}) was lost "
                      f"({type(error).__name__}); starting a replacement")
        self.workers[k] = self._spawn(k)
        self.infos[k] = ray.get(self.workers[k].info.remote())
        a, b = self.envs_of(k)
        if self.pending_reset[k] is None:
            seed = replacement_seed(self.config.seed, updates_done, k, self.replacements)
            self.pending_reset[k] = seed + a
            how = f"reset from seed {seed} (+ env index)"
        else:
            how = f"reset from the pending seed {self.pending_reset[k] - a} (+ env index)"
        self.on_event(f"update {updates_done + 1}: worker {k} replaced by pid {self.infos[k]['pid']} on "
                      f"{self.infos[k]['host']}; its envs {a}..{b - 1} {how}, its share of the batch collected again")

    def collect(self, weights: dict, noise: np.ndarray, steps: int, updates_done: int) -> tuple[Rollout, list[int]]:
        """One rollout of all envs; returns it and the slots whose envs were reset because
        their worker was replaced (their running episodes are void)."""
        ray = self.ray
        t0 = time.perf_counter()
        ref = ray.put(weights)
        t_put = time.perf_counter()
        N, O, A = self.num_envs, self.observation_size, self.action_size
        out = Rollout(np.zeros((steps, N, O), np.float32), np.zeros((steps, N, A), np.float32),
                      np.zeros((steps, N), np.float32), np.zeros((steps, N), np.float32),
                      np.zeros((steps, N, O), np.float32), np.zeros((steps, N), np.float32),
                      np.zeros((steps, N), np.float32), np.zeros((N, O), np.float32))
        shares = [np.ascontiguousarray(noise[:, slice(*self.envs_of(k))]) for k in range(self.n_workers)]

        def submit(k: int):
            return self.workers[k].rollout.remote(ref, shares[k], self.pending_reset[k], steps)

        pending = {submit(k): k for k in range(self.n_workers)}
        replaced: list[int] = []
        tries = [0] * self.n_workers
        worker_s, received, assemble_s = [], 0, 0.0
        while pending:
            ready, _ = ray.wait(list(pending), num_returns=1)
            k = pending.pop(ready[0])
            try:
                packed, seconds = ray.get(ready[0])
            except self.lost_errors as e:
                tries[k] += 1
                if tries[k] > MAX_REPLACEMENTS_PER_SLOT:
                    raise RuntimeError(f"rollout worker {k} was lost {tries[k]} times in update "
                                       f"{updates_done + 1}; giving up (last error: {e})") from e
                self._replace(k, e, updates_done)
                replaced.append(k)
                pending[submit(k)] = k
                continue
            ta = time.perf_counter()
            unpack_into(out, *self.envs_of(k), packed)
            assemble_s += time.perf_counter() - ta
            self.pending_reset[k] = None
            worker_s.append(seconds)
            received += _nbytes(packed)
        round_trip = time.perf_counter() - t_put
        sent = _nbytes(weights) + sum(s.nbytes for s in shares)
        self.last_stats = {"workers": self.n_workers, "round_trip_ms": 1e3 * round_trip,
                           "worker_rollout_ms": 1e3 * max(worker_s),
                           # What the round trip costs beyond the slowest worker's own work:
                           # arguments and results through the object store, scheduling,
                           # deserialization (and any re-collection after a fault).
                           "overhead_ms": 1e3 * (round_trip - max(worker_s)),
                           "broadcast_ms": 1e3 * (t_put - t0), "assemble_ms": 1e3 * assemble_s,
                           "to_workers_kb": sent / 1024, "from_workers_kb": received / 1024,
                           "replaced": len(replaced)}
        return out, sorted(set(replaced))

    def worker_pids(self) -> list[int]:
        return [i["pid"] for i in self.infos]

    def close(self) -> None:
        for w in getattr(self, "workers", []):
            try:
                self.ray.kill(w, no_restart=True)
            except Exception:  # gone already
                pass
        self.workers = []
        if self.owns_ray:
            self.ray.shutdown()
            self.owns_ray = False


class DistributedTrainer(Trainer):
    """The local Trainer, its rollouts collected by a WorkerPool."""

    def __init__(self, config: Optional[TrainConfig], run_dir: Path, resume: bool = False, quiet: bool = False,
                 changes: Optional[dict] = None, switch_physics_to: Optional[str] = None):
        self.pool: Optional[WorkerPool] = None
        self._run_dir_for_log = Path(run_dir)

        def factory(cfg: TrainConfig) -> WorkerPool:
            self.pool = WorkerPool(cfg, on_event=self._event)
            return self.pool

        try:
            super().__init__(config, run_dir, resume=resume, env_factory=factory, quiet=quiet, changes=changes,
                             switch_physics_to=switch_physics_to)
        except BaseException:
            if self.pool is not None:
                self.pool.close()
            raise

    def _event(self, msg: str) -> None:
        print(f"cpgwalk train: {msg}", file=sys.stderr, flush=True)
        with open(self._run_dir_for_log / WORKERS_LOG, "a") as fh:
            fh.write(time.strftime("%Y-%m-%d %H:%M:%S ") + msg + "\n")

    def _weights(self) -> dict:
        return {"policy": {k: v.detach().numpy().copy() for k, v in self.agent.policy.state_dict().items()},
                "normalizer": self.agent.normalizer.snapshot()}

    def _collect(self, obs, ep_ret: np.ndarray, ep_len: np.ndarray):
        cfg, pool = self.config, self.pool
        T, N, A = cfg.steps_per_env, cfg.num_envs, pool.action_size
        # The local trainer's draws, in its order: agent.act draws one [N, A] standard normal
        # per step from the generator (and nothing else draws from it during a rollout).
        noise = np.stack([torch.randn((N, A), generator=self.generator).numpy() for _ in range(T)])
        rollout, replaced = pool.collect(self._weights(), noise, T, self.updates_done)
        if cfg.rollout == "cpp":
            fill_log_probs(self.agent, rollout)
        for k in replaced:  # their envs were reset: the episodes running there are void
            a, b = pool.envs_of(k)
            ep_ret[a:b] = 0.0
            ep_len[a:b] = 0
        count_episodes(rollout, ep_ret, ep_len, pool.control_period_s, self.recent)
        batch, raw_obs = rollout_batch(self.agent, rollout, cfg)
        self._log_transfer(self.updates_done + 1, pool.last_stats)
        return batch, None, raw_obs

    def _log_transfer(self, update: int, stats: dict) -> None:
        append_csv_row(self.run_dir / DISTRIBUTED_CSV, DISTRIBUTED_FIELDS,
                       {"update": update, **{k: (round(v, 3) if isinstance(v, float) else v)
                                             for k, v in stats.items()}})

    def transfer_summary(self) -> dict:
        """Medians over this process's updates of distributed.csv (for the final report)."""
        path = self.run_dir / DISTRIBUTED_CSV
        if not path.exists():
            return {}
        with open(path, newline="") as fh:
            rows = list(csv.DictReader(fh))
        keys = ["round_trip_ms", "worker_rollout_ms", "overhead_ms", "broadcast_ms", "to_workers_kb",
                "from_workers_kb"]
        return {f"median_{k}": round(float(np.median([float(r[k]) for r in rows])), 2) for k in keys} | {
            "workers_replaced": int(sum(int(r["replaced"]) for r in rows))}

    def run(self) -> dict:
        try:
            return super().run()
        finally:
            if self.pool is not None:
                self.pool.close()


def make_trainer(config: Optional[TrainConfig], run_dir: Path, resume: bool = False, quiet: bool = False,
                 changes: Optional[dict] = None, switch_physics_to: Optional[str] = None) -> Trainer:
    """The local Trainer or the DistributedTrainer, as the config's 'ray' says. On resume,
    `changes` (the resumable fields given: total_steps, ray, workers, ...) apply to the
    run's saved config, and decide where it trains ('ray': 'none' trains locally)."""
    run_dir = Path(run_dir)
    if resume:
        path = run_dir / CONFIG_JSON
        if not path.is_file():
            raise ConfigError(f"{run_dir}: not a run folder (no config.json) to resume")
        where = apply_resume_changes(TrainConfig.load(path), dict(changes or {})).validate()
    else:
        where = config.validate()
    if where.ray:
        import_ray()  # before any file is written
    cls = DistributedTrainer if where.ray else Trainer
    return cls(None if resume else config, run_dir, resume=resume, quiet=quiet, changes=changes,
               switch_physics_to=switch_physics_to)
