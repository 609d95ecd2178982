"""Training configuration: one dataclass, validated before any work starts, saved as
JSON next to the run."""
from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from ..envs import MAX_ENVS, MAX_THREADS
from ..envs.registry import DEFAULT_PHYSICS_PRESET, PHYSICS_PRESETS, SCENARIO_LETTERS

ALGORITHMS = ("ppo", "ppo+msl", "ppo+psl")
LR_SCHEDULES = ("constant", "linear", "kl")


class ConfigError(ValueError):
    """A bad training configuration; the message names the field (also in `.field`)."""

    def __init__(self, message: str, field: str | None = None):
        super().__init__(message)
        self.field = field


@dataclass
class TrainConfig:
    # Task and environments
    scenario: str | list = "b"          # or one scenario per env (a mixed batch)
    algorithm: str = "ppo+psl"
    symmetry_weight: float = 0.01      # w of MSL or PSL
    seed: int = 0
    total_steps: int = 200_000          # environment steps, all envs together
    num_envs: int = 8                   # the paper's "threads"
    num_threads: int = 1                # C++ threads stepping the envs
    steps_per_env: int = 256            # batch size per env (the paper: 16k/8k/4k per thread)
    max_episode_s: float = 0.0          # 0: no limit while learning (as in the paper)
    observation_noise: float = 0.0
    push_force_n: float | list = 0.0    # or one force per env
    physics_preset: str = DEFAULT_PHYSICS_PRESET  # envs.registry.PHYSICS_PRESETS (solver settings)
    # PPO
    learning_rate: float = 3e-4
    lr_schedule: str = "constant"
    target_kl: float = 0.01             # for the KL-adaptive schedule
    gamma: float = 0.99
    gae_lambda: float = 0.95
    clip_eps: float = 0.2
    epochs: int = 10
    minibatches: int = 8
    entropy_coef: float = 0.0
    value_coef: float = 0.5
    max_grad_norm: float = 0.5
    hidden: list[int] = field(default_factory=lambda: [64, 64])
    activation: str = "tanh"
    init_log_std: float = -1.0
    obs_clip: float = 10.0
    # Run management
    checkpoint_every: int = 5           # updates; envs are reset at every checkpoint
    # > 0: the first checkpoint past every multiple of this many steps also saves the
    # policy as snapshots/policy_<steps>.pt (validation curves); 0: none.
    snapshot_every_steps: int = 0
    tensorboard: bool = True
    # Distributed rollouts (rl/distributed.py); they do not change the results.
    ray: str = ""                       # "": local; "auto", "local" or a Ray cluster address
    workers: int = 1                    # Ray actors, each owning num_envs / workers envs

    def validate(self) -> "TrainConfig":
        def bad(name: str, why: str) -> None:
            raise ConfigError(f"config field '{name}' = {getattr(self, name)!r}: {why}", field=name)

        def choice(name: str, options) -> None:
            if not isinstance(getattr(self, name), str) or getattr(self, name) not in options:
                bad(name, f"must be one of {list(options)}")

        def integer(name: str, lo: int, hi: int) -> None:
            v = getattr(self, name)
            # JSON's true is a Python bool, which is an int: not a count.
            if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
                bad(name, f"must be an integer in [{lo}, {hi}]")

        def number(name: str, lo: float, hi: float = math.inf, open_lo: bool = False) -> None:
            v = getattr(self, name)
            if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
                bad(name, "must be a finite number")
            if v < lo or v > hi or (open_lo and v == lo):
                bad(name, f"must be in {'(' if open_lo else '['}{lo:g}, {hi:g}]")

        integer("num_envs", 1, MAX_ENVS)  # first: a per-env list is checked against it

        def per_env(name: str, ok) -> None:
            v = getattr(self, name)
            if isinstance(v, list):
                if len(v) != self.num_envs:
                    bad(name, f"a list needs one entry per env (num_envs = {self.num_envs}), got {len(v)}")
                for x in v:
                    ok(x, name)
            else:
                ok(v, name)

        def scenario_ok(x, name: str) -> None:
            if not isinstance(x, str) or x not in SCENARIO_LETTERS:
                bad(name, f"must be one of {list(SCENARIO_LETTERS)}, or a list of them, one per env")

        def force_ok(x, name: str) -> None:
            if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x) or x < 0:
                bad(name, "must be a finite number >= 0 (N), or a list of them, one per env")
        per_env("scenario", scenario_ok)
        per_env("push_force_n", force_ok)
        choice("physics_preset", PHYSICS_PRESETS)
        choice("algorithm", ALGORITHMS)
        choice("lr_schedule", LR_SCHEDULES)
        choice("activation", ("tanh", "elu", "relu"))
        integer("seed", 0, 2 ** 64 - 1)
        integer("num_threads", 1, MAX_THREADS)
        for name in ("total_steps", "steps_per_env", "epochs", "minibatches", "checkpoint_every"):
            integer(name, 1, 10 ** 12)
        integer("snapshot_every_steps", 0, 10 ** 12)
        for name in ("learning_rate", "clip_eps"):
            number(name, 0, 1, open_lo=True)
        for name in ("max_grad_norm", "obs_clip", "target_kl"):
            number(name, 0, open_lo=True)
        for name in ("gamma", "gae_lambda"):
            number(name, 0, 1, open_lo=True)
        for name in ("symmetry_weight", "entropy_coef", "value_coef", "max_episode_s"):
            number(name, 0)
        number("observation_noise", 0, 1)
        if self.observation_noise == 1:
            bad("observation_noise", "must be in [0, 1)")
        # The initial std exp(init_log_std): from 4.5e-5 to 2.7, where actions live in [-1, 1].
        number("init_log_std", -10, 1)
        if not isinstance(self.tensorboard, bool):
            bad("tensorboard", "must be true or false")
        if (self.num_envs * self.steps_per_env) % self.minibatches:
            bad("minibatches", f"must divide the batch of num_envs x steps_per_env = "
                f"{self.num_envs * self.steps_per_env} samples")
        if (not isinstance(self.hidden, list) or not self.hidden
                or any(isinstance(h, bool) or not isinstance(h, int) or not 1 <= h <= 4096 for h in self.hidden)):
            bad("hidden", "must be a non-empty list of layer sizes in [1, 4096]")
        if not isinstance(self.ray, str):
            bad("ray", "must be a string (--ray): '' or 'none' to train locally, 'auto', 'local' or an address")
        self.ray = "" if self.ray.strip().lower() == "none" else self.ray.strip()
        if not isinstance(self.workers, int) or isinstance(self.workers, bool) or self.workers < 1:
            bad("workers", "must be an integer >= 1 (--workers: Ray actors collecting rollouts)")
        if self.workers > 1 and not self.ray:
            bad("workers", "needs 'ray' (--ray ADDRESS|auto|local); without it training is local")
        if self.num_envs % self.workers:
            bad("workers", f"must divide num_envs = {self.num_envs} (each worker owns num_envs / workers envs)")
        return self

    @property
    def scenario_label(self) -> str:
        """The scenario, or the mixed batch's scenarios joined by '+' (for run names)."""
        return self.scenario if isinstance(self.scenario, str) else "+".join(sorted(set(self.scenario)))

    def envs(self, first: int, count: int) -> "TrainConfig":
        """The config of envs first .. first + count - 1 of this batch (a Ray worker's share)."""
        pick = lambda v: v[first:first + count] if isinstance(v, list) else v  # noqa: E731
        return dataclasses.replace(self, num_envs=count, scenario=pick(self.scenario),
                                   push_force_n=pick(self.push_force_n))

    @property
    def batch_size(self) -> int:
        return self.num_envs * self.steps_per_env

    def to_json(self) -> str:
        return json.dumps(dataclasses.asdict(self), indent=2, sort_keys=True)

    @staticmethod
    def from_dict(d: dict) -> "TrainConfig":
        known = {f.name for f in dataclasses.fields(TrainConfig)}
        unknown = sorted(set(d) - known)
        if unknown:
            raise ConfigError(f"unknown config field(s): {', '.join(unknown)}")
        return TrainConfig(**d).validate()

    @staticmethod
    def load(path: Path) -> "TrainConfig":
        try:
            d = json.loads(Path(path).read_text())
        except FileNotFoundError:
            raise ConfigError(f"{path}: no such config file") from None
        except json.JSONDecodeError as e:
            raise ConfigError(f"{path}: not valid JSON ({e})") from None
        if not isinstance(d, dict):
            raise ConfigError(f"{path}: expected a JSON object")
        return TrainConfig.from_dict(d)
