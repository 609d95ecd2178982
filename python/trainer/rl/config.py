"""Training configuration: one dataclass, validated before any work starts, saved as
JSON next to the run."""
from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass, field
from pathlib import Path

ALGORITHMS = ("ppo", "ppo+msl", "ppo+psl")
LR_SCHEDULES = ("constant", "linear", "kl")


class ConfigError(ValueError):
    """A bad training configuration; the message names the field."""


@dataclass
class TrainConfig:
    # Task and environments
    scenario: str = "b"
    algorithm: str = "ppo+psl"
    symmetry_weight: float = 0.01      # w of MSL or PSL
    seed: int = 0
    total_steps: int = 200_000          # environment steps, all envs together
    num_envs: int = 8                   # the paper's "threads"
    num_threads: int = 1                # C++ threads stepping the envs
    steps_per_env: int = 256            # batch size per env (the paper: 16k/8k/4k per thread)
    max_episode_s: float = 0.0          # 0: no limit while learning (as in the paper)
    observation_noise: float = 0.0
    push_force_n: float = 0.0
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
    tensorboard: bool = True
    # Distributed rollouts (rl/distributed.py); they do not change the results.
    ray: str = ""                       # "": local; "auto", "local" or a Ray cluster address
    workers: int = 1                    # Ray actors, each owning num_envs / workers envs

    def validate(self) -> "TrainConfig":
        def bad(name: str, why: str) -> None:
            raise ConfigError(f"config field '{name}' = {getattr(self, name)!r}: {why}")
        from .. import SCENARIOS  # late: keeps the config importable without the extension
        letters = {s[0] if len(s) == 1 else s for s in SCENARIOS}
        if self.scenario not in SCENARIOS and self.scenario not in letters:
            bad("scenario", f"must be one of {list(SCENARIOS)}")
        if self.algorithm not in ALGORITHMS:
            bad("algorithm", f"must be one of {list(ALGORITHMS)}")
        if self.lr_schedule not in LR_SCHEDULES:
            bad("lr_schedule", f"must be one of {list(LR_SCHEDULES)}")
        for name in ("total_steps", "num_envs", "num_threads", "steps_per_env", "epochs",
                     "minibatches", "checkpoint_every"):
            if not isinstance(getattr(self, name), int) or getattr(self, name) < 1:
                bad(name, "must be an integer >= 1")
        for name in ("learning_rate", "clip_eps", "max_grad_norm", "obs_clip", "target_kl"):
            if not getattr(self, name) > 0:
                bad(name, "must be > 0")
        for name in ("gamma", "gae_lambda"):
            if not 0 < getattr(self, name) <= 1:
                bad(name, "must be in (0, 1]")
        for name in ("symmetry_weight", "entropy_coef", "value_coef", "max_episode_s",
                     "push_force_n"):
            if not getattr(self, name) >= 0:
                bad(name, "must be >= 0")
        if not 0 <= self.observation_noise < 1:
            bad("observation_noise", "must be in [0, 1)")
        if (self.num_envs * self.steps_per_env) % self.minibatches:
            bad("minibatches", f"must divide the batch of num_envs x steps_per_env = "
                f"{self.num_envs * self.steps_per_env} samples")
        if not self.hidden or any(not isinstance(h, int) or h < 1 for h in self.hidden):
            bad("hidden", "must be a non-empty list of positive layer sizes")
        if self.activation not in ("tanh", "elu", "relu"):
            bad("activation", "must be tanh, elu or relu")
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
