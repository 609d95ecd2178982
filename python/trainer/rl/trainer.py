"""The training loop: rollouts from the batched C++ environments, PPO updates, logging,
atomic checkpoints and exact resume.

Exact resume: the environments are reset, from a seed derived from the run seed and the
update count, right after every checkpoint. A resumed run rebuilds them with the same
seed, so it continues bit for bit like an uninterrupted one. Episodes therefore also end
at those resets (every checkpoint_every x steps_per_env steps), besides falls.
"""
from __future__ import annotations

import collections
import csv
import dataclasses
import json
import math
import random
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Callable

import numpy as np
import torch

from . import checkpoint as ckpt
from .agent import Batch, PpoAgent, gae
from ..envs.registry import PHYSICS_PRESETS, PRE_PRESET_PHYSICS
from ..files import atomic_open, claim_run_folder, write_atomic
from .config import RESUMABLE, ConfigError, TrainConfig
from .mirror import env_mirrors
from .policy_file import export_policy
from .push_curriculum import CURRICULUM_CSV, CURRICULUM_FIELDS, PushCurriculum, truncate_log, window_counts
from ..progress import ProgressBar

PROGRESS_CSV = "progress.csv"
CONFIG_JSON = "config.json"
CSV_FIELDS = ["update", "steps", "wall_s", "samples_per_s", "episodes", "reward_per_episode",
              "episode_s", "policy_loss", "value_loss", "symmetry_loss", "entropy", "approx_kl",
              "clip_fraction", "learning_rate", "std", "psl_z_below_1", "psl_z_1_to_cap", "psl_z_above_cap",
              "psl_active"]


def append_csv_row(path: Path, fields: list[str], row: dict) -> None:
    """Appends a row to a CSV log, writing the header first if the file is new."""
    new = not path.exists()
    with open(path, "a", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=fields, extrasaction="ignore")
        if new:
            w.writeheader()
        w.writerow(row)


def env_seed(run_seed: int, updates_done: int) -> int:
    return (run_seed * 1_000_003 + updates_done * 7_919) % (2 ** 63)


def make_env(config: TrainConfig):
    from ..envs import BatchedEnv
    return BatchedEnv(scenario=config.scenario, robot=config.robot, num_envs=config.num_envs,
                      num_threads=config.num_threads,
                      seed=config.seed, max_episode_s=config.max_episode_s,
                      observation_noise=config.observation_noise, push_force_n=config.push_force_n,
                      push_interval_jitter_s=config.push_interval_jitter_s,
                      push_force_min_fraction=config.push_force_min_fraction, physics_preset=config.physics_preset,
                      step_adjustment_gain=config.step_adjustment_gain,
                      step_adjustment_max_m=config.step_adjustment_max_m,
                      step_adjustment_deadband_m=config.step_adjustment_deadband_m)


def check_resumable(run_dir: Path, config: TrainConfig, checkpoint_config: dict) -> None:
    """ConfigError naming every field of config.json that differs from the checkpoint's."""
    ours = json.loads(config.to_json())
    diff = [f"{k} (config.json {ours.get(k)!r}, checkpoint {v!r})" for k, v in sorted(checkpoint_config.items())
            if k not in RESUMABLE and ours.get(k) != v]
    if diff:
        raise ConfigError(f"{run_dir}: config.json differs from the run's checkpoint in {', '.join(diff)}; "
                          f"a run resumes with the settings it was started with (only "
                          f"{', '.join(RESUMABLE)} may change): restore config.json, or start a new run")


def config_at_checkpoint(config: TrainConfig, updates_done: int) -> TrainConfig:
    """The config as the checkpoint of `updates_done` saved it: a physics switch recorded at
    that update (or later) is pending, not yet in the checkpoint (the run stopped before
    its next one), so it is taken back for the comparison with the checkpoint's config."""
    pending = [w for w in config.physics_switches if w["update"] >= updates_done]
    if not pending:
        return config
    return dataclasses.replace(config, physics_preset=pending[0]["from"],
                               physics_switches=[w for w in config.physics_switches if w["update"] < updates_done])


