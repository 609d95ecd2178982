"""A trained policy as a small file: weights, observation normalizer and config. It
loads without the optimizer or the run folder, and exports to plain arrays that the C++
gait playback binary evaluates with Eigen."""
from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import torch

from ..paths import BASELINE, SHIPPED_POLICIES, named_policy_file
from ..robots import DEFAULT_ROBOT, check_same_robot, robot
from .checkpoint import read_torch_file, save_atomic
from .config import TrainConfig
from .networks import GaussianPolicy
from .normalizer import ObservationNormalizer

FORMAT = "cpgwalk-policy-1"


def export_policy(agent, config: TrainConfig, path: Path, note: str = "") -> None:
    # The robot by name: the one load_policy compares, wherever its file is on this machine.
    save_atomic({"format": FORMAT, "policy": agent.policy.state_dict(), "robot": robot(config.robot).name,
                 "normalizer": agent.normalizer.state_dict(), "config": json.loads(config.to_json()),
                 "obs_size": agent.policy.mean_net[0].in_features,
                 "act_size": agent.policy.log_std.numel(), "note": note}, Path(path))


class LoadedPolicy:
    """Deterministic (mean) actions of a saved policy, on raw observations."""

    def __init__(self, path: Path):
        path = Path(path)
        if not path.exists():
            raise FileNotFoundError(f"{path}: no policy file")
        d = read_torch_file(path, "cpgwalk policy file", ("format",))
        if d.get("format") != FORMAT:
            raise ValueError(f"{path}: not a cpgwalk policy file (format {d.get('format')!r}, expected {FORMAT!r}; "
                             "a training checkpoint.pt is not a policy: use best_policy.pt or policy.pt)")
        missing = [k for k in ("config", "obs_size", "act_size", "policy", "normalizer") if k not in d]
        if missing:
            raise ValueError(f"{path}: cpgwalk policy file without {', '.join(missing)} (truncated or edited?)")
        self.path = path
        try:
            self.config = TrainConfig.from_dict(d["config"])
        except ValueError as e:
            raise ValueError(f"{path}: the policy's config is not valid: {e}") from None
        self.obs_size, self.act_size = int(d["obs_size"]), int(d["act_size"])
        self.policy = GaussianPolicy(self.obs_size, self.act_size, self.config.hidden, self.config.activation, 0.0)
        self.normalizer = ObservationNormalizer(self.obs_size)
        try:
            self.policy.load_state_dict(d["policy"])
            self.normalizer.load_state_dict(d["normalizer"])
        except (RuntimeError, KeyError, TypeError, ValueError) as e:
            raise ValueError(f"{path}: weights do not fit the policy it declares ({self.obs_size} observations, "
                             f"{self.act_size} actions, hidden {self.config.hidden}): "
                             f"{str(e).strip().splitlines()[-1] if str(e).strip() else e!r}") from None
        self._check_values()
        self.policy.eval()
        self.note = d.get("note", "")
        try:
            self.robot = trained_robot(d)
        except ValueError as e:
            raise ValueError(f"{path}: {e}") from None

    def _check_values(self) -> None:
        """Numbers a trained policy can hold, checked once here (where the file is named),
        not found mid-run: finite weights and normalizer, variances >= 0, clip > 0, epsilon > 0
        (the C++ reader of the export holds the same rules)."""
        for name, t in self.policy.state_dict().items():
            if not torch.isfinite(t).all():
                raise ValueError(f"{self.path}: policy weight {name} holds NaN or infinite values")
        n = self.normalizer
        if n.var.shape != n.mean.shape:
            raise ValueError(f"{self.path}: the observation normalizer's var has shape {n.var.shape}, its mean "
                             f"{n.mean.shape}")
        if not (np.isfinite(n.mean).all() and np.isfinite(n.var).all()):
            raise ValueError(f"{self.path}: the observation normalizer's mean or var holds NaN or infinite values")
        if (n.var < 0).any():
            raise ValueError(f"{self.path}: the observation normalizer's var[{int(np.flatnonzero(n.var < 0)[0])}] "
                             "is negative")
        if not (np.isfinite(n.clip) and n.clip > 0):
            raise ValueError(f"{self.path}: the observation normalizer's clip must be > 0, got {n.clip!r}")
        if not (np.isfinite(n.epsilon) and n.epsilon > 0):
            raise ValueError(f"{self.path}: the observation normalizer's epsilon must be > 0, got {n.epsilon!r}")

    @torch.no_grad()
    def __call__(self, raw_obs: np.ndarray) -> np.ndarray:
        raw_obs = np.asarray(raw_obs, dtype=np.float32)
        if raw_obs.shape[-1] != self.obs_size:
            raise ValueError(f"policy {self.path.name}: expects {self.obs_size} observation entries, got {raw_obs.shape[-1]}")
        z = torch.as_tensor(self.normalizer.normalize(raw_obs))
        mean, _ = self.policy(z)
        return mean.numpy()


def trained_robot(d: dict) -> str:
    """The robot (by name) a policy file's policy was trained on: the file's `robot`; a file
    from before robots could be chosen has none, nor has its config a robot field: COMAN."""
    recorded = d.get("robot", d["config"].get("robot", DEFAULT_ROBOT))
    if not isinstance(recorded, str) or not recorded:
        raise ValueError(f"the policy file's robot must be a robot name, got {recorded!r}")
    return recorded


def trained_physics(policy) -> str | None:
    """The physics preset a loaded policy's training ended under (its config's, which a
    physics switch updates); None for the baseline, which was never trained."""
    return policy.config.physics_preset if isinstance(policy, LoadedPolicy) else None


def trained_step_adjustment(policy) -> tuple[float, float, float] | None:
    """The engine's step adjustment (gain, max_m, deadband_m) a loaded policy was trained with
    (off, gain 0, for every policy from before it existed); None for the baseline."""
    if not isinstance(policy, LoadedPolicy):
        return None
    c = policy.config
    return (float(c.step_adjustment_gain), float(c.step_adjustment_max_m), float(c.step_adjustment_deadband_m))


def load_policy(name: str, robot_value: str = DEFAULT_ROBOT):
    """A policy by name: 'baseline' (the walk engine alone), a shipped policy's name
    (paths.SHIPPED_POLICIES) or a policy file's path, to run on the robot `robot_value` (a
    robot name or file): a policy trained on another robot is refused, naming both.
    Returns (policy, where it came from)."""
    from ..envs import ACTION_SIZE, OBSERVATION_SIZE, BaselinePolicy
    robot(robot_value)  # an unknown robot is named before any policy file is read
    path = named_policy_file(name)
    if path is None:
        return BaselinePolicy(), BASELINE
    if name in SHIPPED_POLICIES and not path.is_file():
        raise FileNotFoundError(f"no shipped policy '{name}' in this installation ({path}); pass --policy "
                                f"baseline or a file")
    policy = LoadedPolicy(path)
    check_same_robot(policy.robot, robot_value, f"policy {path}")
    if (policy.obs_size, policy.act_size) != (OBSERVATION_SIZE, ACTION_SIZE):
        raise ValueError(f"{path}: the policy takes {policy.obs_size} observations and gives {policy.act_size} "
                         f"actions; this environment has {OBSERVATION_SIZE} and {ACTION_SIZE}")
    return policy, str(path)
