"""Running mean and variance of observations (Chan et al. parallel update), saved with
the model and restored on load and resume."""
from __future__ import annotations

import numpy as np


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