def switch_physics(config: TrainConfig, preset: str, updates_done: int, steps_done: int) -> None:
    """From this checkpoint on the run trains under `preset` (a faster preset for the rest
    of a long run, say); config.physics_switches records where, since the run's results
    change from here (it is exact within each stretch)."""
    if preset not in PHYSICS_PRESETS:
        raise ConfigError(f"--switch-physics {preset!r}: must be one of {list(PHYSICS_PRESETS)}", field="physics_preset")
    if preset == config.physics_preset:
        raise ConfigError(f"--switch-physics {preset}: the run already trains under {preset}", field="physics_preset")
    config.physics_switches = [*config.physics_switches, {"update": updates_done, "steps": steps_done,
                                                          "from": config.physics_preset, "to": preset}]
    config.physics_preset = preset


def apply_resume_changes(config: TrainConfig, changes: dict) -> TrainConfig:
    """The resumable fields given when a run is resumed (`config.RESUMABLE`), set on its
    config. 'ray': 'none' (or '') trains locally, with one worker unless workers is given."""
    unknown = sorted(set(changes) - set(RESUMABLE))
    if unknown:
        raise ConfigError(f"{', '.join(unknown)}: a resumed run keeps its settings (only {', '.join(RESUMABLE)} "
                          "may change)", field=unknown[0])
    for name, value in changes.items():
        setattr(config, name, value)
    ray = changes.get("ray")
    if ray is not None and "workers" not in changes and ray.strip().lower() in ("", "none"):
        config.workers = 1
    return config


@dataclass
class Rollout:
    """`steps` steps of the envs of one BatchedEnv, as they produced them: numpy only, so
    that a rollout collected by a Ray worker crosses the wire as plain arrays."""
    obs: np.ndarray         # [T, N, O] raw observations the actions were taken in
    actions: np.ndarray     # [T, N, A]
    log_probs: np.ndarray   # [T, N]
    rewards: np.ndarray     # [T, N]
    next_obs: np.ndarray    # [T, N, O] the state each step led to (final obs if it ended)
    terminated: np.ndarray  # [T, N] 0/1
    done: np.ndarray        # [T, N] 0/1: terminated or truncated
    last_obs: np.ndarray    # [N, O] after the last step: where the next rollout starts


def collect_rollout(env, act: Callable[[np.ndarray, int], tuple[np.ndarray, np.ndarray]],
                    obs: np.ndarray, steps: int) -> Rollout:
    """Steps `env` `steps` times from `obs`; `act(obs, t)` gives actions and log-probs.
    The one rollout loop of the local trainer and of the Ray workers."""
    T, N, O, A = steps, obs.shape[0], env.observation_size, env.action_size
    r = Rollout(np.zeros((T, N, O), np.float32), np.zeros((T, N, A), np.float32), np.zeros((T, N), np.float32),
                np.zeros((T, N), np.float32), np.zeros((T, N, O), np.float32), np.zeros((T, N), np.float32),
                np.zeros((T, N), np.float32), obs)
    for t in range(T):
        action, logp = act(obs, t)
        step = env.step(action)
        r.obs[t], r.actions[t], r.log_probs[t] = obs, action, logp
        r.rewards[t] = step.rewards
        done = step.terminated | step.truncated
        r.next_obs[t] = np.where(done[:, None], step.final_observations, step.observations)
        r.terminated[t] = step.terminated
        r.done[t] = done
        obs = step.observations.copy()
    r.last_obs = obs
    return r


def count_episodes(rollout: Rollout, ep_ret: np.ndarray, ep_len: np.ndarray, period: float,
                   recent: collections.deque) -> None:
    """Running episode returns and lengths; each episode that ended goes to `recent`, in
    step order and, within a step, in env order."""
    for t in range(rollout.rewards.shape[0]):
        ep_ret += rollout.rewards[t]
        ep_len += 1
        for i in np.flatnonzero(rollout.done[t]):
            recent.append((float(ep_ret[i]), float(ep_len[i] * period)))
            ep_ret[i] = 0.0
            ep_len[i] = 0


