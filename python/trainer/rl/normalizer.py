"""Observation normalization, written once: the running mean and variance of the raw
observations (Chan et al. parallel update), saved with the model and restored on load and
resume, and the two ways they are applied, z = clip((obs - mean) / sqrt(var + eps), +-clip):

- `normalize`, in float64 numpy, for a saved policy (`policy_file.LoadedPolicy`): the same
  arithmetic as the C++ MlpPolicy (cpp/sim/env/include/cpgwalk/sim/env/mlp_policy.h), which is
  why the two agree to 1e-5;
- `frozen()`, float32 torch tensors fixed between updates, for the learner
  (`agent.PpoAgent`): its networks run in float32 and the statistics must not move within
  a rollout and its update.

The two differ in the last bits (float32 against float64 rounding) and are kept so: each
is what its users were trained and tested with.
"""
from __future__ import annotations

import numpy as np
import torch


class ObservationNormalizer:
    def __init__(self, size: int, clip: float = 10.0, epsilon: float = 1e-8):
        self.mean = np.zeros(size, dtype=np.float64)
        self.var = np.ones(size, dtype=np.float64)
        self.count = 1e-4
        self.clip = float(clip)
        self.epsilon = float(epsilon)

    def update(self, batch: np.ndarray) -> None:
        batch = np.asarray(batch, dtype=np.float64).reshape(-1, self.mean.size)
        b_mean, b_var, n = batch.mean(0), batch.var(0), batch.shape[0]
        delta = b_mean - self.mean
        total = self.count + n
        self.mean = self.mean + delta * n / total
        m2 = self.var * self.count + b_var * n + delta ** 2 * self.count * n / total
        self.var = m2 / total
        self.count = total

    def normalize(self, obs: np.ndarray) -> np.ndarray:
        z = (np.asarray(obs, dtype=np.float64) - self.mean) / np.sqrt(self.var + self.epsilon)
        return np.clip(z, -self.clip, self.clip).astype(np.float32)

    def frozen(self) -> "FrozenNormalizer":
        """The current statistics, as the learner applies them until the next update."""
        return FrozenNormalizer(self.mean, self.var, self.epsilon, self.clip)

    def snapshot(self) -> dict:
        """The statistics as arrays (copies): what a Ray worker receives each update."""
        return {"mean": self.mean.copy(), "var": self.var.copy(), "count": self.count, "clip": self.clip,
                "epsilon": self.epsilon}

    def restore(self, d: dict) -> None:
        """Takes the statistics of a `snapshot`."""
        self.mean, self.var = np.array(d["mean"]), np.array(d["var"])
        self.count, self.clip, self.epsilon = d["count"], d["clip"], d["epsilon"]

    def state_dict(self) -> dict:
        return {"mean": self.mean.tolist(), "var": self.var.tolist(), "count": self.count,
                "clip": self.clip, "epsilon": self.epsilon}

    def load_state_dict(self, d: dict) -> None:
        mean = np.asarray(d["mean"], dtype=np.float64)
        if mean.shape != self.mean.shape:
            raise ValueError(f"normalizer: saved size {mean.size} does not match observation size {self.mean.size}")
        self.mean = mean
        self.var = np.asarray(d["var"], dtype=np.float64)
        self.count = float(d["count"])
        self.clip = float(d["clip"])
        self.epsilon = float(d["epsilon"])


class FrozenNormalizer:
    """Normalization with fixed statistics, on float32 torch tensors."""

    def __init__(self, mean: np.ndarray, var: np.ndarray, epsilon: float, clip: float):
        self.mean = torch.as_tensor(mean, dtype=torch.float32)
        self.std = torch.as_tensor(np.sqrt(var + epsilon), dtype=torch.float32)
        self.clip = clip

    def __call__(self, raw: torch.Tensor) -> torch.Tensor:
        return torch.clamp((raw - self.mean) / self.std, -self.clip, self.clip)
