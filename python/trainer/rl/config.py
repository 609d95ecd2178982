"""Training configuration: one dataclass, validated before any work starts, saved as
JSON next to the run."""
from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass
from pathlib import Path

from ..envs import MAX_ENVS, MAX_STEP_ADJUSTMENT_GAIN, MAX_STEP_ADJUSTMENT_M, MAX_THREADS
from ..envs.registry import DEFAULT_PHYSICS_PRESET, PHYSICS_PRESETS, SCENARIO_HELP, SCENARIO_LETTERS
from ..settings import setting
from ..envs.shared_settings import (observation_noise, robot as robot_setting, step_adjustment_deadband_m,
                                   step_adjustment_gain, step_adjustment_max_m)
from ..robots import robot

ALGORITHMS = ("ppo", "ppo+msl", "ppo+psl")
LR_SCHEDULES = ("constant", "linear", "kl")
ACTIVATIONS = ("tanh", "elu", "relu")  # rl/networks.py builds them
ROLLOUTS = ("python", "cpp")  # where the policy acts during a rollout (rl/cpp_rollout.py)


# Resource bounds of a run's settings (validate says why).
MAX_STEPS_PER_ENV = 1 << 16
MAX_BATCH = 1 << 21
MAX_EPOCHS = 1000
MAX_EPISODE_S = 100_000.0


class ConfigError(ValueError):
    """A bad training configuration; the message names the field (also in `.field`)."""

    def __init__(self, message: str, field: str | None = None):
        super().__init__(message)
        self.field = field