def rollout_batch(agent: PpoAgent, rollout: Rollout, cfg: TrainConfig) -> tuple[Batch, np.ndarray]:
    """Values, GAE and the flat training batch of a rollout (and its raw observations, for
    the normalizer)."""
    T, N, O = rollout.obs.shape
    # Values in two batched passes: V(s_t), and V(s_{t+1}) for bootstrapping (zero where
    # the episode terminated; the final observation's value where it was truncated).
    buf_val = agent.values(rollout.obs.reshape(T * N, O)).reshape(T, N)
    buf_next_val = agent.values(rollout.next_obs.reshape(T * N, O)).reshape(T, N) * (1.0 - rollout.terminated)
    adv, ret = gae(rollout.rewards, buf_val, buf_next_val, rollout.done, cfg.gamma, cfg.gae_lambda)
    flat = lambda x: torch.as_tensor(x.reshape(T * N, *x.shape[2:]))  # noqa: E731
    batch = Batch(flat(rollout.obs), flat(rollout.actions), flat(rollout.log_probs), flat(adv), flat(ret))
    return batch, rollout.obs.reshape(T * N, O)


class Trainer:
    def __init__(self, config: TrainConfig | None, run_dir: Path, resume: bool = False,
                 env_factory: Callable[[TrainConfig], object] = make_env, quiet: bool = False,
                 changes: dict | None = None, switch_physics_to: str | None = None):
        """With resume, `config` is None (the run folder's config.json is the config) and
        `changes` the resumable fields to change (`apply_resume_changes`), e.g. a larger
        total_steps; `switch_physics_to` a physics preset the run trains under from its
        checkpoint on (`switch_physics`). The run's config.json records them."""
        self.run_dir = Path(run_dir)
        config_path = self.run_dir / CONFIG_JSON
        state = None
        if resume:
            if not config_path.is_file():
                raise ConfigError(f"{self.run_dir}: not a run folder (no config.json) to resume")
            self.lock = claim_run_folder(self.run_dir, new=False)  # held while this process writes it
            config = TrainConfig.load(config_path)
            if "physics_preset" not in json.loads(config_path.read_text()):
                # A run started before presets existed keeps the physics it was trained in.
                config.physics_preset = PRE_PRESET_PHYSICS
                write_atomic(config_path, config.to_json())
            if (self.run_dir / ckpt.CHECKPOINT).exists():
                state = ckpt.load(self.run_dir / ckpt.CHECKPOINT)
                check_resumable(self.run_dir, config_at_checkpoint(config, state["updates_done"]), state["config"])
            if switch_physics_to is not None:
                if state is None:
                    raise ConfigError(f"--switch-physics: {self.run_dir} has no checkpoint yet; a run switches its "
                                      "physics at a checkpoint (start it under the preset instead)")
                switch_physics(config, switch_physics_to, state["updates_done"], state["steps_done"])
                config.validate()
                write_atomic(config_path, config.to_json())
            if changes:
                total_steps = changes.get("total_steps")
                done = state["steps_done"] if state else 0
                if total_steps is not None and total_steps <= done:
                    raise ConfigError(f"--total-steps {total_steps}: the run in {self.run_dir} has already taken "
                                      f"{done} steps; give more to continue it")
                apply_resume_changes(config, changes).validate()
                write_atomic(config_path, config.to_json())
        else:
            if switch_physics_to is not None:
                raise ConfigError("--switch-physics applies to a resumed run (--resume RUN)", field="physics_preset")
            config.validate()
            if (self.run_dir / ckpt.CHECKPOINT).exists():
                raise ConfigError(f"{self.run_dir}: already holds a run; use --resume to continue it")
            self.lock = claim_run_folder(self.run_dir, new=True)  # refuses a folder no run made
            write_atomic(config_path, config.to_json())
        self.config = config
        self.quiet = quiet
        torch.set_num_threads(1)
        random.seed(config.seed)
        np.random.seed(config.seed % (2 ** 32))
        torch.manual_seed(config.seed)
        self.generator = torch.Generator().manual_seed(config.seed)
        self.env = env_factory(config)
        self.agent = PpoAgent(config, self.env.observation_size, self.env.action_size, env_mirrors())
        self.updates_done = 0
        self.steps_done = 0
        # Set (by `cpgwalk train` on SIGUSR1) to end run() at the next checkpoint, where
        # nothing is lost: the run resumes from it exactly.
        self.stop_at_checkpoint = False
        self.wall_s = 0.0
        self.best_reward = -math.inf
        self.recent = collections.deque(maxlen=100)  # (episode reward, episode seconds)
        self.checkpoint_update: int | None = None  # the update of the last checkpoint on disk
        self.checkpoint_steps = 0  # and its steps (not update x batch: a fork may change the batch)
        self.curriculum = PushCurriculum.of(config)
        if state is not None:
            try:
                self._load(state)
            except (RuntimeError, KeyError, ValueError, TypeError) as e:
                raise ConfigError(f"{self.run_dir / ckpt.CHECKPOINT}: does not fit the run's config.json "
                                  f"({str(e).strip().splitlines()[-1] if str(e).strip() else e!r})") from None
            self.checkpoint_update = self.updates_done
            self.checkpoint_steps = self.steps_done
        # The budget is in steps: the updates left are those the remaining steps need at this
        # run's batch (a fork may have changed the batch; otherwise this is
        # ceil(total_steps / batch_size), as the update and step counters agree).
        self.n_updates = self.updates_done + max(0, math.ceil((config.total_steps - self.steps_done)
                                                              / config.batch_size))
        self.writer = None
        if config.tensorboard:
            try:
                from torch.utils.tensorboard import SummaryWriter
                self.writer = SummaryWriter(str(self.run_dir / "tensorboard"), purge_step=self.updates_done)
            except ImportError:
                self.writer = None

    def _state(self) -> dict:
        return {"agent": self.agent.state_dict(), "rng": ckpt.rng_state(self.generator),
                "updates_done": self.updates_done, "steps_done": self.steps_done, "wall_s": self.wall_s,
                "best_reward": self.best_reward, "recent": list(self.recent),
                "config": json.loads(self.config.to_json()),
                **({"push_level_n": self.curriculum.level_n} if self.curriculum else {})}

    def _load(self, state: dict) -> None:
        self.agent.load_state_dict(state["agent"])
        ckpt.restore_rng(state["rng"], self.generator)
        self.updates_done = state["updates_done"]
        self.steps_done = state["steps_done"]
        self.wall_s = state["wall_s"]
        self.best_reward = state["best_reward"]
        self.recent.extend(tuple(x) for x in state["recent"])
        if self.curriculum is not None and "push_level_n" in state:
            # A checkpoint without one (a fork from a run without the curriculum) starts it.
            self.curriculum.level_n = float(state["push_level_n"])

    def _collect(self, obs: np.ndarray, ep_ret: np.ndarray, ep_len: np.ndarray):
        if self.config.rollout == "cpp":
            from .cpp_rollout import collect_cpp
            rollout = collect_cpp(self.env, self.agent, self.generator, obs, self.config.steps_per_env)
        else:
            rollout = collect_rollout(self.env, lambda o, t: self.agent.act(o, self.generator), obs,
                                      self.config.steps_per_env)
        count_episodes(rollout, ep_ret, ep_len, self.env.control_period_s, self.recent)
        batch, raw_obs = rollout_batch(self.agent, rollout, self.config)
        return batch, rollout.last_obs, raw_obs

    def _log(self, stats: dict, samples_per_s: float) -> dict:
        rewards = [r for r, _ in self.recent]
        lengths = [s for _, s in self.recent]
        row = {"update": self.updates_done, "steps": self.steps_done, "wall_s": round(self.wall_s, 3),
               "samples_per_s": round(samples_per_s, 1), "episodes": len(self.recent),
               "reward_per_episode": float(np.mean(rewards)) if rewards else float("nan"),
               "episode_s": float(np.mean(lengths)) if lengths else float("nan"), **stats}
        append_csv_row(self.run_dir / PROGRESS_CSV, CSV_FIELDS, row)
        if self.writer is not None:
            for key in CSV_FIELDS[3:]:
                v = row.get(key)
                if v is not None and np.isfinite(v):
                    self.writer.add_scalar(f"train/{key}", v, self.steps_done)
            self.writer.flush()
        return row

    def _truncate_progress_log(self) -> None:
        """After a resume, drop log rows written after the checkpoint (they will be redone)."""
        path = self.run_dir / PROGRESS_CSV
        if not path.exists():
            return
        with open(path, newline="") as fh:
            rows = [r for r in csv.DictReader(fh) if int(r["update"]) <= self.updates_done]
        with atomic_open(path, "w", newline="") as fh:
            w = csv.DictWriter(fh, fieldnames=CSV_FIELDS)
            w.writeheader()
            w.writerows(rows)

    def _reset_envs(self) -> np.ndarray:
        """The seeded reset after a checkpoint (and at the start), under the push level the
        curriculum has reached; its push counts start the next window."""
        if self.curriculum is not None:
            self.env.set_push_force_n(self.curriculum.forces(self.config))
        obs = self.env.reset(env_seed(self.config.seed, self.updates_done))
        if self.curriculum is not None:
            self._push_base = self.env.push_counts()
        return obs

    def _judge_pushes(self) -> dict:
        """The curriculum's step at a checkpoint: its row of curriculum.csv."""
        pushes, falls = window_counts(self.env, self._push_base)
        before = self.curriculum.level_n
        after = self.curriculum.judge(pushes, falls)
        return {"update": self.updates_done, "steps": self.steps_done, "push_force_n": before, "pushes": pushes,
                "push_falls": falls, "falls_per_push": round(falls / pushes, 5) if pushes else "",
                "next_push_force_n": after}

    def run(self) -> dict:
        cfg = self.config
        self._truncate_progress_log()
        if self.curriculum is not None:
            truncate_log(self.run_dir, self.updates_done)
        bar = None if self.quiet else ProgressBar(cfg.total_steps, start=self.steps_done)
        obs = self._reset_envs()
        ep_ret = np.zeros(cfg.num_envs)
        ep_len = np.zeros(cfg.num_envs)
        row: dict = {}
        while self.updates_done < self.n_updates:
            t0 = time.perf_counter()
            batch, obs, raw_obs = self._collect(obs, ep_ret, ep_len)
            stats = self.agent.update(batch, self.generator, progress=self.updates_done / self.n_updates)
            # Statistics of this rollout serve the next one (frozen within a rollout and update).
            self.agent.normalizer.update(raw_obs)
            self.agent.sync_normalizer()
            self.updates_done += 1
            self.steps_done += cfg.batch_size
            dt = time.perf_counter() - t0
            self.wall_s += dt
            row = self._log(stats, cfg.batch_size / dt)
            if bar:
                bar.update(self.steps_done, **{"reward/ep": row["reward_per_episode"], "ep_s": row["episode_s"]})
            if self.updates_done % cfg.checkpoint_every == 0 or self.updates_done == self.n_updates:
                recent = [r for r, _ in list(self.recent)[-20:]]
                if recent and np.mean(recent) > self.best_reward:
                    self.best_reward = float(np.mean(recent))
                    export_policy(self.agent, cfg, self.run_dir / "best_policy.pt",
                                  note=f"update {self.updates_done}, reward/episode {self.best_reward:.3f}")
                every = cfg.snapshot_every_steps
                if every and self.steps_done // every > self.checkpoint_steps // every:
                    (self.run_dir / "snapshots").mkdir(exist_ok=True)
                    export_policy(self.agent, cfg, self.run_dir / "snapshots" / f"policy_{self.steps_done}.pt",
                                  note=f"snapshot, update {self.updates_done}, {self.steps_done} steps")
                judged = self._judge_pushes() if self.curriculum is not None else None
                ckpt.save_atomic(self._state(), self.run_dir / ckpt.CHECKPOINT)
                self.checkpoint_update = self.updates_done
                self.checkpoint_steps = self.steps_done
                if judged is not None:
                    append_csv_row(self.run_dir / CURRICULUM_CSV, CURRICULUM_FIELDS, judged)
                    if self.writer is not None:
                        self.writer.add_scalar("train/push_force_n", judged["push_force_n"], self.steps_done)
                obs = self._reset_envs()
                ep_ret[:] = 0.0
                ep_len[:] = 0
                if self.stop_at_checkpoint and self.updates_done < self.n_updates:
                    break  # asked to stop (SIGUSR1): here a resume continues exactly
        if self.updates_done < self.n_updates:
            if bar:
                bar.close()
            if self.writer is not None:
                self.writer.close()
            return row
        export_policy(self.agent, cfg, self.run_dir / "policy.pt", note=f"final, update {self.updates_done}")
        if bar:
            bar.close()
        if self.writer is not None:
            self.writer.close()
        return row