@dataclass
class TrainConfig:
    """Everything a training run is, saved as its config.json. Each field is one flag of
    `cpgwalk train` (the help text below is its documentation)."""
    # Task and environments
    robot: str = robot_setting(detail="a run's config.json without it (from before robots could be chosen) "
                               "is COMAN's")
    scenario: str | list = setting("b", help=f"{SCENARIO_HELP}; b is the paper's; several: one per env "
                                   "(a mixed batch)", metavar="LETTER")
    algorithm: str = setting("ppo+psl", help="PPO alone, with the Mirror or the Proximal Symmetry Loss",
                             choices=ALGORITHMS)
    symmetry_weight: float = setting(0.01, help="symmetry loss weight w (of MSL or PSL)", aliases=["--weight"])
    seed: int = setting(0, help="run seed (networks, exploration, envs)", kind="seed")
    total_steps: int = setting(200_000, help="environment steps, all envs together; with --resume a "
                               "larger budget continues the run", resumable=True)
    num_envs: int = setting(8, help="environments (the paper's threads)")
    num_threads: int = setting(1, help="C++ threads stepping the envs; each env is stepped by one thread and "
                              "depends on no other, so a resumed run may take more or fewer",
                              aliases=["--threads"], resumable=True)
    steps_per_env: int = setting(256, help="batch size per env per update (the paper: 16k, 8k, 4k per thread)")
    max_episode_s: float = setting(0.0, help="episode time limit (s); 0: none while learning, as in the paper")
    observation_noise: float = observation_noise(0.0)
    push_force_n: float | list = setting(0.0, help="push force (N) every 4 s for 25 ms; several: one per env",
                                         metavar="N")
    push_interval_jitter_s: float = setting(0.0, help="training pushes: each interval U[4 - j, 4 + j] s "
                                            "(0: every 4 s, as Table I tests)", metavar="S")
    push_force_min_fraction: float = setting(1.0, help="training pushes: each magnitude U[f x F, F] N, F the "
                                             "push force (1: exactly F, as Table I tests)", metavar="F")
    push_curriculum_max_n: float = setting(0.0, help="> 0: a push curriculum up to this force (N): F starts at "
                                           "the push force and, at each checkpoint, rises by the step if the "
                                           "falls per push since the last one were at most the target, or falls "
                                           "back by a step (not below the start) if above 3 x the target; "
                                           "envs with push force 0 stay unpushed; 0: no curriculum", metavar="N")
    push_curriculum_step_n: float = setting(25.0, help="the push curriculum's step (N)", metavar="N")
    push_curriculum_target: float = setting(0.05, help="the push curriculum's target: falls within 2 s of a "
                                            "push, per push")
    physics_preset: str = setting(DEFAULT_PHYSICS_PRESET, help="physics preset (solver settings)",
                                  choices=PHYSICS_PRESETS)
    step_adjustment_gain: float = step_adjustment_gain(0.0)
    step_adjustment_max_m: float = step_adjustment_max_m()
    step_adjustment_deadband_m: float = step_adjustment_deadband_m()
    # PPO
    learning_rate: float = setting(3e-4, help="Adam step size", aliases=["--lr"])
    lr_schedule: str = setting("constant", help="constant, linear (to 0 at the end) or kl (KL-adaptive)",
                               choices=LR_SCHEDULES)
    target_kl: float = setting(0.01, help="the KL-adaptive schedule's target")
    gamma: float = setting(0.99, help="discount factor")
    gae_lambda: float = setting(0.95, help="GAE lambda")
    clip_eps: float = setting(0.2, help="PPO clip range epsilon (PSL's cap is 1 + epsilon)")
    epochs: int = setting(10, help="epochs per update")
    minibatches: int = setting(8, help="minibatches per epoch (must divide num_envs x steps_per_env)")
    entropy_coef: float = setting(0.0, help="entropy coefficient", aliases=["--entropy"])
    value_coef: float = setting(0.5, help="value loss coefficient")
    max_grad_norm: float = setting(0.5, help="gradient clipping norm")
    hidden: list[int] = setting(help="hidden layer sizes, e.g. 64 64", factory=lambda: [64, 64])
    activation: str = setting("tanh", help="hidden layers' activation", choices=ACTIVATIONS)
    init_log_std: float = setting(-1.0, help="initial log standard deviation of the policy")
    obs_clip: float = setting(10.0, help="normalized observations are clipped to +-this")
    # Run management
    checkpoint_every: int = setting(5, help="updates between checkpoints; the envs are reset at every checkpoint")
    snapshot_every_steps: int = setting(0, help="> 0: the first checkpoint past every multiple of this many "
                                        "steps also saves the policy as snapshots/policy_<steps>.pt (validation "
                                        "curves); 0: none", resumable=True)
    tensorboard: bool = setting(True, help="write TensorBoard logs (run folder/tensorboard)", resumable=True)
    # Where the policy acts while collecting (rl/cpp_rollout.py). Not resumable: the paths agree
    # to float tolerance, not bit for bit, so a change would not continue the run exactly.
    rollout: str = setting("python", help="python: torch acts step by step; cpp: the C++ env runs the policy "
                           "for the whole rollout (faster; learns the same, not bit for bit the same run)",
                           choices=ROLLOUTS)
    # Distributed rollouts (rl/distributed.py); they do not change the results.
    ray: str = setting("", help="collect rollouts on this Ray cluster: 'auto', 'local' (a one-machine "
                       "cluster started here), HOST:PORT or ray://HOST:10001; '' or 'none': locally",
                       resumable=True, metavar="ADDRESS")
    workers: int = setting(1, help="Ray rollout workers, each owning num_envs / workers envs (must divide "
                           "num_envs)", resumable=True)
    # Not a flag: the record of `cpgwalk train --resume RUN --switch-physics PRESET`, one
    # {"update", "steps", "from", "to"} per switch, so that a run's physics can be told at
    # every step (the run is exact within each stretch, not across a switch).
    physics_switches: list = dataclasses.field(default_factory=list)
    # Not a flag: the record of `cpgwalk train --fork-from CHECKPOINT` (rl/fork.py), one
    # {"checkpoint", "sha256", "update", "steps", "changed"} per fork in the run's history.
    forked_from: list = dataclasses.field(default_factory=list)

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
        if not isinstance(self.robot, str):
            bad("robot", "must be a robot name or a robot .toml file's path")
        try:
            robot(self.robot)  # its file exists and validates
        except ValueError as e:
            bad("robot", str(e))
        per_env("scenario", scenario_ok)
        per_env("push_force_n", force_ok)
        choice("physics_preset", PHYSICS_PRESETS)
        if not isinstance(self.physics_switches, list) or not all(
                isinstance(w, dict) and set(w) == {"update", "steps", "from", "to"} and w["to"] in PHYSICS_PRESETS
                for w in self.physics_switches):
            bad("physics_switches", "must be a list of {update, steps, from, to} records, 'to' one of "
                f"{list(PHYSICS_PRESETS)} (written by train --resume --switch-physics, not by hand)")
        if not isinstance(self.forked_from, list) or not all(
                isinstance(w, dict) and set(w) == {"checkpoint", "sha256", "update", "steps", "changed"}
                for w in self.forked_from):
            bad("forked_from", "must be a list of {checkpoint, sha256, update, steps, changed} records "
                "(written by train --fork-from, not by hand)")
        choice("algorithm", ALGORITHMS)
        choice("lr_schedule", LR_SCHEDULES)
        choice("activation", ACTIVATIONS)
        choice("rollout", ROLLOUTS)
        integer("seed", 0, 2 ** 64 - 1)
        integer("num_threads", 1, MAX_THREADS)
        # Bounds that keep a run's memory and time finite (a rollout holds num_envs x
        # steps_per_env samples; an update passes over it epochs times).
        for name, hi in (("total_steps", 10 ** 12), ("steps_per_env", MAX_STEPS_PER_ENV), ("epochs", MAX_EPOCHS),
                         ("minibatches", MAX_BATCH), ("checkpoint_every", 10 ** 12)):
            integer(name, 1, hi)
        if self.num_envs * self.steps_per_env > MAX_BATCH:
            bad("steps_per_env", f"num_envs x steps_per_env = {self.num_envs * self.steps_per_env} samples per "
                f"update; at most {MAX_BATCH}")
        integer("snapshot_every_steps", 0, 10 ** 12)
        for name in ("learning_rate", "clip_eps"):
            number(name, 0, 1, open_lo=True)
        for name in ("max_grad_norm", "obs_clip", "target_kl"):
            number(name, 0, open_lo=True)
        for name in ("gamma", "gae_lambda"):
            number(name, 0, 1, open_lo=True)
        for name in ("symmetry_weight", "entropy_coef", "value_coef"):
            number(name, 0)
        number("max_episode_s", 0, MAX_EPISODE_S)
        number("observation_noise", 0, 1)
        number("push_interval_jitter_s", 0, 4)
        if self.push_interval_jitter_s == 4:
            bad("push_interval_jitter_s", "must be in [0, 4) (s; pushes come every 4 s on average)")
        number("push_force_min_fraction", 0, 1)
        number("step_adjustment_gain", 0, MAX_STEP_ADJUSTMENT_GAIN)
        number("step_adjustment_max_m", 0, MAX_STEP_ADJUSTMENT_M, open_lo=True)
        number("step_adjustment_deadband_m", 0, MAX_STEP_ADJUSTMENT_M)
        number("push_curriculum_max_n", 0, 10_000)
        number("push_curriculum_step_n", 0, 10_000, open_lo=True)
        number("push_curriculum_target", 0, 1, open_lo=True)
        if self.push_curriculum_max_n > 0:
            start = self.push_curriculum_start_n
            if start <= 0:
                bad("push_curriculum_max_n", "needs a push force > 0 to start from (push_force_n)")
            if self.push_curriculum_max_n < start:
                bad("push_curriculum_max_n", f"must be at least the push force it starts from ({start:g} N)")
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
        if self.push_curriculum_max_n > 0 and self.ray:
            bad("push_curriculum_max_n", "a push curriculum trains locally for now (ray '' or 'none'): the "
                "Ray workers do not report their pushes")
        return self

    @property
    def push_curriculum_start_n(self) -> float:
        """Where a push curriculum starts: the largest push force of the batch."""
        forces = self.push_force_n if isinstance(self.push_force_n, list) else [self.push_force_n]
        return float(max(forces)) if forces else 0.0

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


# The fields a resumed run may change (`setting(resumable=True)`): its results do not depend
# on them. Any other change (num_envs, the seed, the learning rate, ...) would not resume
# exactly: `cpgwalk train --resume` refuses those flags and the trainer refuses a
# config.json that differs from the checkpoint in them.
RESUMABLE: tuple[str, ...] = tuple(f.name for f in dataclasses.fields(TrainConfig) if f.metadata.get("resumable"))
